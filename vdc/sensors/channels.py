"""Steering-angle and brake-pressure sensors: a true signal read with noise and resolution.

Each reading is the true value plus white noise of standard deviation σ, rounded to the
nearest step of the sensor's resolution q: y = q ⌊(x + σ n) / q + ½⌋ (q = 0: no rounding).

Typical figures: a steering-angle sensor resolves 0.1° at the steering wheel over ±780°
(optical or magnetic, e.g. on the steering column of an ESC car), i.e. 0.1° / i_s at the road
wheels; a brake-pressure sensor (piezo-resistive, 0–250 bar) is accurate to about 1 % of its
range, here as noise of 0.5 bar and a resolution of 0.1 bar. Production ESC units measure the
master-cylinder pressure and estimate the wheels' from valve models; a sensor per wheel is
the common model-in-the-loop simplification.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from vdc import backend as bk
from vdc.conventions import WHEELS, corner_signal_names
from vdc.plants.actuators import BAR
from vdc.sensors.sampled import SampledSensor
from vdc.validation import nonnegative_argument, positive_argument

__all__ = ["BrakePressureSensor", "SteeringAngleSensor"]

DEGREE = math.pi / 180.0


def _read(value, noise: float, resolution: float, draw):
    """``value`` with white noise ``noise`` (``draw``: a standard normal number) and rounded to
    ``resolution`` (0: none), to the nearest step: q ⌊(x + σ n) / q + ½⌋."""
    noisy = value + noise * draw if noise else value
    return resolution * bk.floor(noisy / resolution + 0.5) if resolution else noisy


@dataclass
class SteeringAngleSensor(SampledSensor):
    """Reading ``steer_front_measured`` [rad] of the road-wheel steer angle.

    Parameters
    ----------
    resolution : float
        Resolution at the steering wheel [rad].
    noise : float
        Noise at the steering wheel [rad] (standard deviation).
    steering_ratio : float
        i_s [-]: steering-wheel angle per road-wheel angle.
    dt, latency : float
        Sample period and latency [s] (a whole number of samples).
    seed : int

    Notes
    -----
    Reads ``steer_front`` (the driver's schedule or a driver model's command).
    """

    resolution: float = 0.1 * DEGREE
    noise: float = 0.0
    steering_ratio: float = 16.0
    dt: float = 0.01
    latency: float = 0.0
    seed: int = 0

    def __post_init__(self) -> None:
        nonnegative_argument("resolution", self.resolution, "rad")
        nonnegative_argument("noise", self.noise, "rad")
        positive_argument("steering_ratio", self.steering_ratio)
        self._check_timing()
        self.reads = ("steer_front",)
        self.published_names = ("steer_front_measured",)
        self.reset()

    @property
    def draws_per_sample(self) -> int:
        """One number a sample where the reading is noisy."""
        return 1 if self.noise else 0

    def sample(self, sampled, memory, signals, noise):
        """The steering-wheel angle read, carried back to the road wheels."""
        handwheel = signals["steer_front"] * self.steering_ratio
        reading = _read(handwheel, self.noise, self.resolution, noise[0] if self.noise else 0)
        return [], [reading / self.steering_ratio]


@dataclass
class BrakePressureSensor(SampledSensor):
    """Readings ``brake_pressure_measured_<w>`` [Pa] of the wheel brake pressures.

    Parameters
    ----------
    noise : float
        [Pa] standard deviation.
    resolution : float
        [Pa] (0: none).
    dt, latency : float
        Sample period and latency [s] (a whole number of samples).
    seed : int
    wheels : tuple of str

    Notes
    -----
    Reads ``brake_pressure_<w>`` of a :class:`~vdc.plants.HydraulicBrake`.
    """

    noise: float = 0.5 * BAR
    resolution: float = 0.1 * BAR
    dt: float = 0.002
    latency: float = 0.0
    seed: int = 0
    wheels: tuple[str, ...] = WHEELS

    def __post_init__(self) -> None:
        nonnegative_argument("noise", self.noise, "Pa")
        nonnegative_argument("resolution", self.resolution, "Pa")
        self._check_timing()
        self.reads = corner_signal_names("brake_pressure", self.wheels)
        self.published_names = corner_signal_names("brake_pressure_measured", self.wheels)
        self.reset()

    @property
    def draws_per_sample(self) -> int:
        """One number per wheel where the readings are noisy."""
        return len(self.wheels) if self.noise else 0

    def sample(self, sampled, memory, signals, noise):
        """Each pressure read, never below zero."""
        return [], [bk.maximum(_read(signals[name], self.noise, self.resolution,
                                     noise[i] if self.noise else 0), 0.0)
                    for i, name in enumerate(self.reads)]
