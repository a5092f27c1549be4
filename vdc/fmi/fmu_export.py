"""Export a plant, or a closed loop, as an FMI 2.0 or 3.0 co-simulation FMU.

The FMU is the generated C of the plant's step and outputs and of the controllers' symbolic
laws (:mod:`vdc.fmi.model`), with the FMI API around it (:mod:`vdc.fmi.c_wrapper`), compiled
for this machine: no Python inside. Its sources are in the FMU too (``sources/``), so it can
be built for another platform.

>>> from vdc.fmi import export
>>> export("car.fmu", series(HydraulicBrake(), PlanarVehicle()), plant_step=5e-4)
"""

from __future__ import annotations

import platform
import re
import subprocess
import sys
import tempfile
import zipfile
from pathlib import Path

import casadi as ca

from vdc.compiled import COMPILER_FLAGS, compiler
from vdc.errors import ConfigError
from vdc.files import replacing
from vdc.fmi.c_wrapper import c_source
from vdc.fmi.model import FmuModel, fmu_model
from vdc.fmi.model_description import FMI_VERSIONS, instantiation_token, model_description
from vdc.validation import choice_argument

__all__ = ["binary_folder", "export", "library_suffix"]

ARCHITECTURES = {"x86_64": "x86_64", "amd64": "x86_64", "aarch64": "aarch64",
                 "arm64": "aarch64", "i686": "x86", "i386": "x86", "x86": "x86"}
"""platform.machine() → FMI 3.0's architecture name."""


def _system() -> str:
    if sys.platform.startswith("linux"):
        return "linux"
    if sys.platform == "darwin":
        return "darwin"
    if sys.platform in ("win32", "cygwin"):
        return "windows"
    raise ConfigError(f"FMU binaries are built for Linux, macOS or Windows; this is "
                      f"{sys.platform!r}")


def binary_folder(version: str) -> str:
    """The folder under ``binaries/`` for this machine: FMI 2.0's ``linux64``, FMI 3.0's
    ``x86_64-linux``.

    Parameters
    ----------
    version : str
        ``"2.0"`` or ``"3.0"``.
    """
    machine = platform.machine().lower()
    architecture = ARCHITECTURES.get(machine, machine)
    system = _system()
    if version == "3.0":
        return f"{architecture}-{system}"
    bits = "64" if architecture in ("x86_64", "aarch64") else "32"
    return {"linux": "linux", "darwin": "darwin", "windows": "win"}[system] + bits


def library_suffix() -> str:
    """The shared library's suffix on this machine (``.so``, ``.dylib``, ``.dll``)."""
    return {"linux": ".so", "darwin": ".dylib", "windows": ".dll"}[_system()]


def _identifier(path: Path) -> str:
    text = re.sub(r"\W", "_", path.stem, flags=re.ASCII)
    return text if text[:1].isalpha() else f"vdc_{text}"


def _sources(model: FmuModel, version: str, folder: Path) -> list[Path]:
    """Write the generated model C (with its header) and the FMI wrapper into ``folder``."""
    stem = f"{model.identifier}_model"
    generator = ca.CodeGenerator(f"{stem}.c", {"with_header": True})
    for function in model.functions.values():
        generator.add(function)
    generator.generate(str(folder) + "/")
    wrapper = folder / f"{model.identifier}_fmi{version[0]}.c"
    wrapper.write_text(c_source(model, version, instantiation_token(model)), encoding="utf-8")
    return [wrapper, folder / f"{stem}.c", folder / f"{stem}.h"]


def _build(sources: list[Path], library: Path) -> None:
    cc = compiler()
    if cc is None:
        raise ConfigError("exporting an FMU compiles its C, and no C compiler was found (set "
                          "CC, or install gcc or clang)")
    built = subprocess.run(
        [cc, *COMPILER_FLAGS, "-fvisibility=hidden", *[str(s) for s in sources
                                                      if s.suffix == ".c"],
         "-o", str(library), "-lm"], capture_output=True, text=True, check=False)
    if built.returncode != 0:
        raise ConfigError(f"compiling the FMU failed:\n{built.stderr[-3000:]}")


def export(path: str | Path, plant, controllers=None, *, plant_step: float | None = None,
           fmi_version: str = "2.0", substeps: int = 1, x0=None, speed: float = 0.0,
           identifier: str | None = None, integrator: str = "rk4") -> Path:
    """Write the co-simulation FMU of ``plant`` (closed by ``controllers``) to ``path``.

    Parameters
    ----------
    path : str or path
        The ``.fmu`` file.
    plant : Plant
        The plant (with its actuators: ``series(HydraulicBrake(), car)``).
    controllers : Controller, sequence or mapping, optional
        Controllers with a symbolic law, sampled inside the FMU.
    plant_step : float, optional
        h [s], the FMU's fixed plant step (:func:`vdc.simulate`'s ``plant_dt``; default as
        there: 1 ms for RK4, 10 ms or the controllers' period for ETDRK4).
    fmi_version : {"2.0", "3.0"}
        The FMI version.
    substeps : int
        Integrator steps inside each plant step.
    x0 : mapping or array_like, optional
        The initial state, the start of the ``x.*`` variables (as for :func:`vdc.simulate`).
    speed : float
        [m/s] the initial speed where ``x0`` does not give one.
    identifier : str, optional
        The model identifier (default: the file name, as a C name).
    integrator : {"rk4", "etdrk4"}
        The plant's fixed-step integrator inside the FMU (:func:`vdc.simulate`'s).
    """
    path = Path(path)
    choice_argument("fmi_version", fmi_version, FMI_VERSIONS)
    if path.suffix != ".fmu":
        raise ConfigError(f"an FMU file ends in .fmu; got {str(path)!r}")
    model = fmu_model(plant, controllers, identifier=identifier or _identifier(path),
                      plant_step=plant_step, substeps=substeps, x0=x0, speed=speed,
                      integrator=integrator)
    with tempfile.TemporaryDirectory() as work:
        folder = Path(work)
        sources = _sources(model, fmi_version, folder)
        library = folder / f"{model.identifier}{library_suffix()}"
        _build(sources, library)
        description = model_description(model, fmi_version, [s.name for s in sources
                                                             if s.suffix == ".c"])
        with replacing(path) as temporary, zipfile.ZipFile(temporary, "w",
                                                           zipfile.ZIP_DEFLATED) as fmu:
            fmu.writestr("modelDescription.xml", description)
            fmu.write(library, f"binaries/{binary_folder(fmi_version)}/{library.name}")
            for source in sources:
                fmu.write(source, f"sources/{source.name}")
    return path
