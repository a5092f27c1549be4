"""Estimation: controllers of the sampled loop that drive no plant input and publish
``<signal>_estimate`` from the sensors' readings (:mod:`vdc.sensors`): the vehicle speed, the
side slip (a kinematic observer; an EKF on the plant's own bicycle model, with road friction),
the wheel loads, the road friction fused from the wheels and the filter; and the chains that
close ABS, TCS and ESC on them (``abs_on_measurements``, ``tcs_on_measurements``,
``esc_on_measurements``).
"""

from controllers.lazy_names import lazy_exports

HOMES = {
    "MEASURED_ABS_SETTINGS": "measured_abs",
    "abs_on_measurements": "measured_abs",
    "esc_on_measurements": "measured_esc",
    "MEASURED_TCS_SETTINGS": "measured_tcs",
    "tcs_on_measurements": "measured_tcs",
    "RoadFrictionEstimator": "road_friction",
    "SideSlipEKF": "side_slip_ekf",
    "KinematicSideSlipObserver": "side_slip_observer",
    "VehicleSpeedEstimator": "vehicle_speed",
    "WheelLoadEstimator": "wheel_loads",
}
"""Public name → the module of this package that defines it (each module's ``__all__``)."""

__all__ = sorted(HOMES)
__getattr__, __dir__ = lazy_exports(__name__, HOMES)
