"""Controller design and runtime objects, on the vdc physics core and ``linear_models``.

The subpackages are the toolbox's layers (``docs/architecture.md``):

- :mod:`controllers.optimal`: LQR design with its checks, gain schedules, and the run-time
  state feedback;
- :mod:`controllers.reference`: reference sources (a linear reference filter that publishes
  ``yaw_rate_reference`` to the controllers after it);
- :mod:`controllers.predictive`: linear MPC (OSQP) and nonlinear MPC (CasADi) on one
  predictive runtime (solution and step records, bounds, fallback, the Controller step);
- :mod:`controllers.slip`: slip control, ABS and TCS, and the friction estimate;
- :mod:`controllers.yaw`: ESC, its yaw-rate reference and activation, the yaw-moment laws and
  the brake allocations;
- :mod:`controllers.chassis`: active rear-wheel steering (zero side slip by feed-forward and
  LQR feedback, with an optional active front-steer overlay);
- :mod:`controllers.ride`: skyhook, groundhook and hybrid damping, the H2 (LQR) and predictive
  active suspensions with road preview, and the active anti-roll bar;
- :mod:`controllers.estimation`: the estimators that publish what the controllers read instead
  of the truth (vehicle speed, side slip, wheel loads, road friction), and the ABS, TCS and
  ESC closed on them.

Every public name of every subpackage (each subpackage's ``__all__``) is importable flat,
``from controllers import ESC, lqr``; each is loaded on first use. Every
runtime controller has ``dt``, ``output_names``, ``reset()`` and ``step(t, y, r)``, and may
publish signals (``published_names``: references, activation, phase, solver status; see
:func:`vdc.simulate`).
"""

import importlib

from controllers.lazy_names import lazy_exports

SUBPACKAGES = ("optimal", "reference", "predictive", "slip", "yaw", "chassis", "ride",
               "estimation")
"""The subpackages, in the order of the layers above."""

HOMES = {name: f"{package}.{module}" for package in SUBPACKAGES
         for name, module in importlib.import_module(f"controllers.{package}").HOMES.items()}
"""Public name → the module that defines it, from the subpackages' lists. Loaded on first use
(PEP 562), so that ``from controllers import RuleBasedABS`` does not pay for python-control
and OSQP."""

__all__ = sorted(HOMES)
__getattr__, __dir__ = lazy_exports(__name__, HOMES)
