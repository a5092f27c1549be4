"""Handling metrics: FMVSS 126 sine with dwell, ISO 7401 step response, roll and wheel lift."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vdc.conventions import GRAVITY, WHEELS
from vdc.errors import MetricError, ParameterError
from vdc.metrics.record import MetricRecord, maneuver_info, run_signal

__all__ = [
    "CircleUndersteer",
    "FMVSS126_DISPLACEMENT_LIMIT",
    "FMVSS126_RATIO_LIMITS",
    "SineWithDwellMetrics",
    "StepResponseMetrics",
    "circle_understeer_gradient",
    "handwheel_angle_at",
    "peak_roll_angle",
    "sine_with_dwell_metrics",
    "step_response_metrics",
    "two_wheel_lift_time",
    "wheel_lift_time",
]

FMVSS126_RATIO_LIMITS = {1.00: 0.35, 1.75: 0.20}
"""Yaw-rate ratio limits at COS + 1.00 s and COS + 1.75 s (49 CFR 571.126 S5.2.1–2)."""
FMVSS126_DISPLACEMENT_TIME = 1.07
"""[s] after the beginning of steer, for the responsiveness criterion (S5.2.3)."""
PATH_DIRECTION_SAMPLES = 10
"""Samples before the steering starts that set the direction of the initial straight path."""
FMVSS126_DISPLACEMENT_LIMIT = 1.83
"""[m] lateral displacement required for GVWR <= 3500 kg, at amplitudes >= 5A (S5.2.3)."""


def _check_series(time, *series) -> np.ndarray:
    time = np.asarray(time, dtype=float)
    for values in series:
        if np.shape(values) != time.shape:
            raise ParameterError(f"signals must have the shape of time {time.shape}; got "
                                 f"{np.shape(values)}")
    if time.size < 2 or np.any(np.diff(time) <= 0):
        raise ParameterError("time must hold at least two increasing samples")
    return time


@dataclass(frozen=True)
class SineWithDwellMetrics(MetricRecord):
    """FMVSS 126 results of one run: the ratios, the displacement and pass/fail."""

    verdicts = ("stable", "responsive")

    peak_yaw_rate: float
    """First yaw-rate peak after the steering changes sign [rad/s] (signed, second lobe)."""
    ratio_at_1_00: float
    """Yaw rate at COS + 1.00 s over the peak (positive: still turning the same way)."""
    ratio_at_1_75: float
    """Yaw rate at COS + 1.75 s over the peak."""
    lateral_displacement: float
    """Lateral displacement of the centre of gravity at BOS + 1.07 s, toward the first steer [m]."""

    @property
    def stable(self) -> bool:
        """Both lateral-stability ratios within their limits (35 %, 20 %)."""
        return (self.ratio_at_1_00 <= FMVSS126_RATIO_LIMITS[1.00]
                and self.ratio_at_1_75 <= FMVSS126_RATIO_LIMITS[1.75])

    def responsive(self, limit: float = FMVSS126_DISPLACEMENT_LIMIT) -> bool:
        """Lateral displacement at BOS + 1.07 s at least ``limit`` [m].

        Parameters
        ----------
        limit : float
            The smallest lateral displacement allowed [m].
        """
        return self.lateral_displacement >= limit


def sine_with_dwell_metrics(run, test=None) -> SineWithDwellMetrics:
    """FMVSS 126 lateral-stability ratios and responsiveness of one sine-with-dwell run.

    Parameters
    ----------
    run : SimResult
        With ``steer_front`` (road wheel or handwheel: only its sign is used), ``yaw_rate``
        [rad/s] and the ground position ``x_position``, ``y_position`` [m] of the centre of
        gravity (the initial heading is the direction of travel before the steering starts).
    test : Maneuver, optional
        The sine with dwell; its ``info`` (else the run's) gives the beginning and the
        completion of steer, BOS and COS [s].

    Notes
    -----
    The peak is the first local maximum of s·r after the steer angle first changes sign, with s
    the sign of the second steering lobe; ratios are s·r(COS + T) / peak (49 CFR 571.126 S5.2).
    The displacement is that of the centre of gravity from its position at BOS, across the
    direction of travel before the steering started, positive toward the first steer.
    """
    metric = "sine_with_dwell_metrics"
    beginning_of_steer = maneuver_info(run, test, "beginning_of_steer", metric)
    completion_of_steer = maneuver_info(run, test, "completion_of_steer", metric)
    steer, yaw_rate, x_position, y_position = (
        run_signal(run, name, metric)
        for name in ("steer_front", "yaw_rate", "x_position", "y_position"))
    time = np.asarray(run.time, dtype=float)
    if time[-1] < completion_of_steer + max(FMVSS126_RATIO_LIMITS):
        raise MetricError(f"the run ends at {time[-1]:.2f} s, before COS + 1.75 s = "
                          f"{completion_of_steer + max(FMVSS126_RATIO_LIMITS):.2f} s: the "
                          "ratios cannot be judged")
    start = int(np.searchsorted(time, beginning_of_steer))
    first_sign = np.sign(steer[start + 1:][np.flatnonzero(steer[start + 1:])[0]])
    reversal = start + 1 + int(np.flatnonzero(np.sign(steer[start + 1:]) == -first_sign)[0])
    lobe = -first_sign * yaw_rate[reversal:]
    rising = np.flatnonzero((lobe[1:-1] >= lobe[:-2]) & (lobe[1:-1] > lobe[2:]) & (lobe[1:-1] > 0))
    peak = lobe[rising[0] + 1] if rising.size else float(np.max(lobe))
    ratios = [float(-first_sign * np.interp(completion_of_steer + delay, time, yaw_rate) / peak)
              for delay in FMVSS126_RATIO_LIMITS]
    x0, y0 = np.interp(beginning_of_steer, time, x_position), np.interp(beginning_of_steer, time,
                                                                         y_position)
    # The initial straight-line path: the direction of travel just before the steering starts.
    steer_start = int(np.flatnonzero(steer)[0])
    before = max(steer_start - PATH_DIRECTION_SAMPLES, 0)
    last = max(steer_start, before + 1)
    heading = math.atan2(y_position[last] - y_position[before],
                         x_position[last] - x_position[before])
    t_check = beginning_of_steer + FMVSS126_DISPLACEMENT_TIME
    dx = np.interp(t_check, time, x_position) - x0
    dy = np.interp(t_check, time, y_position) - y0
    lateral = -math.sin(heading) * dx + math.cos(heading) * dy
    return SineWithDwellMetrics(float(-first_sign * peak), ratios[0], ratios[1],
                                float(first_sign * lateral))


@dataclass(frozen=True)
class StepResponseMetrics(MetricRecord):
    """ISO 7401 step-steer characteristics."""

    steady_state: float
    """Mean response over the last ``settle_window`` seconds."""
    response_time: float
    """From 50 % of the steer to 90 % of the steady-state response [s]."""
    peak_response_time: float
    """From 50 % of the steer to the peak response [s]."""
    overshoot: float
    """(peak − steady state) / steady state [-]."""


def step_response_metrics(run, test=None, *, signal: str = "yaw_rate",
                          settle_window: float = 0.5) -> StepResponseMetrics:
    """ISO 7401 response time, peak response time and overshoot of ``signal`` to a step steer.

    Parameters
    ----------
    run : SimResult
        With ``steer_front`` and ``signal``.
    test : Maneuver, optional
        The step steer (not read: the step is found in ``steer_front``).
    signal : str
        The response: ``yaw_rate`` or ``lateral_acceleration``.
    settle_window : float
        The closing part of the run over which the steady state is averaged [s].
    """
    metric = "step_response_metrics"
    steer, response = run_signal(run, "steer_front", metric), run_signal(run, signal, metric)
    time = _check_series(run.time, steer, response)
    steer = np.abs(steer)
    if np.max(steer) == 0:
        raise MetricError("step_response_metrics needs a step steer; steer_front stays 0")
    final = time >= time[-1] - settle_window
    steady = float(np.mean(response[final]))
    sign = np.sign(steady) or 1.0
    half_steer = time[int(np.argmax(steer >= 0.5 * np.max(steer)))]
    scaled = sign * response
    reached = time[int(np.argmax(scaled >= 0.9 * abs(steady)))]
    peak_index = int(np.argmax(scaled))
    return StepResponseMetrics(steady, float(reached - half_steer),
                               float(time[peak_index] - half_steer),
                               float((scaled[peak_index] - abs(steady)) / abs(steady)))


def handwheel_angle_at(lateral_acceleration, handwheel_angle, target: float = 0.3 * GRAVITY):
    """Handwheel angle at which a slowly-increasing-steer run first reaches ``target`` a_y.

    Linear interpolation between the samples around the crossing (FMVSS 126 S6.3.1 uses a
    linear fit of the ramp; at 13.5 °/s the two agree within the sampling).

    Parameters
    ----------
    lateral_acceleration : numpy.ndarray
        a_y of the run [m/s²].
    handwheel_angle : numpy.ndarray
        The handwheel angle of the run [deg].
    target : float
        The a_y sought [m/s²] (0.3 g by default).
    """
    ay = np.abs(np.asarray(lateral_acceleration, float))
    above = np.flatnonzero(ay >= target)
    if above.size == 0:
        raise ParameterError(f"the run never reaches a_y = {target:.3f} m/s² "
                             f"(largest {ay.max():.3f})")
    k = int(above[0])
    if k == 0:
        return float(handwheel_angle[0])
    handwheel = np.asarray(handwheel_angle, float)
    return float(np.interp(target, ay[k - 1:k + 1], handwheel[k - 1:k + 1]))


@dataclass(frozen=True)
class CircleUndersteer(MetricRecord):
    """ISO 4138 understeer gradients from a constant-radius run [rad/(m/s²)]."""

    linear_range: float
    """K₀ of the odd fit δ − δ_A = K₀ a_y + K₃ a_y³: the gradient as a_y → 0."""
    mean: float
    """Slope of the straight line through the origin over the whole a_y range."""


def circle_understeer_gradient(run, test=None, *, wheelbase: float,
                               max_lateral_acceleration: float = 0.3 * GRAVITY,
                               after: float = 0.0) -> CircleUndersteer:
    """Understeer gradient of a constant-radius (ISO 4138) run with a slowly rising speed.

    δ_A = L r / v_x is the Ackermann angle of the circle actually driven, so a driver's small
    radius error does not bias the result. δ − δ_A is odd in a_y; its cubic term carries the
    tyres' and the load transfer's nonlinearity (second order in a_y), so K₀ is the
    linear-range gradient that the bicycle model and :mod:`vdc.cornering` describe.

    Parameters
    ----------
    run : SimResult
        With the road-wheel steer ``steer_front`` δ [rad], ``yaw_rate`` [rad/s], ``vx`` [m/s]
        and ``lateral_acceleration`` [m/s²].
    test : Maneuver, optional
        The constant-radius manoeuvre (not read: the circle driven is found in the run).
    wheelbase : float
        L [m].
    max_lateral_acceleration : float
        Upper end of the a_y range used [m/s²].
    after : float
        Samples before this time [s] are left out (the start transient).
    """
    metric = "circle_understeer_gradient"
    steer, yaw_rate, vx, ay = (run_signal(run, name, metric) for name in (
        "steer_front", "yaw_rate", "vx", "lateral_acceleration"))
    use = (np.abs(ay) <= max_lateral_acceleration) & (vx > 0) & (np.asarray(run.time) > after)
    if np.count_nonzero(use) < 10:
        raise MetricError(f"{metric} needs at least 10 samples with |a_y| <= "
                          f"{max_lateral_acceleration:.2f} m/s² after {after:g} s; the run has "
                          f"{np.count_nonzero(use)}")
    excess = steer[use] - wheelbase * yaw_rate[use] / vx[use]
    a = ay[use]
    odd = np.linalg.lstsq(np.column_stack([a, a**3]), excess, rcond=None)[0]
    mean = float(a @ excess / (a @ a))
    return CircleUndersteer(float(odd[0]), mean)


def understeer_gradient_at(run, *, wheelbase: float, lateral_acceleration: float = 4.0,
                           band: float = 0.5) -> float:
    """Understeer gradient K [rad/(m/s²)] at ``lateral_acceleration`` in a slowly increasing
    steer (ISO 4138 constant speed, or the FMVSS 126 ramp).

    K = d(δ − δ_A)/da_y with δ_A = L r / v_x the Ackermann angle of the path being driven: the
    slope of a straight line fitted to δ − δ_A against a_y over ``lateral_acceleration`` ±
    ``band`` [m/s²] (both signs of a_y are folded onto one), on the first passage through the
    band only (up to where |a_y| first leaves it upwards: past the limit a car may spin and
    pass the band again). Positive: understeer.

    Parameters
    ----------
    run : SimResult
        A slowly increasing steer run.
    wheelbase : float
        L [m].
    lateral_acceleration : float
        Where K is read [m/s²].
    band : float
        Half-width of the a_y band the slope is fitted over [m/s²].
    """
    metric = "understeer_gradient_at"
    steer, yaw_rate, vx, ay = (run_signal(run, name, metric) for name in (
        "steer_front", "yaw_rate", "vx", "lateral_acceleration"))
    sign = np.sign(ay)
    above = np.abs(ay) > lateral_acceleration + band
    rising = np.arange(ay.size) < (int(np.argmax(above)) if above.any() else ay.size)
    use = rising & (np.abs(np.abs(ay) - lateral_acceleration) <= band) & (vx > 0)
    if np.count_nonzero(use) < 10:
        raise MetricError(f"{metric} needs at least 10 samples with |a_y| within "
                          f"{lateral_acceleration:g} ± {band:g} m/s²; the run has "
                          f"{np.count_nonzero(use)}")
    excess = sign[use] * (steer[use] - wheelbase * yaw_rate[use] / vx[use])
    slope, _ = np.polyfit(np.abs(ay[use]), excess, 1)
    return float(slope)


def peak_roll_angle(roll_angle) -> float:
    """Largest |φ| [rad].

    Parameters
    ----------
    roll_angle : numpy.ndarray
        φ [rad].
    """
    return float(np.max(np.abs(roll_angle)))


def wheel_lift_time(time, normal_loads, threshold: float = 0.0) -> float:
    """Total time [s] during which any wheel carries no more than ``threshold`` [N].

    ``normal_loads``: array (samples, wheels).

    Parameters
    ----------
    time : numpy.ndarray
        Time [s].
    normal_loads : numpy.ndarray
        (samples, wheels) normal loads [N].
    threshold : float
        Load at or below which a wheel counts as lifted [N].
    """
    time = np.asarray(time, float)
    lifted = np.any(np.asarray(normal_loads, float) <= threshold, axis=1)
    return _time_where(time, lifted)


def two_wheel_lift_time(time, normal_loads, threshold: float = 0.0) -> float:
    """Total time [s] during which both wheels of one side carry no more than ``threshold``
    [N]: the NHTSA fishhook's criterion of a rollover (two-wheel lift, Forkenbrock et al.,
    DOT HS 809 513, 2002), against :func:`wheel_lift_time`'s any one wheel.

    ``normal_loads``: array (samples, wheels) in the order fl, fr, rl, rr.

    Parameters
    ----------
    time : numpy.ndarray
        Time [s].
    normal_loads : numpy.ndarray
        (samples, 4) normal loads [N], fl, fr, rl, rr.
    threshold : float
        Load at or below which a wheel counts as lifted [N].
    """
    time = np.asarray(time, float)
    loads = np.asarray(normal_loads, float)
    if loads.ndim != 2 or loads.shape[1] != len(WHEELS):
        raise ParameterError(f"normal_loads must be (samples, {len(WHEELS)}) in the order "
                             f"{WHEELS}; got shape {loads.shape}")
    off = loads <= threshold
    left, right = (WHEELS.index("fl"), WHEELS.index("rl")), (WHEELS.index("fr"),
                                                            WHEELS.index("rr"))
    lifted = (off[:, left].all(axis=1)) | (off[:, right].all(axis=1))
    return _time_where(time, lifted)


def _time_where(time: np.ndarray, where: np.ndarray) -> float:
    """Total time [s] of the samples where ``where`` holds (each sample lasting to the next;
    the last as long as the one before)."""
    steps = np.diff(time, append=time[-1] + (time[-1] - time[-2]))
    return float(np.sum(steps[where]))
