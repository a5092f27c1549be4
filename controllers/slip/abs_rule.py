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

from controllers.slip.slip_control import ABS_MIN_SPEED, require_slip_target
from vdc.conventions import WHEELS, braking_slip
from vdc.params import VehicleParams
from vdc.plants.actuators import BAR
from vdc.validation import instance_argument, nonnegative_argument, positive_argument

__all__ = ["RuleBasedABS"]

APPLY, HOLD, RELEASE = "apply", "hold", "release"
PHASE_CODES = {APPLY: 0.0, HOLD: 1.0, RELEASE: 2.0}
"""The published ``abs_phase_<w>``: 0 apply (or ABS idle), 1 hold, 2 release."""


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
        self.output_names = tuple(f"brake_pressure_command_{w}" for w in self.wheels)
        self.published_names = tuple(f"abs_phase_{w}" for w in self.wheels)
        self.reset()

    def reset(self) -> None:
        """All wheels in apply, no cycle yet, no memory of the last speeds."""
        self.phase = dict.fromkeys(self.wheels, APPLY)
        self._cycled = dict.fromkeys(self.wheels, False)
        self._previous_speed: dict[str, float] | None = None
        self._braking_time = 0.0

    def _next_phase(self, wheel: str, slip: float, wheel_acceleration: float) -> str:
        phase = self.phase[wheel]
        if slip > self.slip_release or (wheel_acceleration < -self.deceleration_threshold
                                        and slip > self.slip_minimum):
            self._cycled[wheel] = True
            return RELEASE
        if phase == RELEASE and wheel_acceleration <= -self.deceleration_threshold:
            return RELEASE
        if wheel_acceleration > self.acceleration_threshold or phase == RELEASE:
            return HOLD
        return APPLY

    def step(self, t, y, r) -> dict[str, float]:
        radius, vx = self.vehicle.wheel_radius, y["vx"]
        speeds = {w: y[f"wheel_speed_{w}"] for w in self.wheels}
        previous, self._previous_speed = self._previous_speed, speeds
        demand = {w: max(r.get(f"brake_pressure_command_{w}", 0.0), 0.0) for w in self.wheels}
        pressure = {w: y[f"brake_pressure_{w}"] for w in self.wheels}
        if vx < self.min_speed or max(demand.values()) <= 0.0:
            self.reset()
            self._previous_speed = speeds
            return self._commands(demand)
        self._braking_time += self.dt
        command = {}
        for wheel in self.wheels:
            slip = float(braking_slip(speeds[wheel], radius, vx))
            acceleration = 0.0 if previous is None else (
                (speeds[wheel] - previous[wheel]) * radius / self.dt)
            self.phase[wheel] = self._next_phase(wheel, slip, acceleration)
            if self.phase[wheel] == RELEASE:
                command[wheel] = 0.0
            elif self.phase[wheel] == HOLD:
                command[wheel] = pressure[wheel]
            elif self._cycled[wheel]:  # stepped reapply
                step = self.reapply_fraction * self.build_rate * self.dt
                command[wheel] = min(demand[wheel], pressure[wheel] + step)
            else:
                command[wheel] = demand[wheel]
        if self.select_low_rear and {"rl", "rr"} <= set(self.wheels):
            low = min(command["rl"], command["rr"])
            command["rl"] = command["rr"] = low
        if self.yaw_moment_delay and {"fl", "fr"} <= set(self.wheels):
            allowed = self.yaw_moment_rate * self._braking_time
            low = min(pressure["fl"], pressure["fr"])
            for wheel in ("fl", "fr"):
                command[wheel] = min(command[wheel], low + allowed)
        return self._commands(command)

    def _commands(self, pressure: dict[str, float]) -> dict[str, float]:
        """The pressure commands [Pa] and the published phase of each wheel."""
        return {**{f"brake_pressure_command_{w}": pressure[w] for w in self.wheels},
                **{f"abs_phase_{w}": PHASE_CODES[self.phase[w]] for w in self.wheels}}
