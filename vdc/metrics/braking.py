"""Braking and slip-control metrics: stopping distance, mean deceleration, locking, tracking.

The run-level metrics take the run (and its manoeuvre) and refuse a run they cannot judge with
:class:`~vdc.errors.MetricError`: a stop that did not stop has no stopping distance.
"""

from __future__ import annotations

import numpy as np

from vdc.conventions import GRAVITY
from vdc.errors import MetricError, ParameterError
from vdc.metrics.record import run_signal

__all__ = [
    "MOTOR_EFFICIENCY",
    "STOPPED_SPEED",
    "ideal_stopping_distance",
    "speed_signal",
    "longest_lock",
    "mean_fully_developed_deceleration",
    "regenerated_energy",
    "slip_tracking_rms",
    "stopping_distance",
]

LOCK_SLIP = -0.9
"""κ below which a wheel counts as locked."""
LOCK_MIN_SPEED = 15 / 3.6
"""[m/s] Locking below this speed is allowed (the car no longer needs to steer)."""


def ideal_stopping_distance(speed: float, mu: float) -> float:
    """v² / (2 μ g) [m]: the stop at the friction limit, no reaction time.

    Parameters
    ----------
    speed : float
        Initial speed v [m/s].
    mu : float
        Road friction μ [-].
    """
    if not (speed >= 0 and mu > 0):
        raise ParameterError(f"speed must be >= 0 and mu > 0; got {speed!r}, {mu!r}")
    return speed**2 / (2 * mu * GRAVITY)


STOPPED_SPEED = 0.5
"""[m/s] A run whose speed ends above this has not stopped: no stopping distance."""


def speed_signal(run) -> str:
    """The name of the path speed of ``run``: ``speed`` where the plant logs it (a spinning
    car's body-axis v_x is not its speed), else ``vx``.

    Parameters
    ----------
    run : SimResult
        The run.
    """
    return "speed" if "speed" in run else "vx"


def _speed(run, signal: str | None, metric: str) -> tuple[np.ndarray, np.ndarray]:
    """(time, the speed signal: :func:`speed_signal` unless ``signal`` names another)."""
    return np.asarray(run.time, float), run_signal(run, signal or speed_signal(run), metric)


def stopping_distance(run, test=None, *, signal: str | None = None,
                      stopped_below: float = STOPPED_SPEED) -> float:
    """Distance [m] from brake onset to standstill, s = ∫ v dt.

    Parameters
    ----------
    run : SimResult
    test : Maneuver, optional
        The braking manoeuvre; its ``info["brake_start"]`` [s] (else the run's, else 0) is
        where the distance starts.
    signal : str, optional
        The speed integrated: ``speed`` (path speed) where the run has it, else ``vx``.
    stopped_below : float
        [m/s] The run must end below this speed.

    Raises
    ------
    MetricError
        The run ends faster than ``stopped_below``: it did not stop, so it has no stopping
        distance (a locked car on ice sliding on when the run ends).
    """
    time, speed = _speed(run, signal, "stopping_distance")
    if speed[-1] > stopped_below:
        raise MetricError(f"the car did not stop: {speed[-1] * 3.6:.1f} km/h at the end of the "
                          f"run (t = {time[-1]:.2f} s); a stopping distance needs a run that "
                          f"ends below {stopped_below * 3.6:.1f} km/h (run longer, or stop it "
                          "with Standstill)")
    start = _brake_start(run, test)
    mask = time >= start
    return float(np.trapezoid(speed[mask], time[mask]))


def _brake_start(run, test) -> float:
    for source in (getattr(test, "info", None), run.info):
        if source and "brake_start" in source:
            return float(source["brake_start"])
    return 0.0


def mean_fully_developed_deceleration(run, *, signal: str | None = None) -> float:
    """MFDD (UN R13-H): (v_b² − v_e²) / (2 (s_e − s_b)) between 0.8 v₀ and 0.1 v₀ [m/s²].

    ``signal`` as :func:`stopping_distance`; MetricError if the run does not slow from 0.8 v₀
    to 0.1 v₀.

    Parameters
    ----------
    run : SimResult
        A braking run.
    signal : str, optional
        The speed signal (default: :func:`speed_signal`).
    """
    time, vx = _speed(run, signal, "mean_fully_developed_deceleration")
    distance = np.concatenate([[0.0], np.cumsum(np.diff(time) * (vx[1:] + vx[:-1]) / 2)])
    v0 = vx[0]
    begin = int(np.argmax(vx <= 0.8 * v0))
    end = int(np.argmax(vx <= 0.1 * v0))
    if not (vx[end] <= 0.1 * v0) or end <= begin:
        raise MetricError(f"MFDD needs a run that slows from 0.8 v0 to 0.1 v0; it starts at "
                          f"{v0 * 3.6:.1f} km/h and ends at {vx[-1] * 3.6:.1f} km/h")
    return float((vx[begin] ** 2 - vx[end] ** 2) / (2 * (distance[end] - distance[begin])))


def longest_lock(time, slip, vx, threshold: float = LOCK_SLIP,
                 min_speed: float = LOCK_MIN_SPEED) -> float:
    """Longest time [s] a wheel stays locked (κ < ``threshold``) while v_x > ``min_speed``.

    Parameters
    ----------
    time : numpy.ndarray
        Time [s].
    slip : numpy.ndarray
        Longitudinal slip κ [-] of one wheel.
    vx : numpy.ndarray
        Speed [m/s].
    threshold : float
        κ below which the wheel counts as locked.
    min_speed : float
        Speed below which locking does not count [m/s].
    """
    time = np.asarray(time, float)
    locked = (np.asarray(slip, float) < threshold) & (np.asarray(vx, float) > min_speed)
    if not locked.any():
        return 0.0
    edges = np.diff(np.concatenate(([0], locked.astype(np.int8), [0])))
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1) - 1
    return float(np.max(time[ends] - time[starts] + (time[1] - time[0])))


def slip_tracking_rms(slip, target, mask=None) -> float:
    """RMS of slip − target over the samples in ``mask`` (all if None) [-].

    Parameters
    ----------
    slip : numpy.ndarray
        Braking slip [-].
    target : float or numpy.ndarray
        Its target [-].
    mask : numpy.ndarray of bool, optional
        The samples to include.
    """
    error = np.asarray(slip, float) - np.asarray(target, float)
    if mask is not None:
        error = error[np.asarray(mask, bool)]
    return float(np.sqrt(np.mean(error**2)))


MOTOR_EFFICIENCY = 0.9
"""η of motor and inverter, from the wheel's mechanical power to the battery."""


def regenerated_energy(run, wheels=("fl", "fr"), efficiency: float = MOTOR_EFFICIENCY) -> float:
    """E = η ∫ Σ_w max(−T_m,w ω_w, 0) dt [J]: what electric motors braking by regeneration
    returned to the battery (the power that drives, T_m ω > 0, counts nothing).

    Parameters
    ----------
    run : SimResult
        A run with ``motor_torque_<w>`` and ``wheel_speed_<w>``.
    wheels : sequence of str
        The motors' wheels.
    efficiency : float
        η [-], in (0, 1].
    """
    if not 0.0 < efficiency <= 1.0:
        raise ParameterError(f"efficiency must lie in (0, 1]; got {efficiency!r}")
    metric = "regenerated_energy"
    time = np.asarray(run.time, dtype=float)
    step = np.diff(time, append=time[-1])
    power = sum(np.maximum(-run_signal(run, f"motor_torque_{w}", metric)
                           * run_signal(run, f"wheel_speed_{w}", metric), 0.0) for w in wheels)
    return float(efficiency * np.sum(power * step))
