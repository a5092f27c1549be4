"""Controller design and runtime objects, on the vdc physics core and ``linear_models``.

- Slip control (ABS/TCS): :mod:`controllers.abs_rule`, :mod:`controllers.slip_control`,
  :mod:`controllers.friction_estimation`, :mod:`controllers.tcs`.
- Optimal control: :func:`controllers.lqr.lqr` and :func:`controllers.gain_schedule.scheduled_lqr`
  (design), :class:`controllers.state_feedback.StateFeedback` (run time),
  :class:`controllers.mpc.LinearMPC` (OSQP), :class:`controllers.nmpc.NonlinearMPC` (CasADi).
- Yaw stability: :class:`controllers.esc.ESC`, with the laws of :mod:`controllers.yaw_moment`
  and the allocations of :mod:`controllers.brake_allocation`.

Every runtime controller has ``dt``, ``output_names``, ``reset()`` and ``step(t, y, r)``
(see :func:`vdc.simulate`).
"""

import importlib
import sys
import types

_HOMES = {
    "RuleBasedABS": "abs_rule",
    "QPAllocation": "brake_allocation",
    "SingleWheelAllocation": "brake_allocation",
    "ESC": "esc",
    "FrictionEstimator": "friction_estimation",
    "PeakSlipTable": "friction_estimation",
    "GainSchedule": "gain_schedule",
    "scheduled_lqr": "gain_schedule",
    "LQRDesign": "lqr",
    "lqr": "lqr",
    "LinearMPC": "mpc",
    "NonlinearMPC": "nmpc",
    "SlipPI": "slip_control",
    "SlipSlidingMode": "slip_control",
    "SlipTarget": "slip_control",
    "StateFeedback": "state_feedback",
    "TractionControl": "tcs",
    "LQRYawMoment": "yaw_moment",
    "SlidingModeYawMoment": "yaw_moment",
    "MPCYawMoment": "yaw_moment_mpc",
}
"""Public name → the module that defines it. Loaded on first use (PEP 562), so that
``from controllers import RuleBasedABS`` does not pay for python-control and OSQP."""

__all__ = sorted(_HOMES)


def __getattr__(name: str):
    if name in _HOMES:
        value = getattr(importlib.import_module(f"controllers.{_HOMES[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'controllers' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *_HOMES})


class _Package(types.ModuleType):
    """The package module: the import system binds every loaded submodule on it, which
    would hide the function ``lqr`` behind the module ``controllers.lqr``; the public name
    keeps meaning the function, as ``from controllers import lqr`` always has."""

    def __setattr__(self, name: str, value: object) -> None:
        if name in _HOMES and isinstance(value, types.ModuleType):
            return
        super().__setattr__(name, value)


sys.modules[__name__].__class__ = _Package
