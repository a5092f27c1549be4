"""SI units of the plants' signals, for axis labels, tables and reports.

A per-corner signal (``brake_torque_fl``, ``suspension_travel_rear``) has the unit of its base
name. A name not in the table has no unit known to vdc and is labelled without one, never
with a guessed unit.
"""

from __future__ import annotations

from vdc.conventions import WHEELS

__all__ = ["SIGNAL_UNITS", "axis_label", "signal_unit"]

CORNER_SUFFIXES = (*WHEELS, "front", "rear")
"""Suffixes of per-corner and per-axle signals."""

SIGNAL_UNITS: dict[str, str] = {
    # planar vehicle and bicycle
    "x_position": "m", "y_position": "m", "yaw_angle": "rad", "vx": "m/s", "vy": "m/s",
    "speed": "m/s", "yaw_rate": "rad/s", "side_slip": "rad", "steer_front": "rad",
    "steer_rear": "rad", "lateral_acceleration": "m/s²", "longitudinal_acceleration": "m/s²",
    "load_transfer_ax": "m/s²", "load_transfer_ay": "m/s²", "yaw_moment": "N m",
    "roll_angle": "rad", "roll_rate": "rad/s", "roll_moment": "N m",
    "load_transfer_ratio": "-",
    # wheels and tyres
    "wheel_speed": "rad/s", "drive_torque": "N m", "brake_torque": "N m", "mu": "-",
    "longitudinal_slip": "-", "braking_slip": "-", "slip_angle": "rad", "tire_force_x": "N",
    "tire_force_y": "N", "normal_load": "N",
    # actuators
    "brake_pressure": "Pa", "brake_pressure_command": "Pa", "engine_torque": "N m",
    "drive_torque_command": "N m", "actuator_force": "N",
    # ride
    "heave": "m", "heave_velocity": "m/s", "heave_acceleration": "m/s²", "pitch_angle": "rad",
    "pitch_rate": "rad/s", "pitch_acceleration": "rad/s²", "roll_acceleration": "rad/s²",
    "body_acceleration": "m/s²", "suspension_travel": "m", "tire_deflection": "m",
    "dynamic_tire_force": "N", "road_displacement": "m", "wheel_displacement": "m",
    "wheel_velocity": "m/s",
}
"""Base signal name → SI unit ("-" for a dimensionless signal)."""


def signal_unit(name: str) -> str | None:
    """The SI unit of signal ``name``, or ``None`` when vdc does not know it."""
    if name in SIGNAL_UNITS:
        return SIGNAL_UNITS[name]
    base, _, suffix = name.rpartition("_")
    if suffix in CORNER_SUFFIXES and base in SIGNAL_UNITS:
        return SIGNAL_UNITS[base]
    return None


def axis_label(name: str) -> str:
    """``"yaw_rate [rad/s]"``; the bare name when the unit is unknown."""
    unit = signal_unit(name)
    return f"{name} [{unit}]" if unit else name
