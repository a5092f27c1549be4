"""Rule-based ABS in the industrial style: wheel-deceleration and slip thresholds drive the
phases of a hydraulic modulator per wheel.

Each wheel's modulator has an inlet valve (normally open) and an outlet valve (normally
closed). Three valve states give three pressure phases, applied to a
:class:`~vdc.plants.HydraulicBrake` in series with the vehicle:

- **apply** (inlet open, outlet closed): pressure builds toward the driver's pressure at the
  pump's build rate; after the first cycle it builds in steps, at ``reapply_fraction`` of it;
- **hold** (both closed): pressure kept;
- **release** (inlet closed, outlet open): pressure dumps at the dump rate.

Phase logic per wheel, with the wheel's circumferential acceleration a_w = R ω̇ and its
braking slip λ (Bosch, *Automotive Handbook*, "Antilock braking system"; Burton et al. 2004):

- release when a_w < −a_dec and λ > λ_min, or λ > λ_max;
- from release, hold once a_w > −a_dec (the wheel stops falling behind);
- hold while a_w > +a_acc (the wheel spins back up);
- otherwise apply.

Options: ``select_low_rear`` (both rear wheels get the lower rear pressure: stability first),
``yaw_moment_delay`` (GMA: on split μ the high-μ front wheel's pressure may exceed the low
one's only by a difference that grows at ``yaw_moment_rate``, so the driver has time to
counter-steer).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from controllers.slip.slip_control import ABS_MIN_SPEED, require_slip_target
from vdc import backend as bk
from vdc.conventions import WHEELS, braking_slip
from vdc.params import VehicleParams
from vdc.plants.actuators import BAR
from vdc.symbolic_law import SymbolicLaw, build_law
from vdc.validation import instance_argument, nonnegative_argument, positive_argument

__all__ = ["RuleBasedABS"]

APPLY, HOLD, RELEASE = "apply", "hold", "release"
PHASE_CODES = {APPLY: 0.0, HOLD: 1.0, RELEASE: 2.0}
"""The published ``abs_phase_<w>``: 0 apply (or ABS idle), 1 hold, 2 release."""
PHASES = tuple(PHASE_CODES)
"""Phase by code."""


@dataclass
class RuleBasedABS:
    """Threshold ABS commanding ``brake_pressure_command_<w>`` of a hydraulic modulator.

    Parameters
    ----------
    vehicle : VehicleParams
        Wheel radius.
    deceleration_threshold : float
        a_dec [m/s²] of wheel circumferential deceleration that signals the slip peak.
    acceleration_threshold : float
        a_acc [m/s²] of wheel re-acceleration during which the pressure is held.
    slip_release : float
        λ_max: release regardless of the deceleration above this slip.
    slip_minimum : float
        λ_min: no release on deceleration alone below this slip (rough road).
    reapply_fraction : float
        Pressure build rate after the first cycle, as a share of the pump's build rate.
    build_rate : float
        [Pa/s] of the modulator (as in the brake plant), used for the stepped reapply.
    select_low_rear, yaw_moment_delay : bool
    yaw_moment_rate : float
        [Pa/s] growth of the allowed front pressure difference with the yaw-moment delay.
    dt : float
        [s] sample time.
    min_speed : float
        [m/s] below which the driver's pressure passes through.
    acceleration_time_constant : float
        τ_a [s] of a first-order low-pass filter on the differenced wheel acceleration
        (0: none, for ideal wheel speeds). On a wheel-speed sensor's readings a few sample
        times: a tooth-pitch error of 0.2 % at 100 km/h differenced over 2 ms reads as
        ±25 m/s², beyond the deceleration threshold.
    wheels : tuple of str
        The wheels it controls.

    Notes
    -----
    Reads ``vx``, ``wheel_speed_<w>``, ``brake_pressure_<w>`` and the driver's
    ``brake_pressure_command_<w>`` from ``r``.

    """

    vehicle: VehicleParams = field(default_factory=VehicleParams)
    deceleration_threshold: float = 18.0
    acceleration_threshold: float = 10.0
    slip_release: float = 0.06
    slip_minimum: float = 0.01
    reapply_fraction: float = 0.6
    build_rate: float = 1500 * BAR
    select_low_rear: bool = False
    yaw_moment_delay: bool = False
    yaw_moment_rate: float = 150 * BAR
    dt: float = 0.002
    min_speed: float = ABS_MIN_SPEED
    acceleration_time_constant: float = 0.0
    wheels: tuple[str, ...] = WHEELS
    output_names: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        for name in ("deceleration_threshold", "acceleration_threshold", "build_rate",
                     "yaw_moment_rate"):
            positive_argument(name, getattr(self, name))
        require_slip_target(self.slip_release, "slip_release")
        require_slip_target(self.slip_minimum, "slip_minimum")
        positive_argument("reapply_fraction", self.reapply_fraction)
        positive_argument("dt", self.dt, "s")
        nonnegative_argument("min_speed", self.min_speed, "m/s")
        nonnegative_argument("acceleration_time_constant", self.acceleration_time_constant, "s")
        self.output_names = tuple(f"brake_pressure_command_{w}" for w in self.wheels)
        self.published_names = tuple(f"abs_phase_{w}" for w in self.wheels)
        self.reads = ("vx", *(f"wheel_speed_{w}" for w in self.wheels),
                      *(f"brake_pressure_{w}" for w in self.wheels))
        """What a sample measures."""
        self.reset()

    def reset(self) -> None:
        """All wheels in apply, no cycle yet, no memory of the last speeds."""
        self._memory = [0.0] * self.memory_size

    @property
    def memory_size(self) -> int:
        """Sampled flag, braking time, and per wheel: last speed, phase code, cycled flag,
        filtered acceleration."""
        return 2 + 4 * len(self.wheels)

    @property
    def phase(self) -> dict[str, str]:
        """The phase of each wheel after the last sample (apply, hold or release)."""
        count = len(self.wheels)
        codes = self._memory[2 + count:2 + 2 * count]
        return {w: PHASES[int(code)] for w, code in zip(self.wheels, codes, strict=True)}

    def step(self, t, y, r) -> dict[str, float]:
        """One sample: :meth:`sample` on numbers (the body the fused loop runs on symbols)."""
        self._memory, values = self.sample(self._memory, {n: y[n] for n in self.reads},
                                            {n: r.get(n, 0.0) for n in self.output_names})
        return {name: float(value) for name, value in values.items()}

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw:
        """The sample as a :class:`~vdc.symbolic_law.SymbolicLaw`: the same body as
        :meth:`step`, on symbols.

        Parameters
        ----------
        measured : tuple of str
            The signals the plant measures (read from ``y``; any other from ``r``).
        """
        return build_law(self, measured, self.reads, dict.fromkeys(self.output_names, 0.0),
                         np.zeros(self.memory_size), self.sample)

    def sample(self, memory, y, r):
        """One sample on numbers or symbols: (the next memory's entries, commands and phases).

        Memory: [sampled, braking time [s], speed_w [rad/s]..., phase_w..., cycled_w...,
        filtered wheel acceleration_w [m/s²]...]; a
        sample below ``min_speed`` or without a brake demand passes the driver's pressure
        through and puts every wheel back to apply, uncycled.

        Parameters
        ----------
        memory : sequence or casadi.SX
            The layout above (:attr:`memory_size` entries).
        y : mapping
            ``vx`` [m/s], ``wheel_speed_<w>`` [rad/s], ``brake_pressure_<w>`` [Pa].
        r : mapping
            The driver's ``brake_pressure_command_<w>`` [Pa].
        """
        count, radius, vx = len(self.wheels), self.vehicle.wheel_radius, y["vx"]
        sampled, braking_time = memory[0], memory[1]
        speeds = [y[f"wheel_speed_{w}"] for w in self.wheels]
        demand = {w: bk.maximum(r[f"brake_pressure_command_{w}"], 0.0) for w in self.wheels}
        pressure = {w: y[f"brake_pressure_{w}"] for w in self.wheels}
        largest = demand[self.wheels[0]]
        for wheel in self.wheels[1:]:
            largest = bk.maximum(largest, demand[wheel])
        idle = bk.either(vx < self.min_speed, largest <= 0.0)
        braking_time = braking_time + self.dt
        command, phases, cycles, accelerations = {}, {}, {}, []
        for i, wheel in enumerate(self.wheels):
            slip = braking_slip(speeds[i], radius, vx)
            acceleration = bk.where(sampled, (speeds[i] - memory[2 + i]) * radius / self.dt,
                                    0.0)
            if self.acceleration_time_constant:
                smoothing = 1.0 - np.exp(-self.dt / self.acceleration_time_constant)
                last = memory[2 + 3 * count + i]
                acceleration = bk.where(sampled, last + smoothing * (acceleration - last), 0.0)
            accelerations.append(acceleration)
            phase, cycled = self._next_phase(memory[2 + count + i], memory[2 + 2 * count + i],
                                             slip, acceleration)
            step = self.reapply_fraction * self.build_rate * self.dt
            reapply = bk.where(cycled, bk.minimum(demand[wheel], pressure[wheel] + step),
                               demand[wheel])
            command[wheel] = bk.where(phase == PHASE_CODES[RELEASE], 0.0, bk.where(
                phase == PHASE_CODES[HOLD], pressure[wheel], reapply))
            phases[wheel], cycles[wheel] = phase, cycled
        if self.select_low_rear and {"rl", "rr"} <= set(self.wheels):
            command["rl"] = command["rr"] = bk.minimum(command["rl"], command["rr"])
        if self.yaw_moment_delay and {"fl", "fr"} <= set(self.wheels):
            allowed = self.yaw_moment_rate * braking_time
            low = bk.minimum(pressure["fl"], pressure["fr"])
            for wheel in ("fl", "fr"):
                command[wheel] = bk.minimum(command[wheel], low + allowed)
        values = {}
        for wheel in self.wheels:
            values[f"brake_pressure_command_{wheel}"] = bk.where(idle, demand[wheel],
                                                                 command[wheel])
            phases[wheel] = bk.where(idle, PHASE_CODES[APPLY], phases[wheel])
            cycles[wheel] = bk.where(idle, 0.0, cycles[wheel])
            values[f"abs_phase_{wheel}"] = phases[wheel]
        next_memory = [1.0, bk.where(idle, 0.0, braking_time), *speeds,
                       *(phases[w] for w in self.wheels), *(cycles[w] for w in self.wheels),
                       *accelerations]
        return next_memory, values

    def _next_phase(self, phase, cycled, slip, wheel_acceleration):
        """(phase code, cycled flag) of a wheel after this sample, on numbers or symbols."""
        falling = wheel_acceleration < -self.deceleration_threshold
        release = bk.either(slip > self.slip_release, bk.both(falling, slip > self.slip_minimum))
        releasing = phase == PHASE_CODES[RELEASE]
        stays = bk.both(releasing, wheel_acceleration <= -self.deceleration_threshold)
        hold = bk.either(wheel_acceleration > self.acceleration_threshold, releasing)
        code = bk.where(bk.either(release, stays), PHASE_CODES[RELEASE],
                        bk.where(hold, PHASE_CODES[HOLD], PHASE_CODES[APPLY]))
        return code, bk.where(release, 1.0, cycled)
