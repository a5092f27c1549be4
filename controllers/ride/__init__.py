"""Ride control: skyhook, groundhook and hybrid damping (active, continuous and on/off
semi-active), and the H2 active suspension by LQR on the road-velocity model
(:func:`linear_models.road_noise.quarter_car_road_velocity`) closed as state feedback.
"""

from controllers.lazy_names import lazy_exports

HOMES = {
    "ActiveAntiRollBar": "active_anti_roll_bar",
    "ROLL_MODELS": "active_anti_roll_bar",
    "roll_feedback_design": "active_anti_roll_bar",
    "DEFAULT_FORCE_WEIGHT": "h2_suspension",
    "DEFAULT_QUARTER_CAR": "h2_suspension",
    "DEFAULT_WEIGHTS": "h2_suspension",
    "H2Suspension": "h2_suspension",
    "default_weights": "h2_suspension",
    "h2_suspension": "h2_suspension",
    "HOOK_MODES": "hook_damping",
    "HookDamping": "hook_damping",
    "groundhook": "hook_damping",
    "skyhook": "hook_damping",
    "RoadPreview": "road_preview",
    "STROKE_SLACK_WEIGHTS": "suspension_mpc",
    "suspension_mpc": "suspension_mpc",
}
"""Public name → the module of this package that defines it (each module's ``__all__``)."""

__all__ = sorted(HOMES)
__getattr__, __dir__ = lazy_exports(__name__, HOMES)
