"""ESC closed on what a car measures: sensors, speed, side-slip, wheel-load and μ estimates.

:func:`esc_on_measurements` returns the controllers of a run in the order the loop samples
them: wheel-speed sensors, IMU, steering-angle and pressure sensors; the speed estimate, the
side-slip filter (:class:`~controllers.estimation.side_slip_ekf.SideSlipEKF` on the plant's
own bicycle model), the wheel loads and the road friction fused from the wheels and the
filter; then ESC, which reads all of it through :class:`~vdc.simulation.measured.Measured` (nothing
of the plant's truth, and no μ told: ``friction_signal="mu_estimate"``).
"""

from __future__ import annotations

from controllers.estimation.road_friction import RoadFrictionEstimator
from controllers.estimation.side_slip_ekf import SideSlipEKF
from controllers.estimation.vehicle_speed import VehicleSpeedEstimator
from controllers.estimation.wheel_loads import WheelLoadEstimator
from controllers.yaw.esc import ESC
from vdc.conventions import WHEELS
from vdc.errors import ConfigError
from vdc.plants import NonlinearBicycle, PlanarVehicle
from vdc.sensors import IMU, BrakePressureSensor, SteeringAngleSensor, WheelSpeedSensor
from vdc.simulation.measured import Measured
from vdc.validation import instance_argument

__all__ = ["esc_on_measurements"]


def esc_on_measurements(plant: PlanarVehicle, seed: int = 0, dt: float = 0.01,
                        **esc_options) -> dict[str, object]:
    """Sensors, estimators and ESC, by name, for :func:`vdc.simulate`.

    Parameters
    ----------
    plant : PlanarVehicle
        The vehicle plant: its vehicle and tyre make the estimators' models, its bicycle
        parameters ESC's design model.
    seed : int
        Seed of the sensors (each draws its own stream from it).
    dt : float
        [s] sample time of the sensors, the estimators and ESC.
    **esc_options
        ESC settings (``upper``, ``allocation``, ``state_weights``, ...).
    """
    instance_argument("plant", plant, PlanarVehicle)
    vehicle = plant.vehicle
    esc = ESC(plant.bicycle_parameters(), dt=dt, friction_signal="mu_estimate",
              **esc_options)
    if "tire_force_y_fl" in esc.reads:
        raise ConfigError("the QP allocation reads the tyres' lateral forces, which no "
                          "estimator here gives; use allocation='single_wheel'")
    sources = {"vx": "vx_estimate", "vy": "vy_estimate", "yaw_rate": "yaw_rate_measured",
               "side_slip": "side_slip_estimate", "steer_front": "steer_front_measured",
               "mu_estimate": "mu_estimate",
               **{f"normal_load_{w}": f"normal_load_estimate_{w}" for w in WHEELS}}
    return {
        "wheel_speed_sensors": WheelSpeedSensor(dt=dt, seed=seed),
        "imu": IMU(dt=dt, seed=seed + 1),
        "steering_sensor": SteeringAngleSensor(dt=dt, seed=seed + 2),
        "pressure_sensors": BrakePressureSensor(dt=dt, seed=seed + 3),
        "speed_estimator": VehicleSpeedEstimator(vehicle=vehicle, dt=dt),
        "side_slip_filter": SideSlipEKF(model=NonlinearBicycle(vehicle=vehicle,
                                                               tire=plant.tire), dt=dt),
        "wheel_loads": WheelLoadEstimator(vehicle=vehicle, dt=dt),
        "friction": RoadFrictionEstimator(vehicle=vehicle, tire=plant.tire, lateral=True,
                                          dt=dt),
        "esc": Measured(esc, sources),
    }
