"""Optimal-control design: LQR (continuous and discrete, weights by signal name, checks
before the Riccati solver), gain schedules over v_x, and the run-time state feedback.
"""

from controllers.lazy_names import lazy_exports

HOMES = {
    "SYMMETRY_TOLERANCE": "design_checks",
    "require_detectable": "design_checks",
    "require_finite_matrix": "design_checks",
    "require_stabilizable": "design_checks",
    "unstable_modes": "design_checks",
    "weight_matrix": "design_checks",
    "GainSchedule": "gain_schedule",
    "scheduled_lqr": "gain_schedule",
    "LQRDesign": "lqr",
    "lqr": "lqr",
    "output_weight_terms": "lqr",
    "select_inputs": "lqr",
    "INTEGRAL_SUFFIX": "state_feedback",
    "StateFeedback": "state_feedback",
    "signal_value": "state_feedback",
}
"""Public name → the module of this package that defines it (each module's ``__all__``)."""

__all__ = sorted(HOMES)
__getattr__, __dir__ = lazy_exports(__name__, HOMES)
