"""ABS closed on what a car measures: wheel-speed, IMU and pressure sensors, the speed estimate.

:func:`abs_on_measurements` returns the controllers of a run, in the order the loop samples
them (sensors, the estimator, the ABS): the ABS reads ``vx_estimate`` for ``vx``, the
wheel-speed sensors' readings for ``wheel_speed_<w>`` and the pressure sensors' for
``brake_pressure_<w>``, and nothing of the plant's truth.

Its settings differ from the ideal-measurement defaults of
:class:`~controllers.slip.abs_rule.RuleBasedABS` where the readings ask for it (measured over
10 sensor seeds at μ 0.9/0.6/0.35/0.2, the largest stopping distance 1.14 × v²/(2 μ g)):
the wheel acceleration is low-pass filtered (τ_a = 6 ms: tooth-pitch errors differenced over
a sample read as tens of m/s²); no release on deceleration below 4 % slip (λ_min) and the
slip release at 5 % (λ_max), which together keep the readings' noise from releasing early.
"""

from __future__ import annotations

from controllers.estimation.vehicle_speed import VehicleSpeedEstimator
from controllers.slip.abs_rule import RuleBasedABS
from vdc.conventions import WHEELS
from vdc.params import VehicleParams
from vdc.sensors import IMU, BrakePressureSensor, WheelSpeedSensor
from vdc.simulation.measured import Measured

__all__ = ["MEASURED_ABS_SETTINGS", "abs_on_measurements"]

MEASURED_ABS_SETTINGS = {"acceleration_time_constant": 0.006, "slip_minimum": 0.04,
                         "slip_release": 0.05}
"""The RuleBasedABS settings for sensor readings (module docstring)."""


def abs_on_measurements(vehicle: VehicleParams, seed: int = 0, dt: float = 0.002,
                        **abs_options) -> dict[str, object]:
    """Sensors, speed estimator and ABS, by name, for :func:`vdc.simulate`.

    Parameters
    ----------
    vehicle : VehicleParams
    seed : int
        Seed of every sensor (each draws its own stream from it).
    dt : float
        [s] sample time of the sensors, the estimator and the ABS.
    **abs_options
        RuleBasedABS settings over :data:`MEASURED_ABS_SETTINGS`.
    """
    wheel_speeds = {f"wheel_speed_{w}": f"wheel_speed_measured_{w}" for w in WHEELS}
    pressures = {f"brake_pressure_{w}": f"brake_pressure_measured_{w}" for w in WHEELS}
    controller = RuleBasedABS(vehicle=vehicle, dt=dt, **{**MEASURED_ABS_SETTINGS, **abs_options})
    return {
        "wheel_speed_sensors": WheelSpeedSensor(dt=dt, seed=seed),
        "imu": IMU(dt=dt, seed=seed + 1),
        "pressure_sensors": BrakePressureSensor(dt=dt, seed=seed + 2),
        "speed_estimator": VehicleSpeedEstimator(vehicle=vehicle, dt=dt),
        "abs": Measured(controller, {"vx": "vx_estimate", **wheel_speeds, **pressures}),
    }
