"""Standard manoeuvres as input schedules, by name: steering tests, braking and launch tests.

A :class:`Maneuver` carries ``signals`` (schedules of plant inputs, vectorised functions of
time), ``references`` (for controllers: a path, a speed), a duration, an initial speed and an
``info`` record (amplitudes, beginning and completion of steer). Steering is specified as the
handwheel angle in degrees, the test standards' unit, and applied as the road-wheel angle
``steer_front`` = handwheel / steering ratio [rad]. ``maneuver(name, **options)`` builds any
of them by name.

References
----------
ISO 7401 (step steer), ISO 4138 (circle), ISO 3888-1/-2, NHTSA fishhook, FMVSS 126 (49 CFR
571.126 S6.3), and the lecture's simulation slides 139–143 (step steer, fishhook, slalom,
lane change with a preview driver).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

import numpy as np

from vdc.conventions import WHEELS, corner_signal_names
from vdc.errors import ConfigError, ParameterError, did_you_mean
from vdc.maneuvers.paths import (
    SLALOM_CONES,
    SLALOM_SPACING,
    Path,
    circle,
    double_lane_change_path,
    obstacle_avoidance_path,
    slalom_path,
)
from vdc.params import VehicleParams
from vdc.validation import nonnegative_argument, positive_argument

__all__ = [
    "BRAKE_RISE_TIME",
    "KPH",
    "MANEUVERS",
    "Maneuver",
    "PASCAL_PER_BAR",
    "STEER_START",
    "SWD_BOS_THRESHOLD_DEG",
    "SWD_DWELL",
    "SWD_FREQUENCY",
    "SWD_LARGEST_AMPLITUDE_DEG",
    "brake_in_turn",
    "constant_radius",
    "double_lane_change",
    "fishhook",
    "fmvss126_amplitudes",
    "maneuver",
    "mu_jump",
    "obstacle_avoidance",
    "pedal_braking",
    "ramp_steer",
    "road_friction_settings",
    "road_ride",
    "sine_steer",
    "sine_with_dwell",
    "sets_road_friction",
    "sine_with_dwell_shape",
    "slalom",
    "split_mu_braking",
    "split_mu_launch",
    "step_steer",
    "straight_braking",
    "swept_sine",
]

KPH = 1 / 3.6
"""[m/s] per km/h."""
SWD_FREQUENCY = 0.7
"""[Hz] FMVSS 126 sine frequency."""
SWD_DWELL = 0.5
"""[s] FMVSS 126 dwell at the second peak."""
SWD_BOS_THRESHOLD_DEG = 5.0
"""Handwheel angle [deg] that marks the beginning of steer (FMVSS 126, verify)."""
SWD_LARGEST_AMPLITUDE_DEG = 300.0
"""Cap of the FMVSS 126 amplitude series [deg] (verify)."""
STEER_START = 0.5
"""[s] Straight running before the steering input starts."""
PASCAL_PER_BAR = 1e5
"""[Pa] per bar."""
BRAKE_RISE_TIME = 0.15
"""[s] Driver brake-torque ramp from zero to full."""

Schedule = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Maneuver:
    """Input schedules and what a test needs to judge the run.

    Parameters
    ----------
    name : str
        The manoeuvre's name (as in :data:`MANEUVERS`).
    signals : mapping of str to schedule or float
        Plant input → its schedule, a function of time ``t`` [s] (array in, array out), or a
        constant, in the input's unit.
    duration : float
        Length of the run [s].
    initial_speed : float
        Speed the vehicle starts at [m/s].
    references : mapping of str to schedule or float
        Reference → schedule for the controllers' ``r`` (a driver's demands, a speed
        reference), not applied to the plant.
    path : Path, optional
        The course for a path-following driver (its cones, for the cone tests).
    info : dict
        What the test needs to judge the run (the FMVSS 126 beginning and completion of steer
        [s], ...).
    road_friction : float, schedule or mapping, optional
        The road's friction coefficient μ [-] under the wheels: one value or schedule for every
        wheel, or a mapping wheel (``fl``, ``fr``, ``rl``, ``rr``) → value or schedule;
        ``None`` leaves the plant's default. :func:`vdc.simulate` writes it onto the inputs the
        plant declares as its road friction
        (:attr:`~vdc.plants.base.Plant.road_friction_inputs`), whatever they are named.
    """

    name: str
    signals: Mapping[str, Schedule | float]
    duration: float
    initial_speed: float
    references: Mapping[str, Schedule | float] = field(default_factory=dict)
    path: Path | None = None
    info: dict = field(default_factory=dict)
    road_friction: float | Schedule | Mapping[str, Schedule | float] | None = None


def sets_road_friction(*settings: str):
    """Declare the settings of a manoeuvre factory that are its road's friction μ (read by
    :func:`road_friction_settings`: a scenario that gives its own road must not set them).

    Parameters
    ----------
    settings : str
        The names of the factory's settings that are road friction (``mu``, ``mu_left``, ...).
    """
    def declare(factory):
        factory.road_friction_settings = settings
        return factory
    return declare


def road_friction_settings(factory) -> tuple[str, ...]:
    """The settings of the manoeuvre ``factory`` that are its road's friction (none unless
    declared with :func:`sets_road_friction`).

    Parameters
    ----------
    factory : callable
        A manoeuvre function of :data:`MANEUVERS`.
    """
    return tuple(getattr(factory, "road_friction_settings", ()))


def _ramp(t, start: float, rise: float) -> np.ndarray:
    return np.clip((np.asarray(t, dtype=float) - start) / rise, 0.0, 1.0)


def _ratio(vehicle: VehicleParams | None) -> float:
    return (vehicle or VehicleParams()).steering_ratio


def _steer(handwheel_deg: Callable[[np.ndarray], np.ndarray], vehicle) -> Schedule:
    ratio = _ratio(vehicle)
    return lambda t: np.radians(handwheel_deg(np.asarray(t, dtype=float))) / ratio


def _speed(speed_kph: float) -> float:
    return positive_argument("speed_kph", speed_kph, "km/h") * KPH


def step_steer(amplitude_deg: float = 30.0, speed_kph: float = 80.0, rate_deg_s: float = 400.0,
               duration: float = 4.0, vehicle: VehicleParams | None = None) -> Maneuver:
    """ISO 7401 step steer: handwheel ramp at ``rate_deg_s`` to ``amplitude_deg``, then held.

    Parameters
    ----------
    amplitude_deg : float
        Handwheel angle held [deg].
    speed_kph : float
        Speed [km/h].
    rate_deg_s : float
        Handwheel rate of the ramp [deg/s].
    duration : float
        Length of the run [s].
    vehicle : VehicleParams, optional
        The vehicle whose steering ratio turns the handwheel angle into road-wheel steer
        (default: the default sedan).
    """
    rise = abs(amplitude_deg) / positive_argument("rate_deg_s", rate_deg_s, "deg/s")
    shape = lambda t: amplitude_deg * _ramp(t, STEER_START, max(rise, 1e-6))  # noqa: E731
    info = {"amplitude_deg": amplitude_deg, "steer_start": STEER_START,
            "steer_end": STEER_START + rise}
    return Maneuver("step_steer", {"steer_front": _steer(shape, vehicle)}, duration,
                    _speed(speed_kph), info=info)


def ramp_steer(rate_deg_s: float = 13.5, speed_kph: float = 80.0, duration: float = 8.0,
               vehicle: VehicleParams | None = None) -> Maneuver:
    """Slowly increasing steer (FMVSS 126 S6.3.1): handwheel ramp at ``rate_deg_s``.

    Find the handwheel angle at 0.3 g with :func:`vdc.metrics.handwheel_angle_at`.

    Parameters
    ----------
    rate_deg_s : float
        Handwheel rate [deg/s].
    speed_kph : float
        Speed [km/h].
    duration : float
        Length of the run [s].
    vehicle : VehicleParams, optional
        The vehicle whose steering ratio turns the handwheel angle into road-wheel steer
        (default: the default sedan).
    """
    rate = positive_argument("rate_deg_s", rate_deg_s, "deg/s")
    shape = lambda t: rate * np.maximum(t - STEER_START, 0.0)  # noqa: E731
    return Maneuver("ramp_steer", {"steer_front": _steer(shape, vehicle)}, duration,
                    _speed(speed_kph), info={"rate_deg_s": rate, "steer_start": STEER_START})


def sine_steer(amplitude_deg: float = 30.0, frequency_hz: float = 0.5, cycles: float = 3.0,
               speed_kph: float = 80.0, vehicle: VehicleParams | None = None) -> Maneuver:
    """Sinusoidal steer of ``cycles`` periods (ISO 7401 sine input).

    Parameters
    ----------
    amplitude_deg : float
        Handwheel amplitude [deg].
    frequency_hz : float
        Frequency [Hz].
    cycles : float
        Number of periods.
    speed_kph : float
        Speed [km/h].
    vehicle : VehicleParams, optional
        The vehicle whose steering ratio turns the handwheel angle into road-wheel steer
        (default: the default sedan).
    """
    f = positive_argument("frequency_hz", frequency_hz, "Hz")
    end = STEER_START + cycles / f

    def shape(t):
        active = (t >= STEER_START) & (t <= end)
        return np.where(active, amplitude_deg * np.sin(2 * np.pi * f * (t - STEER_START)), 0.0)

    return Maneuver("sine_steer", {"steer_front": _steer(shape, vehicle)}, end + 2.0,
                    _speed(speed_kph), info={"amplitude_deg": amplitude_deg, "frequency_hz": f})


def swept_sine(amplitude_deg: float = 20.0, start_hz: float = 0.1, end_hz: float = 3.0,
               sweep_time: float = 20.0, speed_kph: float = 80.0,
               vehicle: VehicleParams | None = None) -> Maneuver:
    """Linear chirp from ``start_hz`` to ``end_hz`` over ``sweep_time`` (frequency response).

    Parameters
    ----------
    amplitude_deg : float
        Handwheel amplitude [deg].
    start_hz, end_hz : float
        Frequencies at the start and at the end of the sweep [Hz].
    sweep_time : float
        Length of the sweep [s].
    speed_kph : float
        Speed [km/h].
    vehicle : VehicleParams, optional
        The vehicle whose steering ratio turns the handwheel angle into road-wheel steer
        (default: the default sedan).
    """
    f0 = positive_argument("start_hz", start_hz, "Hz")
    f1 = positive_argument("end_hz", end_hz, "Hz")
    sweep = positive_argument("sweep_time", sweep_time, "s")

    def shape(t):
        tau = np.clip(t - STEER_START, 0.0, sweep)
        phase = 2 * np.pi * (f0 * tau + (f1 - f0) * tau**2 / (2 * sweep))
        return np.where((t >= STEER_START) & (t <= STEER_START + sweep),
                        amplitude_deg * np.sin(phase), 0.0)

    return Maneuver("swept_sine", {"steer_front": _steer(shape, vehicle)}, sweep + 2 * STEER_START,
                    _speed(speed_kph), info={"start_hz": f0, "end_hz": f1})


def _piecewise_linear(times, values) -> Schedule:
    return lambda t: np.interp(np.asarray(t, dtype=float), times, values)


def fishhook(amplitude_deg: float = 270.0, speed_kph: float = 80.0, rate_deg_s: float = 720.0,
             dwell: float = 0.25, hold: float = 3.0,
             vehicle: VehicleParams | None = None) -> Maneuver:
    """NHTSA fishhook: steer to +A at ``rate_deg_s``, dwell, counter-steer to −A, hold.

    Parameters
    ----------
    amplitude_deg : float
        Handwheel amplitude A [deg].
    speed_kph : float
        Entry speed [km/h].
    rate_deg_s : float
        Handwheel rate [deg/s].
    dwell : float
        Time at +A before the counter-steer [s].
    hold : float
        Time at −A [s].
    vehicle : VehicleParams, optional
        The vehicle whose steering ratio turns the handwheel angle into road-wheel steer
        (default: the default sedan).
    """
    rate = positive_argument("rate_deg_s", rate_deg_s, "deg/s")
    rise = abs(amplitude_deg) / rate
    t1 = STEER_START + rise
    t2 = t1 + dwell
    t3 = t2 + 2 * rise
    times = [0.0, STEER_START, t1, t2, t3, t3 + hold, t3 + hold + rise]
    values = [0.0, 0.0, amplitude_deg, amplitude_deg, -amplitude_deg, -amplitude_deg, 0.0]
    return Maneuver("fishhook", {"steer_front": _steer(_piecewise_linear(times, values), vehicle)},
                    times[-1] + 1.0, _speed(speed_kph), info={"amplitude_deg": amplitude_deg})


def sine_with_dwell_shape(t, amplitude_deg: float, start: float = STEER_START) -> np.ndarray:
    """FMVSS 126 handwheel angle [deg]: 0.7 Hz sine, 500 ms dwell at the second peak.

    Parameters
    ----------
    t : float or numpy.ndarray
        Time [s].
    amplitude_deg : float
        Handwheel amplitude [deg], positive to the left first.
    start : float
        When the sine begins [s].
    """
    f, tau = SWD_FREQUENCY, np.asarray(t, dtype=float) - start
    quarter = 1 / (4 * f)
    dwell_start, dwell_end = 3 * quarter, 3 * quarter + SWD_DWELL
    end = dwell_end + quarter
    first = np.sin(2 * np.pi * f * tau)
    last = np.sin(2 * np.pi * f * (tau - SWD_DWELL))
    shape = np.where(tau < dwell_start, first, np.where(tau < dwell_end, -1.0, last))
    return amplitude_deg * np.where((tau >= 0) & (tau <= end), shape, 0.0)


def sine_with_dwell(amplitude_deg: float = 180.0, speed_kph: float = 80.0,
                    vehicle: VehicleParams | None = None, after: float = 3.0) -> Maneuver:
    """FMVSS 126 sine with dwell at ``amplitude_deg`` (positive: left first).

    ``info`` holds the beginning of steer (handwheel first at 5°) and the completion of steer.

    Parameters
    ----------
    amplitude_deg : float
        Handwheel amplitude [deg], positive to the left first.
    speed_kph : float
        Entry speed [km/h] (the standard's 80 km/h; the driver coasts).
    vehicle : VehicleParams, optional
        The vehicle whose steering ratio turns the handwheel angle into road-wheel steer
        (default: the default sedan).
    after : float
        Time after the completion of steer that the run goes on [s].
    """
    if amplitude_deg == 0 or not math.isfinite(amplitude_deg):
        raise ParameterError(f"amplitude_deg must be finite and non-zero; got {amplitude_deg!r}")
    completion = STEER_START + 1 / SWD_FREQUENCY + SWD_DWELL
    beginning = STEER_START + math.asin(min(1.0, SWD_BOS_THRESHOLD_DEG / abs(amplitude_deg))) / (
        2 * math.pi * SWD_FREQUENCY)
    return Maneuver(
        "sine_with_dwell",
        {"steer_front": _steer(lambda t: sine_with_dwell_shape(t, amplitude_deg), vehicle)},
        completion + after, _speed(speed_kph),
        info={"amplitude_deg": amplitude_deg, "beginning_of_steer": beginning,
              "completion_of_steer": completion, "steering_ratio": _ratio(vehicle)},
    )


def fmvss126_amplitudes(base_amplitude_deg: float) -> list[float]:
    """FMVSS 126 amplitude series: 1.5 A, 2 A, ... up to max(6.5 A, 270°), capped at 300°.

    Parameters
    ----------
    base_amplitude_deg : float
        A: the handwheel angle at 0.3 g in the slowly increasing steer [deg].
    """
    a = positive_argument("base_amplitude_deg", base_amplitude_deg, "deg")
    top = min(max(6.5 * a, 270.0), SWD_LARGEST_AMPLITUDE_DEG)
    series, k = [], 3
    while k * a / 2 <= top + 1e-9:
        series.append(k * a / 2)
        k += 1
    if series[-1] < top - 1e-9:
        series.append(top)
    return series


def _path_following(name, path: Path, speed_kph: float, extra: float) -> Maneuver:
    """The car starts at the origin and drives to the end of an x-monotonic path."""
    speed = _speed(speed_kph)
    return Maneuver(name, {}, float(path.x[-1]) / speed + extra, speed,
                    references={"speed_reference": speed}, path=path,
                    info={"cones": path.cones})


def double_lane_change(speed_kph: float = 80.0, vehicle_width: float = 1.8) -> Maneuver:
    """ISO 3888-1 double lane change at its nominal 80 km/h, held by a speed driver; steer with
    a path-following driver (:class:`~vdc.maneuvers.driver.PreviewDriver`) along the smoothest
    line through the lanes (:func:`~vdc.maneuvers.paths.double_lane_change_path`, 4.0 m/s² at
    80 km/h).

    Parameters
    ----------
    speed_kph : float
        Entry speed, held [km/h].
    vehicle_width : float
        The car's width [m], which sets the lanes' widths.
    """
    return _path_following("double_lane_change", double_lane_change_path(vehicle_width),
                           speed_kph, 0.0)


def obstacle_avoidance(speed_kph: float = 80.0, vehicle_width: float = 1.8) -> Maneuver:
    """ISO 3888-2 obstacle avoidance (moose test) at the standard's 80 km/h entry speed,
    held; steer with a path-following driver.

    No line through its gates needs less than 10.5 m/s² at 80 km/h (the smoothest line with
    no clearance, :func:`~vdc.maneuvers.paths.smoothest_line`): a car of less grip cannot pass at
    the standard's speed; the default sedan (grip at most 9.0 m/s²) passes up to about 55 km/h.

    Parameters
    ----------
    speed_kph : float
        Entry speed, held [km/h].
    vehicle_width : float
        The car's width [m], which sets the lanes' widths.
    """
    return _path_following("obstacle_avoidance", obstacle_avoidance_path(vehicle_width),
                           speed_kph, 0.0)


def slalom(speed_kph: float = 60.0, cones: int = SLALOM_CONES, spacing: float = SLALOM_SPACING,
           vehicle_width: float = 1.8) -> Maneuver:
    """The 18 m pylon slalom (9 cones 18 m apart) at its 60 km/h entry speed, held; steer with
    a path-following driver along the smoothest line that passes each cone on alternate sides
    (:func:`~vdc.maneuvers.paths.slalom_path`).

    Parameters
    ----------
    speed_kph : float
        Entry speed, held [km/h].
    cones : int
        Number of cones.
    spacing : float
        Distance between cones [m].
    vehicle_width : float
        The car's width [m] (the line keeps it clear of each cone).
    """
    return _path_following("slalom", slalom_path(cones, spacing, vehicle_width), speed_kph, 0.0)


def constant_radius(radius: float = 100.0, start_speed_kph: float = 20.0,
                    end_speed_kph: float = 62.0, duration: float = 60.0) -> Maneuver:
    """ISO 4138 constant radius: a left circle with the speed reference raised slowly.

    Parameters
    ----------
    radius : float
        Radius of the circle [m].
    start_speed_kph, end_speed_kph : float
        The speed reference at the start and at the end of the run [km/h].
    duration : float
        Length of the run [s] (the slower, the closer to steady state).
    """
    v0, v1 = _speed(start_speed_kph), _speed(end_speed_kph)
    return Maneuver(
        "constant_radius", {}, positive_argument("duration", duration, "s"), v0,
        references={"speed_reference": lambda t: v0 + (v1 - v0) * np.clip(t / duration, 0, 1)},
        path=circle(radius, laps=max(1.0, (v0 + v1) / 2 * duration / (2 * np.pi * radius) + 0.5)),
        info={"radius": radius},
    )


def _wheel_signal(base: str, wheel: str) -> str:
    return corner_signal_names(base, (wheel,))[0]


def _brake_torques(brake_torque: float, wheels, start: float,
                   rise_time: float = BRAKE_RISE_TIME) -> dict[str, Schedule]:
    """The driver's brake torque of each wheel, ramped up from ``start`` in ``rise_time``."""
    torque = nonnegative_argument("brake_torque", brake_torque, "N m")
    rise = positive_argument("rise_time", rise_time, "s")
    return {_wheel_signal("brake_torque", w): (lambda t: torque * _ramp(t, start, rise))
            for w in wheels}


@sets_road_friction("mu")
def straight_braking(speed_kph: float = 100.0, mu: float = 0.9, brake_torque: float = 3000.0,
                     start: float = 0.2, duration: float = 10.0,
                     wheels: tuple[str, ...] = WHEELS,
                     rise_time: float = BRAKE_RISE_TIME) -> Maneuver:
    """Full braking in a straight line; ``wheels=("",)`` for the single-wheel bench.

    ``brake_torque`` [N m] per wheel is the driver's demand, reached in ``rise_time`` [s] (an
    ABS overrides it and reads it as its reference); enough torque locks the wheels.

    Parameters
    ----------
    speed_kph : float
        Initial speed [km/h].
    mu : float
        Road friction [-].
    brake_torque : float
        Brake torque per wheel [N m].
    start : float
        When braking begins [s].
    duration : float
        Length of the run [s].
    wheels : tuple of str
        The braked wheels (``("",)`` for the single-wheel bench).
    rise_time : float
        Time of the torque ramp [s].
    """
    friction = positive_argument("mu", mu)
    return Maneuver("straight_braking", _brake_torques(brake_torque, wheels, start, rise_time),
                    duration, _speed(speed_kph), info={"brake_start": start},
                    road_friction=friction)


@sets_road_friction("mu_left", "mu_right")
def split_mu_braking(speed_kph: float = 100.0, mu_left: float = 0.9, mu_right: float = 0.2,
                     brake_torque: float = 3000.0, start: float = 0.2,
                     duration: float = 10.0) -> Maneuver:
    """Full braking with different friction under the left and the right wheels.

    Parameters
    ----------
    speed_kph : float
        Initial speed [km/h].
    mu_left, mu_right : float
        Road friction under the left and the right wheels [-].
    brake_torque : float
        Brake torque per wheel from ``start`` [N m] (the driver's demand).
    start : float
        When braking begins [s].
    duration : float
        Length of the run [s].
    """
    mu = {"fl": positive_argument("mu_left", mu_left), "rl": mu_left,
          "fr": positive_argument("mu_right", mu_right), "rr": mu_right}
    return Maneuver("split_mu_braking", _brake_torques(brake_torque, WHEELS, start),
                    duration, _speed(speed_kph), info={"brake_start": start},
                    road_friction=mu)


@sets_road_friction("mu_before", "mu_after")
def mu_jump(speed_kph: float = 100.0, mu_before: float = 0.9, mu_after: float = 0.2,
            jump_time: float = 1.0, brake_torque: float = 3000.0, start: float = 0.2,
            duration: float = 10.0, wheels: tuple[str, ...] = WHEELS) -> Maneuver:
    """Braking while the friction jumps from ``mu_before`` to ``mu_after`` at ``jump_time``.

    Parameters
    ----------
    speed_kph : float
        Initial speed [km/h].
    mu_before, mu_after : float
        Road friction before and after the jump [-].
    jump_time : float
        When the friction jumps [s].
    brake_torque : float
        Brake torque per wheel from ``start`` [N m] (the driver's demand).
    start : float
        When braking begins [s].
    duration : float
        Length of the run [s].
    wheels : tuple of str
        The braked wheels (``("",)`` for the single-wheel bench).
    """
    before = positive_argument("mu_before", mu_before)
    after = positive_argument("mu_after", mu_after)
    return Maneuver("mu_jump", _brake_torques(brake_torque, wheels, start), duration,
                    _speed(speed_kph), info={"brake_start": start, "jump_time": jump_time},
                    road_friction=lambda t: np.where(t < jump_time, before, after))


def brake_in_turn(radius: float = 100.0, speed_kph: float = 80.0, brake_torque: float = 800.0,
                  start: float = 3.0, duration: float = 8.0) -> Maneuver:
    """Braking in a steady left turn; steer with a path-following driver on the circle.

    Parameters
    ----------
    radius : float
        Radius of the circle [m].
    speed_kph : float
        Speed on the circle [km/h].
    brake_torque : float
        Brake torque per wheel from ``start`` [N m].
    start : float
        When braking begins [s].
    duration : float
        Length of the run [s].
    """
    speed = _speed(speed_kph)
    return Maneuver("brake_in_turn", _brake_torques(brake_torque, WHEELS, start), duration, speed,
                    path=circle(radius), info={"brake_start": start, "radius": radius})


@sets_road_friction("mu_left", "mu_right")
def split_mu_launch(drive_torque: float = 2000.0, mu_left: float = 0.2, mu_right: float = 0.9,
                    driven: tuple[str, ...] = ("fl", "fr"), start: float = 0.2,
                    duration: float = 5.0, rise_time: float = 0.05) -> Maneuver:
    """Full-throttle launch from rest on split friction; ``drive_torque`` per driven wheel,
    reached in ``rise_time`` [s]. A TCS overrides the torques and reads them as the demand.

    Parameters
    ----------
    drive_torque : float
        Drive torque per driven wheel [N m] (the driver's demand).
    mu_left, mu_right : float
        Road friction under the left and the right wheels [-].
    driven : tuple of str
        The driven wheels.
    start : float
        When the torque begins to rise [s].
    duration : float
        Length of the run [s].
    rise_time : float
        Time of the torque ramp [s].
    """
    torque = nonnegative_argument("drive_torque", drive_torque, "N m")
    rise = positive_argument("rise_time", rise_time, "s")
    signals: dict[str, Schedule | float] = {
        f"drive_torque_{w}": (lambda t: torque * _ramp(t, start, rise)) for w in driven
    }
    return Maneuver("split_mu_launch", signals, duration, 0.0, info={"launch_start": start},
                    road_friction={"fl": mu_left, "rl": mu_left, "fr": mu_right, "rr": mu_right})


def pedal_braking(speed_kph: float = 100.0, pressure_bar: float = 150.0, start: float = 0.2,
                  rise_time: float = BRAKE_RISE_TIME, duration: float = 25.0,
                  lane_length: float = 400.0) -> Maneuver:
    """Full braking through a hydraulic brake: the driver's pressure command
    ``brake_pressure_command_<w>`` ramps to ``pressure_bar`` [bar] in ``rise_time`` [s].

    An ABS overrides the commands and reads them as the driver's demand. The manoeuvre's path
    is the straight lane along x (from 10 m behind the start to ``lane_length`` [m]) for a
    path-keeping driver; road friction comes from the scenario's road.

    Parameters
    ----------
    speed_kph : float
        Initial speed [km/h].
    pressure_bar : float
        The driver's brake pressure command [bar].
    start : float
        When braking begins [s].
    rise_time : float
        Time of the pressure ramp [s].
    duration : float
        Length of the run [s].
    lane_length : float
        Length of the straight lane of the path [m].
    """
    pressure = positive_argument("pressure_bar", pressure_bar, "bar") * PASCAL_PER_BAR
    rise = positive_argument("rise_time", rise_time, "s")
    line = np.arange(-10.0, positive_argument("lane_length", lane_length, "m"), 0.1)
    signals: dict[str, Schedule | float] = {
        f"brake_pressure_command_{w}": (lambda t: pressure * _ramp(t, start, rise))
        for w in WHEELS}
    return Maneuver("pedal_braking", signals, positive_argument("duration", duration, "s"),
                    _speed(speed_kph), path=Path(line, 0 * line, np.zeros((0, 2)), "lane"),
                    info={"brake_start": start})


def road_ride(speed_kph: float = 72.0, duration: float = 10.0) -> Maneuver:
    """Driving at constant speed over the scenario's road profile (ride plants, and the 14-DOF
    car with a speed driver holding ``speed_reference``).

    The road displacement under each wheel is added from the road profile, the rear wheels
    lagging the front ones by the wheelbase over the speed
    (:func:`vdc.maneuvers.roads.wheel_road_inputs`).

    Parameters
    ----------
    speed_kph : float
        Speed [km/h].
    duration : float
        Length of the run [s].
    """
    speed = _speed(speed_kph)
    return Maneuver("road_ride", {}, positive_argument("duration", duration, "s"), speed,
                    references={"speed_reference": speed})


MANEUVERS: dict[str, Callable[..., Maneuver]] = {
    "step_steer": step_steer,
    "ramp_steer": ramp_steer,
    "sine_steer": sine_steer,
    "swept_sine": swept_sine,
    "fishhook": fishhook,
    "sine_with_dwell": sine_with_dwell,
    "slalom": slalom,
    "double_lane_change": double_lane_change,
    "obstacle_avoidance": obstacle_avoidance,
    "constant_radius": constant_radius,
    "straight_braking": straight_braking,
    "split_mu_braking": split_mu_braking,
    "mu_jump": mu_jump,
    "brake_in_turn": brake_in_turn,
    "split_mu_launch": split_mu_launch,
    "pedal_braking": pedal_braking,
    "road_ride": road_ride,
}
"""Every manoeuvre by name."""


def maneuver(name: str, **options) -> Maneuver:
    """Build the manoeuvre ``name`` (one of :data:`MANEUVERS`) with its options.

    Parameters
    ----------
    name : str
        One of :data:`MANEUVERS`.
    options : dict
        The manoeuvre's settings, as its function takes them.
    """
    if name not in MANEUVERS:
        hint = did_you_mean(name, MANEUVERS)
        raise ConfigError(f"unknown manoeuvre {name!r}; known: {sorted(MANEUVERS)}.{hint}")
    return MANEUVERS[name](**options)
