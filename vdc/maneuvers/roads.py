"""Road profiles: ISO 8608 random roads, bumps and potholes, and the wheel inputs they give.

ISO 8608 displacement PSD: G_d(n) = G_d(n₀) (n / n₀)^−w with n₀ = 0.1 cycle/m, w = 2, and the
class values G_d(n₀) = 16·4^k × 10⁻⁶ m³ for classes A (k = 0) to H (k = 7), the geometric means
of each class (``tests/data/iso8608_classes.json``, with its source; the class limits are
half and double these).

A random profile is a sum of cosines on the frequency grid n_k = k / length with random phases
(harmonic superposition, evaluated by an inverse FFT). Each amplitude carries the PSD's exact
integral over its bin, A_k² / 2 = ∫ G_d dn, so the profile's variance equals the band
integral of the class PSD exactly: σ² = G_d(n₀) n₀² (1/n_min − 1/n_max).

References
----------
ISO 8608:2016, Mechanical vibration — Road surface profiles; Mucka (2018), "Simulated road
profiles according to ISO 8608 in vibration analysis", J. Testing and Evaluation 46(1).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vdc.errors import ConfigError
from vdc.validation import choice_argument, nonnegative_argument, positive_argument

__all__ = [
    "ISO8608_CLASSES",
    "ISO8608_REFERENCE_FREQUENCY",
    "RoadProfile",
    "bump",
    "iso8608_band_rms",
    "iso8608_profile",
    "iso8608_psd",
    "pothole",
    "wheel_road_inputs",
]

ISO8608_REFERENCE_FREQUENCY = 0.1
"""n₀ [cycle/m]."""
ISO8608_WAVINESS = 2.0
"""w [-]."""
ISO8608_CLASSES = {name: 16e-6 * 4.0**k for k, name in enumerate("ABCDEFGH")}
"""Class values G_d(n₀) [m³] (geometric means of the classes)."""
ISO8608_BAND = (0.011, 2.83)
"""[cycle/m] Spatial-frequency band of ISO 8608 (wavelengths 0.35 m to 91 m)."""


@dataclass(frozen=True)
class RoadProfile:
    """Road height [m] against distance [m] along the track; linear interpolation between.

    Parameters
    ----------
    distance : numpy.ndarray
        Distance along the track [m], increasing.
    height : numpy.ndarray
        Road height there [m].
    """

    distance: np.ndarray
    height: np.ndarray

    def __call__(self, distance) -> np.ndarray:
        """Height at ``distance`` [m] (0 before and after the profile)."""
        return np.interp(distance, self.distance, self.height, left=0.0, right=0.0)

    def __add__(self, other: RoadProfile) -> RoadProfile:
        grid = np.union1d(self.distance, other.distance)
        return RoadProfile(grid, self(grid) + other(grid))


def _class_value(road_class: str) -> float:
    return ISO8608_CLASSES[choice_argument("road_class", str(road_class).upper(),
                                           ISO8608_CLASSES)]


def iso8608_psd(road_class: str, frequency) -> np.ndarray:
    """G_d(n) [m³] of ``road_class`` at spatial frequency n [cycle/m].

    Parameters
    ----------
    road_class : str
        ISO 8608 class ``"A"`` to ``"H"``.
    frequency : float or numpy.ndarray
        Spatial frequency n [cycle/m].
    """
    n = np.asarray(frequency, dtype=float)
    return _class_value(road_class) * (n / ISO8608_REFERENCE_FREQUENCY) ** -ISO8608_WAVINESS


def iso8608_band_rms(road_class: str, band: tuple[float, float] = ISO8608_BAND) -> float:
    """RMS height [m] of the class PSD over ``band``: √(G_d(n₀) n₀² (1/n_min − 1/n_max)).

    Parameters
    ----------
    road_class : str
        ISO 8608 class ``"A"`` to ``"H"``.
    band : tuple of float
        (n_min, n_max) [cycle/m].
    """
    low, high = band
    n0 = ISO8608_REFERENCE_FREQUENCY
    return math.sqrt(_class_value(road_class) * n0**2 * (1 / low - 1 / high))


def iso8608_profile(road_class: str, length: float = 1000.0, spacing: float = 0.05,
                    band: tuple[float, float] = ISO8608_BAND,
                    seed: int | None = None) -> RoadProfile:
    """A random road of ``road_class`` (A–H), ``length`` [m] long, sampled every ``spacing``.

    Parameters
    ----------
    road_class : str
    length, spacing : float
        [m]; the band's upper frequency must stay below the Nyquist frequency 1/(2 spacing).
    band : (float, float)
        Spatial-frequency band [cycle/m]. The profile's RMS is the class value over the band
        exactly (to round-off) when the band lies between two frequency bins 1/length and the
        last bin below the Nyquist frequency.
    seed : int, optional
        Random phases seed, for a reproducible road.
    """
    length = positive_argument("length", length, "m")
    spacing = positive_argument("spacing", spacing, "m")
    low, high = band
    if not 0 < low < high <= 1 / (2 * spacing):
        raise ConfigError(
            f"band must satisfy 0 < n_min < n_max <= 1/(2 spacing) = {1 / (2 * spacing):g}; "
            f"got {band}"
        )
    n0, value = ISO8608_REFERENCE_FREQUENCY, _class_value(road_class)
    samples = round(length / spacing)
    resolution = 1 / (samples * spacing)  # the record is periodic: n_k = k / length
    # every bin [(k − ½) Δn, (k + ½) Δn] that overlaps the band, clipped to it: the bins tile
    # the band exactly, so the RMS is the class value over the band for any band and spacing
    # (rounding in low / Δn can no longer drop an edge bin)
    first = max(1, math.floor(low / resolution + 0.5))
    last = min(samples // 2 - 1, math.ceil(high / resolution - 0.5))
    k = np.arange(first, last + 1)
    lower = np.maximum((k - 0.5) * resolution, low)
    upper = np.minimum((k + 0.5) * resolution, high)
    inside = upper > lower
    k, lower, upper = k[inside], lower[inside], upper[inside]
    bin_power = value * n0**2 * (1 / lower - 1 / upper)  # ∫ G_d dn over each bin
    amplitude = np.sqrt(2 * bin_power)
    phase = np.random.default_rng(seed).uniform(0, 2 * np.pi, k.size)
    spectrum = np.zeros(samples, dtype=complex)
    spectrum[k] = amplitude * np.exp(1j * phase)
    height = samples * np.fft.ifft(spectrum).real  # Σ_k A_k cos(2π n_k x + φ_k), by FFT
    return RoadProfile(np.arange(samples) * spacing, height)


def bump(height: float = 0.05, length: float = 0.5, position: float = 10.0) -> RoadProfile:
    """A cosine bump of ``height`` [m] and base ``length`` [m] starting at ``position`` [m].

    Parameters
    ----------
    height : float
        Height [m].
    length : float
        Base length [m].
    position : float
        Where it starts [m].
    """
    h = nonnegative_argument("height", height, "m")
    base = positive_argument("length", length, "m")
    distance = position + np.linspace(0.0, base, 51)
    return RoadProfile(distance, h * (1 - np.cos(2 * np.pi * (distance - position) / base)) / 2)


def pothole(depth: float = 0.05, length: float = 0.6, position: float = 10.0) -> RoadProfile:
    """A pothole: steep edges ``depth`` [m] deep over ``length`` [m] from ``position`` [m].

    Parameters
    ----------
    depth : float
        Depth [m].
    length : float
        Length [m].
    position : float
        Where it starts [m].
    """
    d = nonnegative_argument("depth", depth, "m")
    base = positive_argument("length", length, "m")
    edge = min(0.02, base / 4)
    distance = position + np.array([0.0, edge, base - edge, base])
    return RoadProfile(distance, np.array([0.0, -d, -d, 0.0]))


def wheel_road_inputs(left: RoadProfile, speed: float, wheelbase: float,
                      right: RoadProfile | None = None,
                      corners: tuple[str, ...] = ("fl", "fr", "rl", "rr")) -> dict:
    """Road-displacement schedules per wheel at constant ``speed`` [m/s].

    Front wheels see the road at distance v t, rear wheels at v t − L (the front-to-rear
    delay L / v). ``right`` defaults to ``left`` (no roll input). Corner names follow the
    plant: ``("fl", "fr", "rl", "rr")``, ``("front", "rear")`` or ``("",)`` for a quarter car.

    Parameters
    ----------
    left : RoadProfile
        The road under the left wheels.
    speed : float
        Speed [m/s].
    wheelbase : float
        L [m].
    right : RoadProfile, optional
        The road under the right wheels.
    corners : tuple of str
        The plant's corners.
    """
    v = positive_argument("speed", speed, "m/s")
    base = nonnegative_argument("wheelbase", wheelbase, "m")
    right = left if right is None else right
    tracks = {"fl": (left, 0.0), "fr": (right, 0.0), "rl": (left, base), "rr": (right, base),
              "front": (left, 0.0), "rear": (left, base), "": (left, 0.0)}
    schedules = {}
    for corner in corners:
        profile, lag = tracks[corner]
        name = f"road_displacement_{corner}" if corner else "road_displacement"
        schedules[name] = (lambda t, p=profile, d=lag: p(v * np.asarray(t) - d))
    return schedules
