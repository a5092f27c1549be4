"""Chassis control beyond the brakes: active rear-wheel steering (with an optional active
front-steer overlay), closed around ``PlanarVehicle(rear_steer=True)`` by its input names.
"""

from controllers.lazy_names import lazy_exports

HOMES = {
    "DEFAULT_REAR_STEER_WEIGHTS": "rear_steer",
    "RearWheelSteering": "rear_steer",
    "rear_steer_design_model": "rear_steer",
    "zero_side_slip_ratio": "rear_steer",
}
"""Public name → the module of this package that defines it (each module's ``__all__``)."""

__all__ = sorted(HOMES)
__getattr__, __dir__ = lazy_exports(__name__, HOMES)
