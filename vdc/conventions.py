"""Conventions that hold everywhere in vdc: axes, gravity, wheel order and slip definitions.

Axes are ISO 8855: x forward, y left, z up; yaw rate, steer angle and roll are positive
counter-clockwise by the right-hand rule. SI units and radians throughout.

Two longitudinal slip definitions are named functions, never an implicit sign flip:

- :func:`longitudinal_slip` κ = (ωR − v_x) / max(|v_x|, v_min): positive when driving, negative
  when braking (Pacejka, SAE J670). Tyre models take κ.
- :func:`braking_slip` λ = −κ: in [0, 1] while braking, 1 for a locked wheel (ABS literature,
  the lecture's deceleration form).
- :func:`traction_slip` (ωR − v_x) / max(|ωR|, v_min): the lecture's acceleration form, in
  [0, 1] while driving, 1 for a wheel spinning at standstill.

The slip angle of a wheel is α = δ − atan(v_y,w / max(|v_x,w|, v_min)) with the wheel-centre
velocity (v_x,w, v_y,w) in body axes; positive α gives positive lateral force.

References
----------
ISO 8855:2011, Road vehicles — Vehicle dynamics and road-holding ability — Vocabulary.
R. Rajamani, Vehicle Dynamics and Control, Springer, 2006, sec. 2.2 and 13.1.
H. B. Pacejka, Tire and Vehicle Dynamics, 3rd ed., Butterworth-Heinemann, 2012, sec. 1.2.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import NamedTuple, Protocol

from vdc import backend as bk

__all__ = [
    "CONTROL_INPUT",
    "GRAVITY",
    "MEASURED_DISTURBANCE",
    "PARAMETER",
    "SIGNAL_ROLES",
    "V_MIN",
    "WHEELS",
    "CornerGeometry",
    "Corners",
    "braking_slip",
    "corner_positions",
    "corner_signal_names",
    "corner_velocities",
    "longitudinal_slip",
    "slip_angles",
    "traction_slip",
]

GRAVITY = 9.80665
"""Standard gravity g [m/s²] (ISO 80000-3)."""

V_MIN = 0.1
"""Default low-speed regularisation v_min [m/s] of the slip denominators.

Below this speed the slip denominator is held at ``V_MIN`` so slip stays finite at standstill;
above it the definitions are exact.
"""

WHEELS = ("fl", "fr", "rl", "rr")
"""Wheel order: 0 front-left, 1 front-right, 2 rear-left, 3 rear-right."""

CONTROL_INPUT = "control"
"""Role of an input a controller commands (yaw moment, brake torque, rear steer)."""
MEASURED_DISTURBANCE = "disturbance"
"""Role of an input that acts on the system but is not commanded: the driver's steer, the road,
the wind. A controller may measure it and feed it forward."""
PARAMETER = "parameter"
"""Role of an input that sets a condition of the model rather than a force: road friction μ."""
SIGNAL_ROLES = (CONTROL_INPUT, MEASURED_DISTURBANCE, PARAMETER)
"""The roles an input can have. They are declared where a model is built (a plant's
``input_roles``, a linear model's ``input_roles`` attribute), never inferred from a name."""


def corner_signal_names(base: str, corners: Sequence[str] = WHEELS) -> tuple[str, ...]:
    """Per-corner signal names ``base_<corner>``: ``brake_torque_fl``, ... .

    A corner named ``""`` (a single-wheel or quarter-car model) and an empty ``corners`` both
    give the plain ``base``.

    Parameters
    ----------
    base : str
        The signal's name without its corner (``brake_torque``).
    corners : sequence of str
        The corners (``fl``, ``fr``, ``rl``, ``rr``; ``""`` for a single corner).
    """
    if not corners:
        return (base,)
    return tuple(f"{base}_{corner}" if corner else base for corner in corners)


class Corners(NamedTuple):
    """One value per wheel, in the order of :data:`WHEELS`.

    Parameters
    ----------
    fl, fr, rl, rr : object
        The values of the front-left, front-right, rear-left and rear-right wheels.
    """

    fl: object
    fr: object
    rl: object
    rr: object


class CornerGeometry(Protocol):
    """What corner kinematics needs of a vehicle (``VehicleParams`` provides it)."""

    lf: float
    lr: float
    track_front: float
    track_rear: float


def longitudinal_slip(wheel_speed, wheel_radius, vx, v_min: float = V_MIN):
    """Longitudinal slip κ = (ω R − v_x) / max(|v_x|, v_min) [-].

    Parameters
    ----------
    wheel_speed
        Wheel spin rate ω [rad/s].
    wheel_radius
        Effective rolling radius R [m].
    vx
        Longitudinal speed of the wheel centre in wheel axes v_x [m/s].
    v_min
        Low-speed regularisation of the denominator [m/s].

    Returns
    -------
    κ: positive when driving, negative when braking, −1 for a locked wheel (Pacejka sec. 1.2).
    """
    return (wheel_speed * wheel_radius - vx) / bk.safe_positive(bk.abs_(vx), v_min)


def braking_slip(wheel_speed, wheel_radius, vx, v_min: float = V_MIN):
    """Braking slip λ = −κ = (v_x − ω R) / max(|v_x|, v_min) [-], 1 for a locked wheel.

    The lecture's deceleration form (slide 12); same parameters as :func:`longitudinal_slip`.

    Parameters
    ----------
    wheel_speed : float, numpy.ndarray or casadi.SX
        Wheel spin rate ω [rad/s].
    wheel_radius : float
        Effective rolling radius R [m].
    vx : float, numpy.ndarray or casadi.SX
        Longitudinal speed of the wheel centre in wheel axes v_x [m/s].
    v_min : float
        Low-speed regularisation of the denominator [m/s].
    """
    return -longitudinal_slip(wheel_speed, wheel_radius, vx, v_min)


def traction_slip(wheel_speed, wheel_radius, vx, v_min: float = V_MIN):
    """Traction slip (ω R − v_x) / max(|ω R|, v_min) [-], 1 for a wheel spinning at standstill.

    The lecture's acceleration form (slide 12); same parameters as :func:`longitudinal_slip`.

    Parameters
    ----------
    wheel_speed : float, numpy.ndarray or casadi.SX
        Wheel spin rate ω [rad/s].
    wheel_radius : float
        Effective rolling radius R [m].
    vx : float, numpy.ndarray or casadi.SX
        Longitudinal speed of the wheel centre in wheel axes v_x [m/s].
    v_min : float
        Low-speed regularisation of the denominator [m/s].
    """
    circumferential = wheel_speed * wheel_radius
    return (circumferential - vx) / bk.safe_positive(bk.abs_(circumferential), v_min)


def corner_positions(vehicle: CornerGeometry) -> tuple[Corners, Corners]:
    """Wheel-centre positions relative to the centre of gravity, (x_i, y_i) [m].

    x_fl = x_fr = l_f, x_rl = x_rr = −l_r; y_fl = t_f/2, y_fr = −t_f/2, y_rl = t_r/2,
    y_rr = −t_r/2 (ISO 8855, y to the left).

    Parameters
    ----------
    vehicle : CornerGeometry
        The vehicle: l_f, l_r [m] and the track widths t_f, t_r [m].
    """
    x = Corners(vehicle.lf, vehicle.lf, -vehicle.lr, -vehicle.lr)
    y = Corners(
        vehicle.track_front / 2, -vehicle.track_front / 2,
        vehicle.track_rear / 2, -vehicle.track_rear / 2,
    )
    return x, y


def corner_velocities(vx, vy, yaw_rate, vehicle: CornerGeometry) -> tuple[Corners, Corners]:
    """Wheel-centre velocities in body axes from the rigid-body motion.

    v_x,i = v_x − r y_i and v_y,i = v_y + r x_i (Rajamani sec. 2.2; lecture slide 15).

    Parameters
    ----------
    vx, vy
        Longitudinal and lateral velocity of the centre of gravity [m/s].
    yaw_rate
        Yaw rate r [rad/s].
    vehicle
        Geometry (lf, lr, track_front, track_rear) [m].

    Returns
    -------
    (v_x,i, v_y,i) per wheel, each a :class:`Corners`.
    """
    x, y = corner_positions(vehicle)
    corner_vx = Corners(*(vx - yaw_rate * yi for yi in y))
    corner_vy = Corners(*(vy + yaw_rate * xi for xi in x))
    return corner_vx, corner_vy


def slip_angles(
    vx, vy, yaw_rate, steer_front, vehicle: CornerGeometry, steer_rear=0.0,
    v_min: float = V_MIN,
) -> Corners:
    """Slip angle of each wheel, α_i = δ_i − atan(v_y,i / max(|v_x,i|, v_min)) [rad].

    Front wheels share the front steer angle δ_f, rear wheels the rear steer angle δ_r.
    For forward driving (v_x,i > v_min) this equals δ_i − atan2(v_y,i, v_x,i); the
    regularised denominator keeps α finite at standstill (lecture slides 14–16; Rajamani
    eq. 2.23–2.24 per wheel).

    Parameters
    ----------
    vx, vy, yaw_rate
        Body velocities [m/s] and yaw rate [rad/s].
    steer_front, steer_rear
        Road-wheel steer angles δ_f, δ_r [rad].
    vehicle
        Geometry (lf, lr, track_front, track_rear) [m].
    v_min
        Low-speed regularisation [m/s].
    """
    corner_vx, corner_vy = corner_velocities(vx, vy, yaw_rate, vehicle)
    steer = Corners(steer_front, steer_front, steer_rear, steer_rear)
    return Corners(
        *(
            delta - bk.arctan(v_lat / bk.safe_positive(bk.abs_(v_lon), v_min))
            for delta, v_lon, v_lat in zip(steer, corner_vx, corner_vy, strict=True)
        )
    )
