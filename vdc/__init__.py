"""vdc — vehicle dynamics control toolbox.

The physics core: conventions, parameters, tyre models, the wheel, the nonlinear plants
(:mod:`vdc.plants`), the closed loop (:func:`vdc.simulate`), manoeuvres, roads, drivers and
metrics. See ``docs/`` and the README for the layout.
"""

from vdc._version import __version__

__all__ = ["__version__", "simulate"]


def __getattr__(name: str):
    # vdc.simulate is imported on first use, so ``import vdc`` stays light (no CasADi).
    if name == "simulate":
        from vdc.closed_loop import simulate

        return simulate
    raise AttributeError(f"module 'vdc' has no attribute {name!r}")
