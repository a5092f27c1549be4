"""Chassis control beyond the brakes: active rear-wheel steering (with an optional active
front-steer overlay), torque vectoring (a left/right drive-torque split within the motors'
and the tyres' limits) and rollover stability control (the outer front wheel braked on the
predicted load-transfer ratio), the coordinator that shares one yaw moment between the
vectoring, the rear steer and the brakes, and regenerative braking blended with the friction
brakes in front of ABS; closed around the planar car by its input names.
"""

from controllers.lazy_names import lazy_exports

HOMES = {
    "DEFAULT_REAR_STEER_WEIGHTS": "rear_steer",
    "RearWheelSteering": "rear_steer",
    "RolloverStabilityControl": "rollover",
    "RegenerativeBraking": "regen",
    "regeneration_fade": "regen",
    "AXLES": "torque_vectoring",
    "ChassisCoordinator": "coordinator",
    "CoordinatorRecord": "coordinator",
    "TorqueVectoring": "torque_vectoring",
    "wheel_torque_limit": "torque_vectoring",
    "yaw_tracking": "torque_vectoring",
    "rear_steer_design_model": "rear_steer",
    "zero_side_slip_ratio": "rear_steer",
}
"""Public name → the module of this package that defines it (each module's ``__all__``)."""

__all__ = sorted(HOMES)
__getattr__, __dir__ = lazy_exports(__name__, HOMES)
