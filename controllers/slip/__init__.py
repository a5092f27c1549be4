"""Slip control: rule-based ABS on a hydraulic modulator, PI and sliding-mode slip laws, the
friction estimate that moves their target, and traction control.
"""

from controllers.lazy_names import lazy_exports

HOMES = {
    "RuleBasedABS": "abs_rule",
    "FRICTION_RANGE": "friction_estimation",
    "FrictionEstimator": "friction_estimation",
    "PeakSlipTable": "friction_estimation",
    "ABS_MIN_SPEED": "slip_control",
    "SlipPI": "slip_control",
    "SlipSlidingMode": "slip_control",
    "SlipTarget": "slip_control",
    "require_slip_target": "slip_control",
    "TractionControl": "tcs",
}
"""Public name → the module of this package that defines it (each module's ``__all__``)."""

__all__ = sorted(HOMES)
__getattr__, __dir__ = lazy_exports(__name__, HOMES)
