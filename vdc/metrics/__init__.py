"""Metrics that judge a run: handling (FMVSS 126, ISO 7401, roll), braking, paths, ride."""

from vdc.metrics.braking import (
    MOTOR_EFFICIENCY,
    ideal_stopping_distance,
    longest_lock,
    mean_fully_developed_deceleration,
    regenerated_energy,
    slip_tracking_rms,
    stopping_distance,
)
from vdc.metrics.handling import (
    FMVSS126_DISPLACEMENT_LIMIT,
    FMVSS126_RATIO_LIMITS,
    CircleUndersteer,
    SineWithDwellMetrics,
    StepResponseMetrics,
    circle_understeer_gradient,
    handwheel_angle_at,
    peak_roll_angle,
    sine_with_dwell_metrics,
    step_response_metrics,
    two_wheel_lift_time,
    understeer_gradient_at,
    wheel_lift_time,
)
from vdc.metrics.path import cone_hits, path_deviation
from vdc.metrics.ride import (
    dynamic_tire_load_ratio,
    iso2631_wk_response,
    rms,
    weighted_rms_acceleration,
)
from vdc.metrics.rollover import (
    peak_load_transfer_ratio,
    rollover_index,
    static_stability_factor,
)

__all__ = [
    "MOTOR_EFFICIENCY",
    "CircleUndersteer",
    "FMVSS126_DISPLACEMENT_LIMIT",
    "FMVSS126_RATIO_LIMITS",
    "SineWithDwellMetrics",
    "StepResponseMetrics",
    "circle_understeer_gradient",
    "cone_hits",
    "dynamic_tire_load_ratio",
    "handwheel_angle_at",
    "peak_load_transfer_ratio",
    "rollover_index",
    "static_stability_factor",
    "understeer_gradient_at",
    "ideal_stopping_distance",
    "iso2631_wk_response",
    "longest_lock",
    "mean_fully_developed_deceleration",
    "path_deviation",
    "regenerated_energy",
    "peak_roll_angle",
    "rms",
    "sine_with_dwell_metrics",
    "slip_tracking_rms",
    "step_response_metrics",
    "stopping_distance",
    "weighted_rms_acceleration",
    "two_wheel_lift_time",
    "wheel_lift_time",
]
