"""vdc — vehicle dynamics control toolbox.

The physics core: conventions, parameters, tyre models, the wheel, the nonlinear plants
(:mod:`vdc.plants`), the closed loop (:func:`vdc.simulate`, and many runs at once:
:func:`vdc.simulate_batch`), manoeuvres, roads, drivers and metrics. See ``docs/`` and the
README for the layout.
"""

from vdc._version import __version__

__all__ = ["__version__", "simulate", "simulate_batch"]


def __getattr__(name: str):
    # vdc.simulate is imported on first use, so ``import vdc`` stays light (no CasADi).
    if name == "simulate":
        from vdc.closed_loop import simulate

        return simulate
    if name == "simulate_batch":
        from vdc.batch import simulate_batch

        return simulate_batch
    raise AttributeError(f"module 'vdc' has no attribute {name!r}")
