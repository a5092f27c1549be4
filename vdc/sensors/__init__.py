"""Sensors of the sampled loop: what a real car measures, read from the plant's true signals.

They drive no plant input; each publishes ``<signal>_measured`` for the estimators
(:mod:`controllers.estimation`) and the controllers after it
(:class:`vdc.simulation.measured.Measured`).
"""

from vdc.sensors.channels import BrakePressureSensor, SteeringAngleSensor
from vdc.sensors.imu import IMU
from vdc.sensors.wheel_speed import WheelSpeedSensor

__all__ = ["IMU", "BrakePressureSensor", "SteeringAngleSensor", "WheelSpeedSensor"]
