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

from vdc import backend as bk
from vdc.conventions import WHEELS, corner_positions, corner_signal_names
from vdc.errors import ParameterError
from vdc.params import VehicleParams
from vdc.signals import read_signals
from vdc.symbolic_law import SymbolicLaw, build_reading_law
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
        self._memory = [0.0, 0.0]

    @property
    def estimate(self) -> float | None:
        """The last estimate [m/s] (None before the first)."""
        return self._memory[1] if self._memory[0] else None

    def step(self, t, y, r) -> dict[str, float]:
        """One sample: :meth:`_sample` on numbers (the body the fused loop runs on symbols)."""
        self._memory, values = self._sample(self._memory, read_signals(self.reads, y, r))
        return {name: float(value) for name, value in values.items()}

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw:
        """The sample as a :class:`~vdc.symbolic_law.SymbolicLaw`: the same body as
        :meth:`step`, on symbols (the readings come from ``r``: sensors publish them).

        Parameters
        ----------
        measured : tuple of str
            The plant's output names.
        """
        return build_reading_law(self, measured, np.zeros(2), self._sample)

    def _sample(self, memory, signals):
        """One sample on numbers or symbols: (the next memory [started, estimate [m/s]], the
        published estimate). A reading that is not finite counts as absent."""
        started, estimate = memory[0], memory[1]
        yaw_rate = 0.0 if self.yaw_rate_signal is None else signals[self.yaw_rate_signal]
        wheels = [self.vehicle.wheel_radius * signals[name] + lateral * yaw_rate
                  for name, lateral in zip(self.wheel_signals, self._lateral, strict=True)]
        acceleration = signals[self.acceleration_signal]
        acceleration = bk.where(_finite(acceleration), acceleration, 0.0)
        valid = [_finite(w) for w in wheels]
        free = [bk.both(ok, bool(own)) for ok, own in zip(valid, self._free, strict=True)]
        usable, free_count = _count(valid), _count(free)
        all_mean = _total(wheels, valid) / bk.maximum(usable, 1.0)
        free_mean = _total(wheels, free) / bk.maximum(free_count, 1.0)
        fastest_free = _extreme(bk.maximum, wheels, free, -math.inf)
        slowest = _extreme(bk.minimum, wheels, valid, math.inf)
        predicted = estimate + acceleration * self.dt
        gains = self._gains
        if self.driven:
            reference = free_mean
            gain = bk.where(predicted > self.low_speed, gains["rolling"], gains["slow"])
        else:
            driving = acceleration > self.acceleration_threshold
            reference = bk.where(driving, slowest, all_mean)
            gain = bk.where(driving, bk.where(slowest < predicted, gains["fast"], gains["slow"]),
                            gains["rolling"])
        braking = acceleration < -self.acceleration_threshold
        reference = bk.where(braking, fastest_free, reference)
        gain = bk.where(braking, bk.where(fastest_free > predicted, gains["fast"],
                                          gains["slow"]), gain)
        corrected = bk.where(free_count > 0.0,
                             bk.maximum(predicted + gain * (reference - predicted), 0.0),
                             bk.maximum(predicted, 0.0))  # no usable wheel: the accelerometer
        started_next = bk.where(started, 1.0, bk.where(free_count > 0.0, 1.0, 0.0))
        estimate_next = bk.where(started, corrected, free_mean)
        published = bk.where(started_next, estimate_next, math.nan)
        return [started_next, estimate_next], {"vx_estimate": published}


def _finite(value):
    """Whether ``value`` is finite (a number or a symbol: NaN compares false)."""
    return bk.abs_(value) < math.inf


def _count(flags) -> object:
    """How many of ``flags`` hold."""
    total = 0.0
    for flag in flags:
        total = total + bk.where(flag, 1.0, 0.0)
    return total


def _total(values, flags):
    """The sum of the ``values`` whose flag holds (the others may be NaN)."""
    total = 0.0
    for value, flag in zip(values, flags, strict=True):
        total = total + bk.where(flag, value, 0.0)
    return total


def _extreme(pick, values, flags, empty: float):
    """``pick`` (the maximum or the minimum) of the ``values`` whose flag holds; ``empty``
    where none does."""
    best = empty
    for value, flag in zip(values, flags, strict=True):
        best = pick(best, bk.where(flag, value, empty))
    return best
