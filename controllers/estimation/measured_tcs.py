"""TCS closed on what a car measures: wheel-speed sensors, the IMU and the speed estimate.

:func:`tcs_on_measurements` returns the controllers of a run in the order the loop samples
them (sensors, the estimator, TCS): TCS reads ``vx_estimate`` for ``vx`` and the wheel-speed
sensors' readings for its driven wheels, nothing of the plant's truth. The speed estimate
knows the driven wheels (the undriven ones roll freely whatever TCS does) and lets the
accelerometer carry it through the launch.

Its settings differ from the ideal-measurement defaults of
:class:`~controllers.slip.tcs.TractionControl` where the readings ask for it (measured over
10 sensor seeds on the split-μ launch, 0.2 left / 0.9 right: at least 0.85 of the traction
limit, slip within 0.016 of its target above 10 km/h): integral gains 8e3 and proportional
gains 700 instead of 1e5 and 300 (a reading is a tooth or more old: the ideal gains
oscillate), a 2 ms sample, and the slip floor speed 2 m/s (below it TCS regulates the speed
difference, which the sensors resolve, not the slip, which they do not).
"""

from __future__ import annotations

from controllers.estimation.vehicle_speed import VehicleSpeedEstimator
from controllers.slip.tcs import TractionControl
from vdc.params import VehicleParams
from vdc.sensors import IMU, WheelSpeedSensor
from vdc.simulation.measured import Measured

__all__ = ["MEASURED_TCS_SETTINGS", "tcs_on_measurements"]

MEASURED_TCS_SETTINGS = {"brake_gain": 8e3, "engine_gain": 8e3, "brake_kp": 700.0,
                         "engine_kp": 700.0, "slip_floor_speed": 2.0}
"""The TractionControl settings for sensor readings (module docstring)."""


def tcs_on_measurements(vehicle: VehicleParams, seed: int = 0, dt: float = 0.002,
                        driven: tuple[str, ...] = ("fl", "fr"),
                        **tcs_options) -> dict[str, object]:
    """Sensors, speed estimator and TCS, by name, for :func:`vdc.simulate`.

    Parameters
    ----------
    vehicle : VehicleParams
    seed : int
        Seed of the sensors (each draws its own stream from it).
    dt : float
        [s] sample time of the sensors, the estimator and TCS.
    driven : tuple of str
        The driven wheels (left, right).
    **tcs_options
        TractionControl settings over :data:`MEASURED_TCS_SETTINGS`.
    """
    controller = TractionControl(vehicle=vehicle, dt=dt, driven=tuple(driven),
                                 **{**MEASURED_TCS_SETTINGS, **tcs_options})
    wheel_speeds = {f"wheel_speed_{w}": f"wheel_speed_measured_{w}" for w in driven}
    return {
        "wheel_speed_sensors": WheelSpeedSensor(dt=dt, seed=seed),
        "imu": IMU(dt=dt, seed=seed + 1),
        "speed_estimator": VehicleSpeedEstimator(vehicle=vehicle, dt=dt, driven=tuple(driven)),
        "tcs": Measured(controller, {"vx": "vx_estimate", **wheel_speeds}),
    }
