"""FMI: vdc's plants and closed loops as FMUs, and FMUs as plants of vdc's loop.

- :func:`export`: a plant (alone or in ``series`` with its actuators), or a plant closed by
  controllers with a symbolic law, as an FMI 2.0 or 3.0 co-simulation FMU built from the
  generated C (:mod:`vdc.fmi.fmu_export`).
- :class:`FmuPlant`: an FMU (any tool's) as a plant of :func:`vdc.simulate`'s sampled loop,
  its inputs and outputs checked against what the controllers read and drive
  (:mod:`vdc.fmi.fmu_plant`; needs FMPy: ``pip install "vdc[fmi]"``).
"""

from vdc.fmi.fmu_export import export
from vdc.fmi.fmu_plant import FmuPlant
from vdc.fmi.model_description import FMI_VERSIONS

__all__ = ["FMI_VERSIONS", "FmuPlant", "export"]
