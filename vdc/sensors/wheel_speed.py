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
and each edge time is interpolated in the period (exact for a linearly changing speed).

Typical figures: 43–48 teeth on a passenger car's pulse wheel (Bosch, *Automotive Handbook*,
"Wheel-speed sensors"; 44 in a Hyundai service specification), sensor frequency range
1–2000 Hz; a pitch tolerance of a few tenths of a percent is representative (an assumption
here, not a measured wheel).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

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

    def start(self) -> None:
        """Draw each wheel's tooth pitches and the angle it starts at; no edge timed yet."""
        count, nominal = len(self.wheels), TWO_PI / self.teeth
        pitches = nominal * (1.0 + self.pitch_error * self.rng.standard_normal((count,
                                                                                self.teeth)))
        pitches *= TWO_PI / pitches.sum(axis=1, keepdims=True)  # a closed wheel
        self._edges = np.cumsum(pitches, axis=1)
        """Angle of each tooth edge in its revolution [rad], per wheel."""
        self._angle = self.rng.uniform(0.0, TWO_PI, count)
        self._speed = np.zeros(count)
        self._reading = np.zeros(count)
        self._edge_time = np.full(count, math.nan)
        self._time = math.nan

    def _edge_angle(self, wheel: int, index: int) -> float:
        """The angle [rad] of edge ``index`` counted from revolution 0."""
        revolution, tooth = divmod(index, self.teeth)
        return revolution * TWO_PI + self._edges[wheel, tooth]

    def _first_edge_after(self, wheel: int, angle: float) -> int:
        """The index of the first edge beyond ``angle``."""
        revolution = math.floor(angle / TWO_PI)
        tooth = int(np.searchsorted(self._edges[wheel], angle - revolution * TWO_PI,
                                    side="right"))
        return revolution * self.teeth + tooth

    def measure(self, t, signals) -> dict[str, float]:
        speeds = np.abs([signals[name] for name in self.reads])
        if math.isnan(self._time):  # rolling at this speed before the run
            self._time, self._speed, self._reading = t, speeds, speeds.copy()
            for i in range(len(self.wheels)):
                passed = self._edge_angle(i, self._first_edge_after(i, self._angle[i]) - 1)
                self._edge_time[i] = t - (self._angle[i] - passed) / max(speeds[i], 1e-9)
            return self._readings()
        step = t - self._time
        for i in range(len(self.wheels)):
            self._advance(i, self._time, step, speeds[i])
        self._time, self._speed = t, speeds
        return self._readings()

    def _advance(self, wheel: int, start: float, step: float, speed: float) -> None:
        """Turn ``wheel`` over the period from ``start`` [s], time its edges and update its
        reading."""
        before = self._angle[wheel]
        after = before + 0.5 * (self._speed[wheel] + speed) * step
        first, pitch = self._first_edge_after(wheel, before), TWO_PI / self.teeth
        count = 0
        while self._edge_angle(wheel, first + count) <= after:
            count += 1
        if count:
            last = self._edge_angle(wheel, first + count - 1)
            edge_time = start + step * (last - before) / (after - before)
            self._reading[wheel] = count * pitch / (edge_time - self._edge_time[wheel])
            self._edge_time[wheel] = edge_time
        else:
            waited = start + step - self._edge_time[wheel]
            self._reading[wheel] = (0.0 if waited > self.timeout
                                    else min(self._reading[wheel], pitch / waited))
        self._angle[wheel] = after

    def _readings(self) -> dict[str, float]:
        values = self._reading
        if self.noise:
            values = np.maximum(values + self.noise * self.rng.standard_normal(values.size), 0.0)
        return {name: float(v) for name, v in zip(self.published_names, values, strict=True)}
