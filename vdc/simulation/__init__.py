"""The simulation engine: what every closed-loop run goes through.

- :mod:`~vdc.simulation.controller`: the Controller protocol and the checks of what one
  returns;
- :mod:`~vdc.simulation.wiring`: a run checked and wired once (:class:`Wiring`,
  :func:`wire`), and the compile policy;
- :mod:`~vdc.simulation.loop`: :func:`simulate`, the numeric loop (one CasADi call per
  controller period);
- :mod:`~vdc.simulation.fused_loop`, :mod:`~vdc.simulation.fused_run`: plant and symbolic
  controllers as one generated function per segment, and its run;
- :mod:`~vdc.simulation.measured`: a controller closed on sensors and estimators (what a
  block offers to be fused, :mod:`vdc.symbolic_law`, is a foundation);
- :mod:`~vdc.simulation.batch`, :mod:`~vdc.simulation.gradient`: many runs at once, and the
  gradient of a run's cost through the fused loop;
- :mod:`~vdc.simulation.run_log`, :mod:`~vdc.simulation.results`: the log and
  :class:`SimResult`;
- :mod:`~vdc.simulation.step_guard`, :mod:`~vdc.simulation.loop_checks`: RK4's stability
  guard, the per-period checks;
- :mod:`~vdc.simulation.road_inputs`: the road's friction written onto the inputs the plant
  declares;
- :mod:`~vdc.simulation.object_cache`: functions kept per plant or controller, beside it
  (never written into it);
- :mod:`~vdc.simulation.interrupts`, :mod:`~vdc.simulation.progress`: Ctrl-C honoured,
  progress bars.

May import the physics core (:mod:`vdc.plants`, :mod:`vdc.tires`, :mod:`vdc.params`,
:mod:`vdc.sensors` and the foundations); never the test world (:mod:`vdc.maneuvers`), the
metrics, the figures (one exception: :meth:`SimResult.plot` draws through
:mod:`vdc.plots.axes`), the scenarios, ``controllers`` or ``linear_models``.
"""

__all__ = ["Controller", "SimResult", "Standstill", "Wiring", "loop_gradient", "simulate",
           "simulate_batch", "wire"]

_HOMES = {"Controller": "controller", "SimResult": "results", "Standstill": "loop",
          "Wiring": "wiring", "wire": "wiring", "simulate": "loop",
          "simulate_batch": "batch", "loop_gradient": "gradient"}
"""Public name → the module of this package that defines it (imported on first use)."""


def __getattr__(name: str):
    if name in _HOMES:
        import importlib

        return getattr(importlib.import_module(f"vdc.simulation.{_HOMES[name]}"), name)
    raise AttributeError(f"module 'vdc.simulation' has no attribute {name!r}")
