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

from controllers.abs_rule import RuleBasedABS
from controllers.brake_allocation import QPAllocation, SingleWheelAllocation
from controllers.esc import ESC
from controllers.friction_estimation import FrictionEstimator, PeakSlipTable
from controllers.gain_schedule import GainSchedule, scheduled_lqr
from controllers.lqr import LQRDesign, lqr
from controllers.mpc import LinearMPC
from controllers.nmpc import NonlinearMPC
from controllers.slip_control import SlipPI, SlipSlidingMode, SlipTarget
from controllers.state_feedback import StateFeedback
from controllers.tcs import TractionControl
from controllers.yaw_moment import LQRYawMoment, SlidingModeYawMoment
from controllers.yaw_moment_mpc import MPCYawMoment

__all__ = [
    "ESC",
    "FrictionEstimator",
    "GainSchedule",
    "LQRDesign",
    "LQRYawMoment",
    "LinearMPC",
    "MPCYawMoment",
    "NonlinearMPC",
    "PeakSlipTable",
    "QPAllocation",
    "RuleBasedABS",
    "SingleWheelAllocation",
    "SlidingModeYawMoment",
    "SlipPI",
    "SlipSlidingMode",
    "SlipTarget",
    "StateFeedback",
    "TractionControl",
    "lqr",
    "scheduled_lqr",
]
