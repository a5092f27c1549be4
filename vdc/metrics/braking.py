"""Braking and slip-control metrics: stopping distance, mean deceleration, locking, tracking."""

from __future__ import annotations

import numpy as np

from vdc.conventions import GRAVITY
from vdc.errors import ParameterError

__all__ = [
    "ideal_stopping_distance",
    "longest_lock",
    "mean_fully_developed_deceleration",
    "slip_tracking_rms",
    "stopping_distance",
]

LOCK_SLIP = -0.9
"""κ below which a wheel counts as locked."""
LOCK_MIN_SPEED = 15 / 3.6
"""[m/s] Locking below this speed is allowed (the car no longer needs to steer)."""


def ideal_stopping_distance(speed: float, mu: float) -> float:
    """v² / (2 μ g) [m]: the stop at the friction limit, no reaction time."""
    if not (speed >= 0 and mu > 0):
        raise ParameterError(f"speed must be >= 0 and mu > 0; got {speed!r}, {mu!r}")
    return speed**2 / (2 * mu * GRAVITY)


def stopping_distance(time, vx, brake_start: float = 0.0) -> float:
    """Distance [m] travelled from ``brake_start`` to the end of the run (∫ v_x dt)."""
    time, vx = np.asarray(time, float), np.asarray(vx, float)
    mask = time >= brake_start
    return float(np.trapezoid(vx[mask], time[mask]))


def mean_fully_developed_deceleration(time, vx) -> float:
    """MFDD (UN R13-H): (v_b² − v_e²) / (2 (s_e − s_b)) between 0.8 v₀ and 0.1 v₀ [m/s²]."""
    time, vx = np.asarray(time, float), np.asarray(vx, float)
    distance = np.concatenate([[0.0], np.cumsum(np.diff(time) * (vx[1:] + vx[:-1]) / 2)])
    v0 = vx[0]
    begin = int(np.argmax(vx <= 0.8 * v0))
    end = int(np.argmax(vx <= 0.1 * v0))
    if end <= begin:
        raise ParameterError("the run does not slow from 0.8 v0 to 0.1 v0")
    return float((vx[begin] ** 2 - vx[end] ** 2) / (2 * (distance[end] - distance[begin])))


def longest_lock(time, slip, vx, threshold: float = LOCK_SLIP,
                 min_speed: float = LOCK_MIN_SPEED) -> float:
    """Longest time [s] a wheel stays locked (κ < ``threshold``) while v_x > ``min_speed``."""
    time = np.asarray(time, float)
    locked = (np.asarray(slip, float) < threshold) & (np.asarray(vx, float) > min_speed)
    longest = run_start = 0.0
    for k in range(locked.size):
        if locked[k] and (k == 0 or not locked[k - 1]):
            run_start = time[k]
        if locked[k]:
            longest = max(longest, time[k] - run_start + (time[1] - time[0]))
    return float(longest)


def slip_tracking_rms(slip, target, mask=None) -> float:
    """RMS of slip − target over the samples in ``mask`` (all if None) [-]."""
    error = np.asarray(slip, float) - np.asarray(target, float)
    if mask is not None:
        error = error[np.asarray(mask, bool)]
    return float(np.sqrt(np.mean(error**2)))
