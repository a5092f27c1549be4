"""Inertial measurement unit: accelerometers and rate gyros with noise, bias and a lever arm.

The unit sits at ``offset`` = (x, y, z) [m] from the centre of gravity (body axes, ISO 8855).
Rigid-body kinematics carry the centre of gravity's acceleration to it (ω = (p, 0, r), the roll
and yaw rates):

    a_x,IMU = a_x − ṙ y − r² x + r p z
    a_y,IMU = a_y + ṙ x − ṗ z − (r² + p²) y + g sin φ

(the last term: the accelerometer rolls with the body and feels gravity, ISO roll φ). The
angular accelerations ṙ, ṗ are the differences of the sampled true rates over the sample
time. Each channel adds its bias (constant over the run) and white noise of the given density,
σ = density √(1 / (2 dt)) per sample (:func:`~vdc.sensors.sampled.noise_per_sample`).

Typical figures for an automotive MEMS unit (AEC-Q100 yaw-rate sensors, accelerometers): rate
noise density 0.004–0.02 °/s/√Hz, offset after standstill compensation a few tenths of °/s;
accelerometer noise density 100–300 µg/√Hz, offset a few mg. The defaults take the noisy end.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from vdc import backend as bk
from vdc.conventions import GRAVITY
from vdc.errors import ParameterError
from vdc.sensors.sampled import SampledSensor, noise_per_sample
from vdc.validation import nonnegative_argument

__all__ = ["IMU"]

DEGREE = math.pi / 180.0
MILLI_G = 1e-3 * GRAVITY
"""[m/s²] per mg."""
MICRO_G = 1e-6 * GRAVITY


@dataclass
class IMU(SampledSensor):
    """Readings ``longitudinal_acceleration_measured``, ``lateral_acceleration_measured``
    [m/s²], ``yaw_rate_measured`` (and ``roll_rate_measured``) [rad/s].

    Parameters
    ----------
    rate_noise : float
        Gyro noise density [rad/s/√Hz].
    acceleration_noise : float
        Accelerometer noise density [m/s²/√Hz].
    yaw_rate_bias, roll_rate_bias : float
        Gyro offsets [rad/s].
    acceleration_bias : tuple of float
        Accelerometer offsets (x, y) [m/s²].
    offset : tuple of float
        Position (x, y, z) [m] of the unit from the centre of gravity.
    roll : bool
        Measure the roll rate and feel the roll angle (the plant must output ``roll_rate``
        and ``roll_angle``).
    dt, latency : float
        Sample period and latency [s] (a whole number of samples).
    seed : int
    """

    rate_noise: float = 0.02 * DEGREE
    acceleration_noise: float = 300 * MICRO_G
    yaw_rate_bias: float = 0.2 * DEGREE
    roll_rate_bias: float = 0.2 * DEGREE
    acceleration_bias: tuple[float, float] = (5 * MILLI_G, 5 * MILLI_G)
    offset: tuple[float, float, float] = (0.0, 0.0, 0.0)
    roll: bool = False
    dt: float = 0.002
    latency: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        nonnegative_argument("rate_noise", self.rate_noise, "rad/s/√Hz")
        nonnegative_argument("acceleration_noise", self.acceleration_noise, "m/s²/√Hz")
        for name, size in (("acceleration_bias", 2), ("offset", 3)):
            values = tuple(getattr(self, name))
            if len(values) != size or not all(math.isfinite(float(v)) for v in values):
                raise ParameterError(f"{name} must be {size} finite numbers; got {values!r}")
        for name in ("yaw_rate_bias", "roll_rate_bias"):
            if not math.isfinite(getattr(self, name)):
                raise ParameterError(f"{name} must be finite [rad/s]; got {getattr(self, name)!r}")
        self._check_timing()
        rates = ("yaw_rate", "roll_rate") if self.roll else ("yaw_rate",)
        self.reads = ("longitudinal_acceleration", "lateral_acceleration", *rates,
                      *(("roll_angle",) if self.roll else ()))
        self.published_names = tuple(f"{name}_measured" for name in (
            "longitudinal_acceleration", "lateral_acceleration", *rates))
        self._sigma_rate = noise_per_sample(self.rate_noise, self.dt)
        self._sigma_acceleration = noise_per_sample(self.acceleration_noise, self.dt)
        self.reset()

    @property
    def draws_per_sample(self) -> int:
        """Four numbers a sample (a_x, a_y, yaw and roll rate) where a channel is noisy."""
        return 4 if self._sigma_rate or self._sigma_acceleration else 0

    def memory_after_start(self) -> list[float]:
        """The last sampled yaw and roll rates [rad/s] (the first angular accelerations are
        zero)."""
        return [0.0, 0.0]

    def sample(self, sampled, memory, signals, noise):
        """The readings at the unit's position, with bias and noise; ṙ and ṗ are the rates'
        differences over the sample."""
        yaw_rate = signals["yaw_rate"]
        roll_rate = signals["roll_rate"] if self.roll else 0.0
        yaw_acceleration = bk.where(sampled, (yaw_rate - memory[0]) / self.dt, 0.0)
        roll_acceleration = bk.where(sampled, (roll_rate - memory[1]) / self.dt, 0.0)
        x, y, z = self.offset
        gravity = GRAVITY * bk.sin(signals["roll_angle"]) if self.roll else 0.0
        ax = (signals["longitudinal_acceleration"] - yaw_acceleration * y - yaw_rate**2 * x
              + yaw_rate * roll_rate * z)
        ay = (signals["lateral_acceleration"] + yaw_acceleration * x - roll_acceleration * z
              - (yaw_rate**2 + roll_rate**2) * y + gravity)
        noise = noise if self.draws_per_sample else [0.0] * 4
        readings = [ax + self.acceleration_bias[0] + self._sigma_acceleration * noise[0],
                    ay + self.acceleration_bias[1] + self._sigma_acceleration * noise[1],
                    yaw_rate + self.yaw_rate_bias + self._sigma_rate * noise[2]]
        if self.roll:
            readings.append(roll_rate + self.roll_rate_bias + self._sigma_rate * noise[3])
        return [yaw_rate, roll_rate], readings
