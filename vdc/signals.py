"""One name per physical quantity: the signal table of vdc, its units and its display units.

Every signal of a linear model, a plant, a controller and a result is named from this table
(``docs/conventions.md`` prints it; a test keeps the two equal). A name is a base quantity,
optionally with

- a corner or axle suffix: ``brake_torque_fl``, ``suspension_travel_rear`` (unit of the base);
- ``_reference``, ``_command``, ``_error``, ``_measured`` (a sensor's reading),
  ``_estimate`` (an estimator's) (unit of the base): ``yaw_rate_reference``, ``vx_estimate``;
- ``_error_integral`` (unit of the base times s): ``yaw_rate_error_integral`` [rad].

Units are SI everywhere in computation (angles in rad, pressure in Pa, speed in m/s). Figures
and tables for people use display units (:func:`display_unit`): deg, deg/s, km/h for the
forward speeds, bar, kN for tyre forces, mm for ride travel. A name the table does not know
has no unit known to vdc; :func:`signal_unit` then returns ``None``, and a plant or controller
that publishes such a signal must declare its unit itself (``signal_units``).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass

from vdc.conventions import WHEELS

__all__ = [
    "QUANTITIES",
    "Quantity",
    "axis_label",
    "corner_of",
    "display_unit",
    "read_signals",
    "signal_unit",
]

CORNER_SUFFIXES = (*WHEELS, "front", "rear", "left", "right")
"""Suffixes of per-corner, per-axle and per-side signals (a half car's roll plane: left, right)."""
SAME_UNIT_SUFFIXES = ("_reference", "_command", "_error", "_measured", "_estimate")
"""Suffixes that keep the unit of the base quantity."""
INTEGRAL_SUFFIX = "_error_integral"
"""Suffix of a time integral of an error: unit of the base times s."""


@dataclass(frozen=True)
class Quantity:
    """A physical quantity of the signal table."""

    symbol: str
    """The symbol in the documentation (ISO 8855 where it names one)."""
    unit: str
    """SI unit ("-" for a dimensionless quantity)."""
    meaning: str
    """What it is, with its sign convention."""


def _q(symbol: str, unit: str, meaning: str) -> Quantity:
    return Quantity(symbol, unit, meaning)


QUANTITIES: dict[str, Quantity] = {
    # motion of the body (ISO 8855: x forward, y left, z up)
    "x_position": _q("X", "m", "position of the centre of gravity along the earth X axis"),
    "y_position": _q("Y", "m", "position along the earth Y axis, left of the start positive"),
    "yaw_angle": _q("ψ", "rad", "heading, counter-clockwise from above positive"),
    "vx": _q("v_x", "m/s", "longitudinal velocity of the centre of gravity, body axes, forward +"),
    "vy": _q("v_y", "m/s", "lateral velocity of the centre of gravity, body axes, left +"),
    "speed": _q("v", "m/s", "magnitude of the velocity of the centre of gravity"),
    "yaw_rate": _q("r", "rad/s", "yaw rate, counter-clockwise from above positive"),
    "side_slip": _q("β", "rad", "side-slip angle atan(v_y / v_x), velocity left of x +"),
    "lateral_acceleration": _q("a_y", "m/s²", "lateral acceleration, body axes, left +"),
    "longitudinal_acceleration": _q("a_x", "m/s²", "longitudinal acceleration, forward +"),
    "roll_angle": _q("φ", "rad", "roll angle of the sprung mass, right side down positive"),
    "roll_rate": _q("p", "rad/s", "roll rate, right side going down positive"),
    "roll_acceleration": _q("ṗ", "rad/s²", "roll acceleration"),
    "pitch_angle": _q("θ", "rad", "pitch angle, nose down positive"),
    "pitch_rate": _q("q", "rad/s", "pitch rate, nose going down positive"),
    "pitch_acceleration": _q("q̇", "rad/s²", "pitch acceleration"),
    "load_transfer_ax": _q("a_x,lag", "m/s²", "lagged a_x that sets the longitudinal load "
                           "transfer"),
    "load_transfer_ay": _q("a_y,lag", "m/s²", "lagged a_y that sets the lateral load transfer"),
    "load_transfer_ratio": _q("LTR", "-", "(F_z,right − F_z,left) / ΣF_z; ±1 is a side lifted "
                              "off"),
    "side_lift": _q("h_lift", "m", "height above the road of the lower contact point of the "
                    "side whose two wheels are higher (> 0: both wheels of a side off)"),
    # steering, driver, path
    "steer_front": _q("δ_f", "rad", "road-wheel steer angle of the front axle, left +"),
    "steer_rear": _q("δ_r", "rad", "road-wheel steer angle of the rear axle, left +"),
    "handwheel_angle": _q("δ_H", "rad", "steering-wheel angle, δ_f times the steering ratio"),
    "lateral_error": _q("e_y", "m", "distance of the centre of gravity left of the path"),
    "heading_error": _q("e_ψ", "rad", "heading minus the path's heading"),
    "path_curvature": _q("κ_path", "1/m", "curvature of the path, turning left positive"),
    # forces and moments on the body
    "yaw_moment": _q("M_z", "N m", "yaw moment on the body, counter-clockwise positive"),
    "roll_moment": _q("M_φ", "N m", "active roll moment on the sprung mass, as roll_angle"),
    "longitudinal_force": _q("F_x", "N", "longitudinal force on the body, forward +"),
    "lateral_force": _q("F_y", "N", "lateral force of an axle, left +"),
    "aero_drag": _q("F_aero", "N", "aerodynamic drag ½ ρ C_d A v_rel², opposing the motion"),
    "wind_speed": _q("v_wind", "m/s", "air velocity along x, tailwind positive"),
    "grade": _q("θ_road", "rad", "road grade angle, uphill positive"),
    # wheels and tyres
    "wheel_speed": _q("ω", "rad/s", "wheel spin rate, rolling forward positive"),
    "drive_torque": _q("T_d", "N m", "drive torque at a wheel, forward +"),
    "brake_torque": _q("T_b", "N m", "brake torque at a wheel, ≥ 0, opposes the spin"),
    "mu": _q("μ", "-", "road friction coefficient under a wheel (similarity scaling)"),
    "longitudinal_slip": _q("κ", "-", "(ωR − v_x,w) / v_x,w (see Slip), driving +, locked −1"),
    "braking_slip": _q("λ", "-", "−κ, 0 free rolling to 1 locked"),
    "traction_slip": _q("s", "-", "(ωR − v_x,w) / ωR (see Slip), 0 rolling to 1 spinning"),
    "slip_angle": _q("α", "rad", "δ − atan(v_y,w / v_x,w); positive gives positive F_y"),
    "lagged_slip": _q("κ'", "-", "the slip a transient tyre's force follows, κ lagged by "
                      "its relaxation length"),
    "lagged_slip_angle": _q("α'", "rad", "the slip angle a transient tyre's force follows, "
                            "α lagged by its relaxation length"),
    "tire_force_x": _q("F_x,w", "N", "longitudinal tyre force in wheel axes, forward +"),
    "tire_force_y": _q("F_y,w", "N", "lateral tyre force in wheel axes, left +"),
    "normal_load": _q("F_z", "N", "normal load of a tyre, ≥ 0"),
    "wheel_acceleration": _q("ω̇R", "m/s²", "circumferential acceleration of a wheel"),
    # actuators
    "brake_pressure": _q("p_b", "Pa", "wheel-cylinder brake pressure"),
    "engine_torque": _q("T_e", "N m", "engine torque at the wheels, after its lag"),
    "motor_torque": _q("T_m", "N m", "an electric motor's torque at its wheel, after its lag; "
                       "driving +, regenerating −"),
    "actuator_force": _q("F_a", "N", "suspension actuator force, pushing body and wheel apart "
                         "positive"),
    "actuator_state": _q("F_a,lag", "N", "the suspension actuator's lagged force"),
    # ride
    "heave": _q("z_c", "m", "heave of the sprung mass from static equilibrium, up +"),
    "heave_velocity": _q("ż_c", "m/s", "heave velocity, up +"),
    "heave_acceleration": _q("z̈_c", "m/s²", "heave acceleration, up +"),
    "body_displacement": _q("z_s", "m", "height of the body above a corner, up +"),
    "body_velocity": _q("ż_s", "m/s", "vertical velocity of the body above a corner, up +"),
    "body_acceleration": _q("z̈_s", "m/s²", "vertical acceleration of the body above a corner"),
    "suspension_travel": _q("z_s − z_u", "m", "suspension extension from static, rebound +"),
    "damper_coefficient": _q("c", "N s/m", "a controllable damper's applied coefficient"),
    "suspension_velocity": _q("ż_s − ż_u", "m/s", "rate of suspension extension, rebound +"),
    "tire_deflection": _q("z_u − z_r", "m", "wheel height over the road from static"),
    "dynamic_tire_force": _q("ΔF_z", "N", "k_t (z_r − z_u): wheel load change from static"),
    "road_displacement": _q("z_r", "m", "road height under a wheel, up +"),
    "wheel_displacement": _q("z_u", "m", "wheel-centre height from static, up +"),
    "wheel_velocity": _q("ż_u", "m/s", "wheel-centre vertical velocity, up +"),
    # published by controllers
    "side_slip_limit": _q("β_max", "rad", "side-slip bound of the ESC reference"),
    "esc_active": _q("-", "-", "1 while ESC intervenes, else 0"),
    "abs_phase": _q("-", "-", "ABS modulator phase per wheel: 0 apply, 1 hold, 2 release"),
    "solver_status": _q("-", "-", "predictive controller: 0 solved, 1 shifted plan, 2 last "
                        "resort"),
}
"""Base signal name → :class:`Quantity`."""

DISPLAY_UNITS: dict[str, tuple[str, float]] = {
    "rad": ("deg", 180.0 / math.pi), "rad/s": ("deg/s", 180.0 / math.pi),
    "rad/s²": ("deg/s²", 180.0 / math.pi), "Pa": ("bar", 1e-5),
}
"""SI unit → (display unit, factor) for figures and tables read by people."""
FORWARD_SPEEDS = ("vx", "speed")
"""Speeds shown in km/h (the others in m/s: lateral and vertical velocities are small)."""
KILO_NEWTON_FORCES = ("tire_force_x", "tire_force_y", "normal_load", "lateral_force")
"""Forces shown in kN."""
MILLIMETRE_LENGTHS = ("suspension_travel", "tire_deflection", "road_displacement",
                      "wheel_displacement", "heave", "body_displacement")
"""Vertical lengths of ride, shown in mm."""
SPIN_RATES = ("wheel_speed",)
"""Angular rates kept in rad/s (a wheel's spin is read against v/R, not in deg/s)."""


def _base(name: str) -> tuple[str, str]:
    """(base quantity, the unit rule: "", "integral") of ``name``, base "" if unknown."""
    candidates = [(name, "")]
    stem, _, suffix = name.rpartition("_")
    if suffix in CORNER_SUFFIXES:
        candidates.append((stem, ""))
    for stem_name in [c for c, _ in candidates]:
        if stem_name.endswith(INTEGRAL_SUFFIX):
            candidates.append((stem_name[: -len(INTEGRAL_SUFFIX)], "integral"))
        for ending in SAME_UNIT_SUFFIXES:
            if stem_name.endswith(ending):
                candidates.append((stem_name[: -len(ending)], ""))
    for candidate, rule in candidates:
        if candidate in QUANTITIES:
            return candidate, rule
    return "", ""


def signal_unit(name: str) -> str | None:
    """The SI unit of signal ``name``, or ``None`` when vdc does not know it (never guessed).

    Parameters
    ----------
    name : str
        The signal.
    """
    base, rule = _base(name)
    if not base:
        return None
    unit = QUANTITIES[base].unit
    return _times_second(unit) if rule == "integral" else unit


def _times_second(unit: str) -> str:
    """``unit`` × s: rad/s → rad, m/s² → m/s, - → s, N → N s."""
    if unit == "-":
        return "s"
    for per, less in (("/s²", "/s"), ("/s", "")):
        if unit.endswith(per):
            return unit[: -len(per)] + less
    return f"{unit} s"


def display_unit(name: str, unit: str | None = None) -> tuple[str | None, float]:
    """(display unit, factor from SI) of signal ``name``; ``unit`` overrides the table's.

    deg for rad, deg/s for rad/s (not a wheel's spin), km/h for ``vx`` and ``speed``, bar for
    Pa, kN for tyre forces, mm for the vertical lengths of ride; every other unit is shown as
    it is, factor 1.

    Parameters
    ----------
    name : str
        The signal.
    unit : str, optional
        Its SI unit, instead of the signal table's.
    """
    unit = unit if unit is not None else signal_unit(name)
    base, rule = _base(name)
    if unit is None or rule:
        return unit, 1.0
    if base in FORWARD_SPEEDS:
        return "km/h", 3.6
    if base in KILO_NEWTON_FORCES:
        return "kN", 1e-3
    if base in MILLIMETRE_LENGTHS:
        return "mm", 1e3
    if base in SPIN_RATES:
        return unit, 1.0
    return DISPLAY_UNITS.get(unit, (unit, 1.0))


def axis_label(name: str, unit: str | None = None, display: bool = True) -> str:
    """``"yaw rate [deg/s]"``: the name in words and its (display) unit; ``"[-]"`` for a
    dimensionless signal; the bare words when the unit is unknown.

    Parameters
    ----------
    name : str
        The signal.
    unit : str, optional
        Its unit, instead of the signal table's.
    display : bool
        In the display unit (deg, km/h, bar) instead of SI.
    """
    shown = display_unit(name, unit)[0] if display else (unit or signal_unit(name))
    words = name.replace("_", " ")
    return f"{words} [{shown}]" if shown else words


def corner_of(name: str, base: str) -> str | None:
    """The corner ``name`` is ``base``'s signal at: "" for ``base`` itself, the corner for
    ``<base>_<corner>`` (a wheel of :data:`vdc.conventions.WHEELS`, ``front``, ``rear``, ``left`` or
    ``right``), and
    ``None`` for any other name. The signal table's naming rule, the one place it is read.

    Parameters
    ----------
    name : str
        A signal name.
    base : str
        The signal's name without its corner.
    """
    if name == base:
        return ""
    stem, _, corner = name.rpartition("_")
    return corner if stem == base and corner in CORNER_SUFFIXES else None


def read_signals(names, y: Mapping[str, float], r: Mapping[str, float]) -> dict[str, float]:
    """``names`` from ``r`` (a sensor's or estimator's published signal, a schedule) where it
    has them, else from the plant's outputs ``y``: how a sensor, an estimator or ESC's
    friction estimate reads by name.

    Parameters
    ----------
    names : iterable of str
        The signals to read.
    y : mapping of str to float
        The plant's outputs.
    r : mapping of str to float
        The published signals and schedules.
    """
    return {name: r[name] if name in r else y[name] for name in names}
