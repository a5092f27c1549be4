"""vdc — vehicle dynamics control toolbox.

Its folders are its layers, bottom up: the foundations at the top (conventions, errors,
validation, signals, backend, ...) and :mod:`vdc.params`; the physics core (:mod:`vdc.tires`,
:mod:`vdc.plants`, :mod:`vdc.sensors`); the engine (:mod:`vdc.simulation`: the closed loop,
:func:`vdc.simulate`, and many runs at once, :func:`vdc.simulate_batch`); the metrics
(:mod:`vdc.metrics`); the test world (:mod:`vdc.maneuvers`: manoeuvres, standards'
procedures, paths, roads, drivers, cycles); the figures (:mod:`vdc.plots`); the exchange with
other tools (:mod:`vdc.fmi`: FMUs out and in); and the scenario
files and the command line (:mod:`vdc.scenarios`, ``python -m vdc``). See
``docs/architecture.md``.
"""

from vdc._version import __version__

__all__ = ["__version__", "simulate", "simulate_batch"]


def __getattr__(name: str):
    # vdc.simulate is imported on first use, so ``import vdc`` stays light (no CasADi).
    if name == "simulate":
        from vdc.simulation.loop import simulate

        return simulate
    if name == "simulate_batch":
        from vdc.simulation.batch import simulate_batch

        return simulate_batch
    raise AttributeError(f"module 'vdc' has no attribute {name!r}")
