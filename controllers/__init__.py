"""Controller design and runtime objects, on the vdc physics core and ``linear_models``.

Slip control (ABS/TCS): :mod:`controllers.abs_rule`, :mod:`controllers.slip_control`,
:mod:`controllers.friction_estimation`, :mod:`controllers.tcs`. Every runtime controller has
``dt``, ``output_names``, ``reset()`` and ``step(t, y, r)`` (see :func:`vdc.simulate`).
"""

from controllers.abs_rule import RuleBasedABS
from controllers.friction_estimation import FrictionEstimator, PeakSlipTable
from controllers.slip_control import SlipPI, SlipSlidingMode, SlipTarget
from controllers.tcs import TractionControl

__all__ = [
    "FrictionEstimator",
    "PeakSlipTable",
    "RuleBasedABS",
    "SlipPI",
    "SlipSlidingMode",
    "SlipTarget",
    "TractionControl",
]
