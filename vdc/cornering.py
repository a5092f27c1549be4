"""Steady-state cornering of the linear bicycle model: understeer gradient and its consequences.

All functions take a :class:`~vdc.params.VehicleParams` and use its per-axle cornering
stiffnesses C_f, C_r [N/rad], mass m, axle distances l_f, l_r and wheelbase L = l_f + l_r.
The understeer gradient

    K = (m / L) (l_r / C_f − l_f / C_r) = W_f / (g C_f) − W_r / (g C_r)   [rad/(m/s²)]

with the static axle loads W_f = m g l_r / L and W_r = m g l_f / L decides everything else: the
steady-state steer angle on a circle of radius R at lateral acceleration a_y = v_x² / R is

    δ = L / R + K a_y,

so the steady-state gains from the front road-wheel steer angle δ are (G = L + K v_x²)

    r / δ = v_x / G,  a_y / δ = v_x² / G,  (1/R) / δ = 1 / G,
    β / δ = (l_r − l_f m v_x² / (L C_r)) / G.

K > 0 is understeer (characteristic speed √(L/K), where δ = 2 L/R), K < 0 oversteer (critical
speed √(−L/K), where G = 0 and the vehicle becomes unstable), K = 0 neutral steer.

References
----------
Lecture note #2, slides 74–84. Gillespie, *Fundamentals of Vehicle Dynamics*, 1992, ch. 6.
Rajamani, *Vehicle Dynamics and Control*, 2nd ed., 2012, sec. 3.4–3.5.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike

from vdc.conventions import GRAVITY
from vdc.errors import ParameterError
from vdc.params import VehicleParams
from vdc.validation import instance_argument, nonnegative_argument, positive_argument

__all__ = [
    "ackermann_angle",
    "characteristic_speed",
    "constant_radius_curve",
    "constant_speed_curve",
    "critical_speed",
    "curvature_gain",
    "lateral_acceleration_gain",
    "side_slip_gain",
    "side_slip_gain_expression",
    "steer_angle_for_radius",
    "understeer_gradient",
    "understeer_gradient_deg_per_g",
    "yaw_rate_gain",
]


def understeer_gradient(vehicle: VehicleParams) -> float:
    """Understeer gradient K = (m / L)(l_r / C_f − l_f / C_r) [rad/(m/s²)].

    Positive: understeer; zero: neutral steer; negative: oversteer.

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle (wheelbase, mass split and axle cornering stiffnesses).
    """
    instance_argument("vehicle", vehicle, VehicleParams)
    v = vehicle
    return v.mass / v.wheelbase * (
        v.lr / v.cornering_stiffness_front - v.lf / v.cornering_stiffness_rear
    )


def understeer_gradient_deg_per_g(vehicle: VehicleParams) -> float:
    """Understeer gradient in the test-track unit [deg/g]: K g · 180/π.

    Equal to the lecture's K = W_f/C_f − W_r/C_r (slide 78) with the static axle loads W [N]
    and the axle cornering stiffnesses C [N/rad], converted from rad to degrees.

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle (wheelbase, mass split and axle cornering stiffnesses).
    """
    return math.degrees(understeer_gradient(vehicle) * GRAVITY)


def _gain_denominator(vehicle: VehicleParams, vx: float) -> float:
    """G = L + K v_x² [m], checked to be positive (a steady state exists)."""
    speed = nonnegative_argument("vx", vx, "m/s")
    limit = critical_speed(vehicle)
    if speed >= limit:
        raise ParameterError(
            f"vx = {speed!r} m/s is at or above the critical speed {limit:.4g} m/s of this "
            "oversteering vehicle: the linear model is unstable there and has no steady state"
        )
    return vehicle.wheelbase + understeer_gradient(vehicle) * speed**2


def yaw_rate_gain(vehicle: VehicleParams, vx: float) -> float:
    """Steady-state yaw-rate gain r/δ = v_x / (L + K v_x²) [1/s].

    Parameters
    ----------
    vehicle : VehicleParams
    vx : float
        Forward speed v_x [m/s], >= 0 and below the critical speed.
    """
    return float(vx) / _gain_denominator(vehicle, vx)


def lateral_acceleration_gain(vehicle: VehicleParams, vx: float) -> float:
    """Steady-state lateral-acceleration gain a_y/δ = v_x² / (L + K v_x²) [m/s² per rad].

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle (wheelbase, mass split and axle cornering stiffnesses).
    vx : float
        Forward speed v_x [m/s].
    """
    return float(vx) ** 2 / _gain_denominator(vehicle, vx)


def curvature_gain(vehicle: VehicleParams, vx: float) -> float:
    """Steady-state path-curvature gain (1/R)/δ = 1 / (L + K v_x²) [1/m per rad].

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle (wheelbase, mass split and axle cornering stiffnesses).
    vx : float
        Forward speed v_x [m/s].
    """
    return 1.0 / _gain_denominator(vehicle, vx)


def side_slip_gain(vehicle: VehicleParams, vx: float) -> float:
    """Steady-state side-slip gain β/δ = (l_r − l_f m v_x² / (L C_r)) / (L + K v_x²) [-].

    β at the centre of gravity changes sign at v_x = √(l_r L C_r / (l_f m)).

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle (wheelbase, mass split and axle cornering stiffnesses).
    vx : float
        Forward speed v_x [m/s].
    """
    _gain_denominator(vehicle, vx)  # a steady state exists
    return side_slip_gain_expression(vehicle, float(vx))


def side_slip_gain_expression(vehicle: VehicleParams, vx):
    """:func:`side_slip_gain` on numbers or CasADi symbols, unchecked: the caller keeps v_x
    below the critical speed (any v_x for an understeering vehicle).

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle (wheelbase, mass split and axle cornering stiffnesses).
    vx : float or casadi.SX
        Forward speed v_x [m/s].
    """
    v = vehicle
    rear_term = v.lf * v.mass * vx ** 2 / (v.wheelbase * v.cornering_stiffness_rear)
    return (v.lr - rear_term) / (v.wheelbase + understeer_gradient(v) * vx**2)


def characteristic_speed(vehicle: VehicleParams) -> float:
    """Characteristic speed √(L / K) [m/s] of an understeering vehicle.

    At this speed the steady-state steer angle is twice the Ackermann angle and the yaw-rate
    gain r/δ is largest. For neutral or oversteering vehicles (K <= 0) the steer angle never
    reaches twice the Ackermann angle: the result is ``inf``.

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle (wheelbase, mass split and axle cornering stiffnesses).
    """
    gradient = understeer_gradient(vehicle)
    return math.sqrt(vehicle.wheelbase / gradient) if gradient > 0 else math.inf


def critical_speed(vehicle: VehicleParams) -> float:
    """Critical speed √(−L / K) [m/s] of an oversteering vehicle.

    Above it the linear bicycle model is unstable (one real pole in the right half plane) and
    the steady-state steer angle for any circle is zero or negative. Understeering and
    neutral-steer vehicles (K >= 0) are stable at every speed in the linear model: the result
    is ``inf``.

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle (wheelbase, mass split and axle cornering stiffnesses).
    """
    gradient = understeer_gradient(vehicle)
    return math.sqrt(-vehicle.wheelbase / gradient) if gradient < 0 else math.inf


def ackermann_angle(vehicle: VehicleParams, radius: float) -> float:
    """Ackermann (kinematic, low-speed) road-wheel steer angle L / R [rad] (slide 74).

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle (wheelbase L).
    radius : float
        Turn radius R [m] > 0; the small-angle form requires R ≫ L.

    """
    instance_argument("vehicle", vehicle, VehicleParams)
    return vehicle.wheelbase / positive_argument("radius", radius, "m")


def steer_angle_for_radius(vehicle: VehicleParams, radius: float, vx: float) -> float:
    """Steady-state road-wheel steer angle δ = L/R + K v_x²/R [rad] for a circle at speed v_x.

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle (wheelbase, mass split and axle cornering stiffnesses).
    radius : float
        Turn radius R [m] > 0.
    vx : float
        Forward speed v_x [m/s] >= 0.

    """
    speed = nonnegative_argument("vx", vx, "m/s")
    return ackermann_angle(vehicle, radius) + understeer_gradient(vehicle) * speed**2 / radius


def _accelerations(lateral_acceleration: ArrayLike) -> np.ndarray:
    values = np.asarray(lateral_acceleration, dtype=float)
    if not np.all(np.isfinite(values)) or np.any(values < 0):
        raise ParameterError(
            "lateral_acceleration must hold finite values >= 0 [m/s²]; got "
            f"{np.asarray(lateral_acceleration)!r:.80}"
        )
    return values


def constant_radius_curve(
    vehicle: VehicleParams, radius: float, lateral_acceleration: ArrayLike
) -> np.ndarray:
    """Steer angle against lateral acceleration on a circle of fixed radius (ISO 4138) [rad].

    δ(a_y) = L/R + K a_y: the speed rises along the curve as v_x = √(a_y R). The slope
    dδ/da_y is the understeer gradient K.

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle (wheelbase, mass split and axle cornering stiffnesses).
    radius : float
        Circle radius R [m] > 0.
    lateral_acceleration : array_like
        Steady-state lateral accelerations a_y [m/s²] >= 0.

    """
    accelerations = _accelerations(lateral_acceleration)
    return ackermann_angle(vehicle, radius) + understeer_gradient(vehicle) * accelerations


def constant_speed_curve(
    vehicle: VehicleParams, vx: float, lateral_acceleration: ArrayLike
) -> np.ndarray:
    """Steer angle against lateral acceleration at fixed speed, radius varied (ISO 4138) [rad].

    δ(a_y) = (L / v_x² + K) a_y, since R = v_x² / a_y. The slope minus L/v_x² is K.

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle (wheelbase, mass split and axle cornering stiffnesses).
    vx : float
        Forward speed v_x [m/s] > 0.
    lateral_acceleration : array_like
        Steady-state lateral accelerations a_y [m/s²] >= 0.

    """
    gradient = understeer_gradient(vehicle)
    speed = positive_argument("vx", vx, "m/s")
    accelerations = _accelerations(lateral_acceleration)
    return (vehicle.wheelbase / speed**2 + gradient) * accelerations
