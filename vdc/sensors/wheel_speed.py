"""Wheel-speed sensor: a toothed pulse wheel read by edge timing, as an ABS control unit does.

A pulse wheel of z teeth turns with the wheel; the sensor (inductive or active Hall) gives an
edge each time a tooth passes. The control unit counts the edges that arrive in each sample
period and times the last one, and computes

    ω_meas = N (2π / z) / (t_N − t_0)

over the N whole tooth pitches between the last edge of the previous period (t_0) and the
last of this one (t_N): the mean speed over whole teeth, with the tooth count quantised to
the sample time. Where no edge arrives in a period (a slow or locking wheel), the reading is
bounded by what a tooth not yet passed allows, ω_meas = min(ω_prev, (2π / z) / (t − t_0)), and
is zero once no edge has come for ``timeout`` (standstill: below (2π / z) / timeout, 1.3 rad/s
or 1.5 km/h with the defaults, the wheel reads as stopped). The teeth are not perfect: each
pitch differs from 2π / z by a fixed random fraction (``pitch_error`` rms, drawn from the
seed), which the control unit does not know; white noise on top is optional.

Between samples the wheel angle is the trapezoidal integral of the sampled true wheel speed
and each edge time is interpolated in the period (exact for a linearly changing speed). The
edges passed up to an angle θ are counted per tooth, N(θ) = z ⌊θ / 2π⌋ + #{teeth with
e_k ≤ θ mod 2π}, the same formula on numbers and on symbols, so the fused loop counts the
same edges as the numeric one.

Typical figures: 43–48 teeth on a passenger car's pulse wheel (Bosch, *Automotive Handbook*,
"Wheel-speed sensors"; 44 in a Hyundai service specification), sensor frequency range
1–2000 Hz; a pitch tolerance of a few tenths of a percent is representative (an assumption
here, not a measured wheel).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import casadi as ca
import numpy as np

from vdc import backend as bk
from vdc.conventions import WHEELS, corner_signal_names
from vdc.errors import ParameterError
from vdc.sensors.sampled import SampledSensor
from vdc.validation import nonnegative_argument, positive_argument

__all__ = ["WheelSpeedSensor"]

TWO_PI = 2.0 * math.pi


@dataclass
class WheelSpeedSensor(SampledSensor):
    """Edge-timing wheel-speed readings ``wheel_speed_measured_<w>`` [rad/s] per wheel.

    Parameters
    ----------
    teeth : int
        Teeth z of the pulse wheel (≥ 4).
    pitch_error : float
        Rms deviation of each tooth pitch from 2π / z, as a fraction [-].
    noise : float
        Standard deviation [rad/s] of white noise added to each reading.
    timeout : float
        [s] without an edge after which the wheel reads 0.
    dt : float
        Sample period [s] (the control unit's wheel-speed task).
    latency : float
        [s], a whole number of samples (the readings' transport to the controller).
    seed : int
        Seed of the pitch errors (one wheel set per seed) and the noise.
    wheels : tuple of str

    Notes
    -----
    Reads ``wheel_speed_<w>``; the sensor gives a speed's magnitude (no direction).
    """

    teeth: int = 48
    pitch_error: float = 0.002
    noise: float = 0.0
    timeout: float = 0.1
    dt: float = 0.002
    latency: float = 0.0
    seed: int = 0
    wheels: tuple[str, ...] = WHEELS

    def __post_init__(self) -> None:
        if isinstance(self.teeth, bool) or not isinstance(self.teeth, int) or self.teeth < 4:
            raise ParameterError(f"teeth must be a whole number >= 4; got {self.teeth!r}")
        nonnegative_argument("pitch_error", self.pitch_error)
        if self.pitch_error >= 0.2:
            raise ParameterError(f"pitch_error is a fraction of the pitch, below 0.2; got "
                                 f"{self.pitch_error!r}")
        nonnegative_argument("noise", self.noise, "rad/s")
        positive_argument("timeout", self.timeout, "s")
        self._check_timing()
        self.reads = corner_signal_names("wheel_speed", self.wheels)
        self.published_names = corner_signal_names("wheel_speed_measured", self.wheels)
        self.reset()

    @property
    def draws_per_sample(self) -> int:
        """One number per wheel where the readings are noisy."""
        return len(self.wheels) if self.noise else 0

    def start(self) -> None:
        """Draw each wheel's tooth pitches and the angle it starts at."""
        count, nominal = len(self.wheels), TWO_PI / self.teeth
        pitches = nominal * (1.0 + self.pitch_error * self.rng.standard_normal((count,
                                                                                self.teeth)))
        pitches *= TWO_PI / pitches.sum(axis=1, keepdims=True)  # a closed wheel
        self._edges = np.cumsum(pitches, axis=1)
        """Angle of each tooth edge in its revolution [rad], per wheel."""
        self._angle = self.rng.uniform(0.0, TWO_PI, count)

    def memory_after_start(self) -> list[float]:
        """Per wheel: its angle [rad], the edges passed up to it (counted from revolution 0),
        the angle of the last of them [rad], its last sampled speed [rad/s], its reading
        [rad/s] and the time since its last edge [s] (the four wheels' angles first, then
        their edge counts, ...)."""
        passed = [self._passed(i, float(angle)) for i, angle in enumerate(self._angle)]
        count = len(self.wheels)
        return [*map(float, self._angle), *(float(n) for n, _ in passed),
                *(float(last) for _, last in passed), *[0.0] * (3 * count)]

    def _passed(self, wheel: int, angle):
        """(the edges passed from revolution 0 up to ``angle`` [rad], the angle [rad] of the
        last of them), on numbers or symbols.

        With the revolution n = ⌊θ / 2π⌋ and the c teeth whose edges lie at or below
        θ − 2π n, N = z n + c, and the last edge lies at 2π n + e_c (c ≥ 1: the largest edge
        at or below, the edges rising) or 2π (n − 1) + e_z (c = 0)."""
        edges = self._edges[wheel]
        revolution = bk.floor(angle / TWO_PI)
        within = angle - revolution * TWO_PI
        if bk.is_symbolic(angle):
            reached = ca.DM(edges) <= within
            teeth = ca.sum1(reached)
            below = ca.mmax(reached * ca.DM(edges))
        else:
            teeth = float(np.count_nonzero(edges <= within))
            below = float(edges[max(int(teeth) - 1, 0)])
        last = bk.where(teeth >= 1.0, revolution * TWO_PI + below,
                        (revolution - 1.0) * TWO_PI + float(edges[-1]))
        return revolution * self.teeth + teeth, last

    def sample(self, sampled, memory, signals, noise):
        """Turn each wheel over the period, time its edges and update its reading.

        The angle advances by the trapezoidal integral of the sampled speeds; the last edge
        in the period is timed by linear interpolation between the samples."""
        count, pitch = len(self.wheels), TWO_PI / self.teeth
        angles, passed, last_edges, speeds, readings, since = (
            memory[j * count:(j + 1) * count] for j in range(6))
        angles_next, passed_next, last_next = [], [], []
        speeds_next, readings_next, since_next, published = [], [], [], []
        for i, name in enumerate(self.reads):
            speed = bk.abs_(signals[name])
            before = angles[i]
            after = before + 0.5 * (speeds[i] + speed) * self.dt
            edges_after, last = self._passed(i, after)
            edges = edges_after - passed[i]
            offset = self.dt * (last - before) / bk.safe_positive(after - before)
            timed = edges * pitch / bk.safe_positive(offset + since[i])
            waited = since[i] + self.dt
            untimed = bk.where(waited > self.timeout, 0.0,
                               bk.minimum(readings[i], pitch / bk.safe_positive(waited)))
            rolling_since = (before - last_edges[i]) / bk.maximum(speed, 1e-9)  # before the run
            reading = bk.where(sampled, bk.where(edges > 0.0, timed, untimed), speed)
            angles_next.append(bk.where(sampled, after, before))
            passed_next.append(bk.where(sampled, edges_after, passed[i]))
            last_next.append(bk.where(sampled, last, last_edges[i]))
            speeds_next.append(speed)
            readings_next.append(reading)
            since_next.append(bk.where(sampled, bk.where(edges > 0.0, self.dt - offset, waited),
                                       rolling_since))
            published.append(bk.maximum(reading + self.noise * noise[i], 0.0) if self.noise
                             else reading)
        return [*angles_next, *passed_next, *last_next, *speeds_next, *readings_next,
                *since_next], published
