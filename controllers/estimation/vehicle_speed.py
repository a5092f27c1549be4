"""Vehicle speed from the four wheel speeds and the longitudinal accelerometer.

No sensor measures v_x. Each wheel gives v_i = R ω_i + y_i r (its speed carried to the
centre of gravity with the measured yaw rate r and the wheel's lateral position y_i, so
cornering does not read as slip), and the accelerometer gives v̇_x. Per sample:

    v⁻ = v̂ + a_x,meas dt                                 (prediction)
    v̂ = v⁻ + (1 − exp(−dt / τ)) (v_ref − v⁻)              (correction)

The reference wheel and the time constant depend on what the wheels can be doing:

- braking (a_x,meas < −a_0): no braked wheel turns faster than the car, so the fastest wheel is
  the reference; it pulls the estimate up quickly (τ_fast) and down only slowly (τ_slow): under
  ABS all four wheels slip, and each ABS release lets one spin back up to the car's speed;
- driving (a_x,meas > a_0): no driven wheel turns slower, so the slowest wheel is the
  reference, pulling down fast and up slowly (TCS: the driven wheels spin);
- rolling: the mean of the wheels (τ_rolling).

With the driven wheels declared (``driven``), the reference outside braking is the mean of the
undriven wheels, which roll freely whatever the engine or a traction control does to the
driven ones (the slowest wheel may be a driven one a TCS brakes, the mean holds one that
spins); under braking it is the fastest undriven wheel. Below ``low_speed`` the wheels then
correct the estimate only slowly (τ_slow): a pulse wheel's reading is an edge or more old at a
crawl, so the accelerometer carries the estimate through a launch.

A reading that is not finite (a faulty sample, a lost message) is left out of its sample; with
no wheel usable the accelerometer alone carries the estimate, so one bad sample cannot stay
in it. The accelerometer bias is corrected through the wheels (τ_slow while they slip). Reference:
Bosch, *Automotive Handbook*, "Antilock braking system" (the reference speed from the wheel
speeds); Kiencke & Nielsen 2005 (vehicle speed estimation with an accelerometer).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from vdc.conventions import WHEELS, corner_positions, corner_signal_names
from vdc.errors import ParameterError
from vdc.params import VehicleParams
from vdc.signals import read_signals
from vdc.validation import instance_argument, positive_argument

__all__ = ["VehicleSpeedEstimator"]


@dataclass
class VehicleSpeedEstimator:
    """Publishes ``vx_estimate`` [m/s] (Controller protocol: drives no plant input).

    Parameters
    ----------
    vehicle : VehicleParams
        Wheel radius R and the wheels' lateral positions.
    fast_time_constant, slow_time_constant, rolling_time_constant : float
        τ [s] toward a wheel the estimate must follow, one that may slip, and all wheels.
    acceleration_threshold : float
        a_0 [m/s²] from which the car is braking or driving.
    wheel_signals : tuple of str
        The wheel-speed readings (fl, fr, rl, rr) [rad/s].
    driven : tuple of str
        The driven wheels (empty: not known, every wheel is a reference).
    low_speed : float
        [m/s] below which the undriven wheels correct slowly (with ``driven`` only).
    acceleration_signal, yaw_rate_signal : str
        The longitudinal acceleration [m/s²] and yaw rate [rad/s] readings (``yaw_rate_signal``
        None: no cornering correction).
    dt : float
        Sample time [s].
    output_names : tuple of str
        The plant inputs it drives (none).
    published_names : tuple of str
        The signals it publishes.

    """

    vehicle: VehicleParams = field(default_factory=VehicleParams)
    fast_time_constant: float = 0.01
    slow_time_constant: float = 1.5
    rolling_time_constant: float = 0.05
    acceleration_threshold: float = 0.5
    wheel_signals: tuple[str, ...] = corner_signal_names("wheel_speed_measured")
    driven: tuple[str, ...] = ()
    low_speed: float = 2.0
    acceleration_signal: str = "longitudinal_acceleration_measured"
    yaw_rate_signal: str | None = "yaw_rate_measured"
    dt: float = 0.002
    output_names: tuple[str, ...] = ()
    published_names: tuple[str, ...] = ("vx_estimate",)

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        for name in ("fast_time_constant", "slow_time_constant", "rolling_time_constant", "dt"):
            positive_argument(name, getattr(self, name), "s")
        positive_argument("acceleration_threshold", self.acceleration_threshold, "m/s²")
        self.wheel_signals = tuple(self.wheel_signals)
        if len(self.wheel_signals) != len(WHEELS):
            raise ParameterError(f"wheel_signals must name the {len(WHEELS)} wheels {WHEELS}; "
                                 f"got {self.wheel_signals!r}")
        self.driven = tuple(self.driven)
        unknown = [w for w in self.driven if w not in WHEELS]
        if unknown or len(self.driven) >= len(WHEELS):
            raise ParameterError(f"driven must name some of the wheels {WHEELS}, not all; got "
                                 f"{self.driven!r}")
        positive_argument("low_speed", self.low_speed, "m/s")
        self._free = np.array([w not in self.driven for w in WHEELS])
        """The wheels no engine drives."""
        self.reads = (*self.wheel_signals, self.acceleration_signal,
                      *(() if self.yaw_rate_signal is None else (self.yaw_rate_signal,)))
        self._lateral = np.array(corner_positions(self.vehicle)[1], dtype=float)
        self._gains = {name: 1.0 - math.exp(-self.dt / getattr(self, f"{name}_time_constant"))
                       for name in ("fast", "slow", "rolling")}
        self.reset()

    def reset(self) -> None:
        """No estimate yet: the first sample starts it at the mean speed of the undriven
        wheels (of all four when the driven ones are not known)."""
        self.estimate = None

    def step(self, t, y, r) -> dict[str, float]:
        signals = read_signals(self.reads, y, r)
        yaw_rate = 0.0 if self.yaw_rate_signal is None else signals[self.yaw_rate_signal]
        wheels = (self.vehicle.wheel_radius * np.array([signals[n] for n in self.wheel_signals])
                  + self._lateral * yaw_rate)
        acceleration = signals[self.acceleration_signal]
        if not math.isfinite(acceleration):  # a faulty sample: no prediction from it
            acceleration = 0.0
        valid = np.isfinite(wheels)  # a faulty wheel reading is left out of this sample
        free = wheels[self._free & valid]
        wheels = wheels[valid]
        if self.estimate is None:  # the free-rolling wheels' mean
            if free.size:
                self.estimate = float(np.mean(free))
            return {"vx_estimate": math.nan if self.estimate is None else self.estimate}
        predicted = self.estimate + acceleration * self.dt
        if not free.size or not wheels.size:  # no usable wheel now: the accelerometer alone
            self.estimate = max(predicted, 0.0)
            return {"vx_estimate": self.estimate}
        if acceleration < -self.acceleration_threshold:
            reference = float(np.max(free))
            gain = self._gains["fast" if reference > predicted else "slow"]
        elif self.driven:
            reference = float(np.mean(free))
            gain = self._gains["rolling" if predicted > self.low_speed else "slow"]
        elif acceleration > self.acceleration_threshold:
            reference = float(np.min(wheels))
            gain = self._gains["fast" if reference < predicted else "slow"]
        else:
            reference, gain = float(np.mean(wheels)), self._gains["rolling"]
        self.estimate = max(predicted + gain * (reference - predicted), 0.0)
        return {"vx_estimate": self.estimate}
