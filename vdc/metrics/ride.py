"""Ride metrics: ISO 2631-1 Wk-weighted RMS acceleration, RMS travel, dynamic tyre-load ratio."""

from __future__ import annotations

import numpy as np

from vdc.errors import ParameterError

__all__ = ["dynamic_tire_load_ratio", "iso2631_wk_response", "iso2631_wk_sections", "rms",
           "weighted_rms_acceleration"]

Q_BUTTERWORTH = 1 / np.sqrt(2)
WK_FREQUENCIES = {"f1": 0.4, "f2": 100.0, "f3": 12.5, "f4": 12.5, "f5": 2.37, "f6": 3.35}
"""ISO 2631-1 Table A.2, Wk [Hz]."""
WK_QUALITY = {"Q4": 0.63, "Q5": 0.91, "Q6": 0.91}
"""ISO 2631-1 Table A.2, Wk [-]."""


def iso2631_wk_sections() -> tuple[tuple[list[float], list[float]], ...]:
    """The four second-order sections (numerator, denominator in s) of W_k, ISO 2631-1
    Annex A: high-pass and low-pass band limits, the a–v transition, the upward step."""
    w = {k: 2 * np.pi * v for k, v in WK_FREQUENCIES.items()}
    q = WK_QUALITY
    high_pass = ([1, 0, 0], [1, w["f1"] / Q_BUTTERWORTH, w["f1"] ** 2])
    low_pass = ([w["f2"] ** 2], [1, w["f2"] / Q_BUTTERWORTH, w["f2"] ** 2])
    transition = ([1 / w["f3"], 1], [1 / w["f4"] ** 2, 1 / (q["Q4"] * w["f4"]), 1])
    step = ([1, w["f5"] / q["Q5"], w["f5"] ** 2], [1, w["f6"] / q["Q6"], w["f6"] ** 2])
    return high_pass, low_pass, transition, step


def _wk_polynomials() -> tuple[np.ndarray, np.ndarray]:
    numerator, denominator = np.array([1.0]), np.array([1.0])
    for num, den in iso2631_wk_sections():
        numerator, denominator = np.polymul(numerator, num), np.polymul(denominator, den)
    return numerator, denominator


def iso2631_wk_response(frequency) -> np.ndarray:
    """|W_k| at ``frequency`` [Hz] (band-limiting, a–v transition and upward step).

    Parameters
    ----------
    frequency : float or numpy.ndarray
        Frequency [Hz].
    """
    numerator, denominator = _wk_polynomials()
    s = 2j * np.pi * np.asarray(frequency, float)
    return np.abs(np.polyval(numerator, s) / np.polyval(denominator, s))


def weighted_rms_acceleration(time, acceleration) -> float:
    """Wk-weighted RMS vertical acceleration a_w [m/s²] (ISO 2631-1 eq. 1), uniform samples.

    Parameters
    ----------
    time : numpy.ndarray
        Time [s], uniform.
    acceleration : numpy.ndarray
        Vertical acceleration [m/s²].
    """
    time, acceleration = np.asarray(time, float), np.asarray(acceleration, float)
    steps = np.diff(time)
    if time.size < 3 or np.ptp(steps) > 1e-9 * steps.mean():
        raise ParameterError("weighted_rms_acceleration needs uniformly sampled time")
    numerator, denominator = _wk_polynomials()
    import scipy.signal  # imported here: scipy.signal takes a second to import

    digital = scipy.signal.bilinear(numerator, denominator, fs=1 / steps.mean())
    weighted = scipy.signal.lfilter(*digital, acceleration)
    return rms(weighted)


def rms(values) -> float:
    """Root mean square.

    Parameters
    ----------
    values : array_like
        The samples.
    """
    return float(np.sqrt(np.mean(np.square(values))))


def dynamic_tire_load_ratio(dynamic_tire_force, static_load: float) -> float:
    """RMS dynamic tyre force over the static load [-] (road holding).

    Parameters
    ----------
    dynamic_tire_force : numpy.ndarray
        The tyre force less its static value [N].
    static_load : float
        The static load [N].
    """
    return rms(dynamic_tire_force) / float(static_load)
