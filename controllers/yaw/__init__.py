"""Yaw stability control: ESC with its bounded yaw-rate reference and activation logic, the
yaw-moment laws (LQR, MPC, sliding mode) and the brake allocations (single wheel, QP).
"""

from controllers.lazy_names import lazy_exports

HOMES = {
    "QPAllocation": "brake_allocation",
    "SingleWheelAllocation": "brake_allocation",
    "brake_force_limits": "brake_allocation",
    "yaw_moment_arms": "brake_allocation",
    "ALLOCATIONS": "esc",
    "ESC": "esc",
    "UPPER_LEVELS": "esc",
    "ActivationLogic": "esc_reference",
    "YAW_RATE_BOUND_FACTOR": "esc_reference",
    "YawRateReference": "esc_reference",
    "BrakeAllocation": "interfaces",
    "YawMomentLaw": "interfaces",
    "DEFAULT_MOMENT_WEIGHT": "yaw_moment",
    "DEFAULT_SPEEDS": "yaw_moment",
    "DEFAULT_TRACKING_WEIGHTS": "yaw_moment",
    "LQRYawMoment": "yaw_moment",
    "SlidingModeYawMoment": "yaw_moment",
    "TrackingLawSettings": "yaw_moment",
    "tracking_weights": "yaw_moment",
    "yaw_tracking_model": "yaw_moment",
    "MPCYawMoment": "yaw_moment_mpc",
}
"""Public name → the module of this package that defines it (each module's ``__all__``)."""

__all__ = sorted(HOMES)
__getattr__, __dir__ = lazy_exports(__name__, HOMES)
