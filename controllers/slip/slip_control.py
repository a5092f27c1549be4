"""Continuous wheel-slip controllers for braking: PI with anti-windup and sliding mode.

Both regulate the braking slip λ = (v_x − ω R) / max(v_x, v_min) of each wheel to a target by
commanding its brake torque, never more than the driver asks for (the driver's demand is the
schedule value the controller overrides, read from ``r``). Below ``min_speed`` they hand the
wheel back to the driver: ABS ends near standstill, where the wheels may lock.

Wheel dynamics while braking: I ω̇ = R F(λ) − T_b (F the tyre's braking force), so

    λ̇ = (−R ω̇ + (1 − λ) v̇) / v.

- :class:`SlipPI`: T_b = (I v / R)(k_p e + k_i ∫e dt), e = λ* − λ; the factor I v / R makes the
  loop gain independent of speed. Anti-windup by conditional integration at the limits.
- :class:`SlipSlidingMode`: with s = λ − λ*, asks for λ̇ = −k sat(s / Φ) and finds the torque
  from the wheel equation with the measured wheel acceleration (an estimate of R F):
  T_b ← T_b + I (ω̇ − ω̇*), ω̇* = ((1 − λ) v̇ + k v sat(s / Φ)) / R.

References
----------
Lecture slides 21–28; Savaresi & Tanelli, *Active Braking Control Systems Design for
Vehicles*, Springer 2010, ch. 3–5; Rajamani 2012 sec. 6.3; Slotine & Li 1991 ch. 7.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from controllers.slip.friction_estimation import PeakSlipTable
from vdc import backend as bk
from vdc.conventions import WHEELS, braking_slip, corner_signal_names
from vdc.errors import ConfigError, ParameterError
from vdc.params import VehicleParams
from vdc.signals import read_signals
from vdc.symbolic_law import SymbolicLaw, build_law
from vdc.validation import instance_argument, nonnegative_argument, positive_argument

__all__ = ["ABS_MIN_SPEED", "SlipPI", "SlipSlidingMode", "SlipTarget", "require_slip_target"]

ABS_MIN_SPEED = 12 / 3.6
"""[m/s] Below this speed the slip controllers hand the brakes back to the driver."""


def require_slip_target(value: float, name: str = "target") -> float:
    """A braking-slip target must lie in (0, 1).

    Parameters
    ----------
    value : float
        The target.
    name : str
        Its name, for the message.
    """
    number = float(value)
    if not (0.0 < number < 1.0) or math.isnan(number):
        raise ParameterError(f"{name} must be a braking slip in (0, 1); got {value!r}")
    return number


@dataclass(frozen=True)
class SlipTarget:
    """A constant braking-slip target λ*: ``SlipTarget(0.1)`` or ``SlipTarget.from_tire(tire,
    Fz, mu)`` (the tyre's peak slip). With friction estimators a controller follows the peak slip
    at each wheel's estimate instead (:meth:`_SlipControllerBase.wheel_target`).

    Parameters
    ----------
    value : float
        λ* in (0, 1).
    """

    value: float

    def __post_init__(self) -> None:
        require_slip_target(self.value)

    @classmethod
    def from_tire(cls, tire, normal_load: float, mu: float = 1.0) -> SlipTarget:
        """The tyre's peak braking slip at this load and friction
        (:func:`vdc.tires.peak_slip.peak_slip`).

        Parameters
        ----------
        tire : TireModel or str
            The tyre (or its catalogue name).
        normal_load : float
            F_z [N].
        mu : float
            Road friction [-].
        """
        from vdc.tires.peak_slip import peak_slip

        return cls(peak_slip(tire, normal_load, mu).braking_slip)

    def __call__(self) -> float:
        return self.value


@dataclass
class _SlipControllerBase:
    """Shared settings, sampling, hand-over and slip computation of the continuous slip
    controllers (:class:`SlipPI`, :class:`SlipSlidingMode`; their parameters are written there).
    """

    vehicle: VehicleParams = field(default_factory=VehicleParams)
    target: SlipTarget | float = 0.1
    wheels: tuple[str, ...] = ("fl", "fr", "rl", "rr")
    dt: float = 0.002
    min_speed: float = ABS_MIN_SPEED
    estimators: dict | None = field(default=None, kw_only=True)
    """Wheel → FrictionEstimator: follow each wheel's peak slip instead of a fixed target."""
    friction_signal: str | None = field(default=None, kw_only=True)
    """Read each wheel's friction estimate ``<friction_signal>_<w>`` (``mu_estimate_<w>`` of
    a RoadFrictionEstimator) and follow the ``tire``'s peak slip at it."""
    tire: object | None = field(default=None, kw_only=True)
    """The tyre whose peak slip the ``friction_signal`` targets follow."""
    output_names: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        if not isinstance(self.target, SlipTarget):
            self.target = SlipTarget(self.target)
        positive_argument("dt", self.dt, "s")
        nonnegative_argument("min_speed", self.min_speed, "m/s")
        self._speed_names = corner_signal_names("wheel_speed", self.wheels)
        self.output_names = corner_signal_names("brake_torque", self.wheels)
        self.published_names = corner_signal_names("braking_slip_reference", self.wheels)
        self._friction_names = self._friction_targets()
        self.reads = ("vx", *self._speed_names, *self._friction_names)
        """What a sample measures."""
        self.reset()

    def _friction_targets(self) -> tuple[str, ...]:
        """The friction estimates read (none without ``friction_signal``), and each wheel's
        peak-slip table at its static load."""
        if self.friction_signal is None:
            return ()
        if self.estimators:
            raise ConfigError("give friction estimators or a friction_signal, not both")
        if self.tire is None or not set(self.wheels) <= set(WHEELS):
            raise ConfigError(f"friction_signal needs the tyre (tire=) and the wheels {WHEELS}; "
                              f"got tire={self.tire!r}, wheels={self.wheels!r}")
        loads = {"f": self.vehicle.static_load_front / 2, "r": self.vehicle.static_load_rear / 2}
        self._peaks = {w: PeakSlipTable(self.tire, loads[w[0]]) for w in self.wheels}
        return corner_signal_names(self.friction_signal, self.wheels)

    def reset(self) -> None:
        self._state = dict.fromkeys(self.wheels, 0.0)
        self._last_torque = dict.fromkeys(self.wheels, 0.0)
        self._previous: dict | None = None
        for estimator in (self.estimators or {}).values():
            estimator.reset()

    def wheel_target(self, wheel: str, slip: float, wheel_acceleration: float) -> float:
        """λ* of a wheel: fixed, or the peak slip at the wheel's friction estimate (its own,
        or the one read from ``friction_signal``)."""
        if self._friction_names:
            return self._peaks[wheel](self._friction[wheel])
        estimator = (self.estimators or {}).get(wheel)
        if estimator is None:
            return self.target()
        force = (self._last_torque[wheel] + self.vehicle.wheel_inertia * wheel_acceleration) / (
            self.vehicle.wheel_radius)
        mu = estimator.update(slip, max(force, 0.0), self.dt)
        return estimator.peak(mu)

    def slips(self, y) -> dict[str, float]:
        """Braking slip of each wheel from its speed and the vehicle speed."""
        vx, radius = y["vx"], self.vehicle.wheel_radius
        return {w: float(braking_slip(y[s], radius, vx))
                for w, s in zip(self.wheels, self._speed_names, strict=True)}

    def step(self, t, y, r) -> dict[str, float]:
        vx = y["vx"]
        slips = self.slips(y)
        if self._friction_names:
            read = read_signals(self._friction_names, y, r)
            self._friction = {w: read[n] for w, n in zip(self.wheels, self._friction_names,
                                                         strict=True)}
        demand = {w: max(r.get(n, 0.0), 0.0) for w, n in zip(self.wheels, self.output_names,
                                                             strict=True)}
        previous, self._previous = self._previous, {"vx": vx, **{s: y[s] for s in
                                                                 self._speed_names}}
        command = {}
        for wheel, name, speed_name, published in zip(
                self.wheels, self.output_names, self._speed_names, self.published_names,
                strict=True):
            if vx < self.min_speed or demand[wheel] <= 0.0:
                self._state[wheel] = self._last_torque[wheel] = demand[wheel]
                command[name] = demand[wheel]
                command[published] = self.target()
                continue
            wheel_acceleration = 0.0 if previous is None else (y[speed_name] - previous[
                speed_name]) / self.dt
            acceleration = 0.0 if previous is None else (vx - previous["vx"]) / self.dt
            target = self.wheel_target(wheel, slips[wheel], wheel_acceleration)
            command[published] = target
            torque, state = self.wheel_law(self._state[wheel], slips[wheel], target, vx,
                                           wheel_acceleration, acceleration, demand[wheel])
            self._state[wheel] = float(state)
            self._last_torque[wheel] = command[name] = float(torque)
        return command

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw | None:
        """The sample as a :class:`~vdc.symbolic_law.SymbolicLaw` (``None`` with friction
        estimators or a friction signal, which run in Python). Memory: whether a sample was
        taken, the last v_x and wheel speeds, each wheel's controller state."""
        if self.estimators or self._friction_names:
            return None
        count, target = len(self.wheels), self.target()

        def body(memory, y, r):
            sampled, vx = memory[0], y["vx"]
            previous_speeds, states = memory[2:2 + count], memory[2 + count:]
            acceleration = bk.where(sampled, (vx - memory[1]) / self.dt, 0.0)
            values, next_states = {}, []
            for i, (name, speed, published) in enumerate(zip(
                    self.output_names, self._speed_names, self.published_names, strict=True)):
                demand = bk.maximum(r[name], 0.0)
                slip = braking_slip(y[speed], self.vehicle.wheel_radius, vx)
                wheel_acceleration = bk.where(sampled, (y[speed] - previous_speeds[i]) / self.dt,
                                              0.0)
                torque, state = self.wheel_law(states[i], slip, target, vx, wheel_acceleration,
                                               acceleration, demand)
                driver = bk.either(vx < self.min_speed, demand <= 0.0)
                values[name] = bk.where(driver, demand, torque)
                values[published] = target
                next_states.append(bk.where(driver, demand, state))
            speeds = [y[s] for s in self._speed_names]
            return [1.0, vx, *speeds, *next_states], values

        return build_law(self, measured, ("vx", *self._speed_names),
                         dict.fromkeys(self.output_names, 0.0), np.zeros(2 + 2 * count), body)


@dataclass
class SlipPI(_SlipControllerBase):
    """PI slip control per wheel with speed-scaled gains and anti-windup.

    Parameters
    ----------
    vehicle : VehicleParams
        Wheel radius R and inertia I.
    target : SlipTarget or float
        Braking-slip target λ* in (0, 1).
    wheels : tuple of str
        ``("fl", "fr", "rl", "rr")``, or ``("",)`` for the single-wheel bench.
    dt : float
        Sample time [s].
    min_speed : float
        [m/s] below which the driver's torque passes through.
    estimators : dict wheel → FrictionEstimator, optional
        When given, a wheel's target is the tyre's peak slip at its friction estimate
        (:mod:`controllers.slip.friction_estimation`) instead of ``target``.
    friction_signal : str, optional
        Or: read each wheel's estimate ``<friction_signal>_<w>`` (``"mu_estimate"``: a
        RoadFrictionEstimator's on sensors) and target ``tire``'s peak slip at it.
    kp, ki : float
        Gains [1/s] and [1/s²] on the slip error, scaled by I v / R into torque.

    Notes
    -----
    Reads ``vx``, ``wheel_speed_<w>``; drives ``brake_torque_<w>``; reads the driver's
    ``brake_torque_<w>`` demand from ``r``.
    """

    kp: float = field(default=60.0, kw_only=True)
    ki: float = field(default=4000.0, kw_only=True)

    def __post_init__(self) -> None:
        nonnegative_argument("kp", self.kp)
        nonnegative_argument("ki", self.ki)
        super().__post_init__()

    def wheel_law(self, state, slip, target, vx, wheel_acceleration, acceleration, demand):
        """(brake torque [N m], next integral [N m]) of one wheel, on numbers or symbols.

        Parameters
        ----------
        state : float or casadi.SX
            The wheel's integral [N m].
        slip : float or casadi.SX
            Its braking slip λ [-].
        target : float or casadi.SX
            Its slip target λ* [-].
        vx : float or casadi.SX
            Speed [m/s].
        wheel_acceleration : float or casadi.SX
            Its circumferential acceleration ω̇ R [m/s²].
        acceleration : float or casadi.SX
            The car's longitudinal acceleration [m/s²].
        demand : float or casadi.SX
            The driver's brake torque [N m].
        """
        scale = self.vehicle.wheel_inertia * vx / self.vehicle.wheel_radius
        error = target - slip
        integral = state + scale * self.ki * error * self.dt
        torque = integral + scale * self.kp * error
        inside = bk.both(torque >= 0.0, torque <= demand)
        # conditional integration: no wind-up at the limits
        return bk.clip(torque, 0.0, demand), bk.where(inside, integral,
                                                      bk.clip(integral, 0.0, demand))


@dataclass
class SlipSlidingMode(_SlipControllerBase):
    """Sliding-mode slip control per wheel with a boundary layer.

    Parameters
    ----------
    vehicle, target, wheels, dt, min_speed, estimators, friction_signal, tire
        As :class:`SlipPI`.
    gain : float
        k [1/s] of the reaching law λ̇ = −k sat(s/Φ).
    boundary_layer : float
        Φ [-], the slip error over which the switching is smoothed.
    """

    gain: float = field(default=20.0, kw_only=True)
    boundary_layer: float = field(default=0.05, kw_only=True)

    def __post_init__(self) -> None:
        positive_argument("gain", self.gain, "1/s")
        positive_argument("boundary_layer", self.boundary_layer)
        super().__post_init__()

    def wheel_law(self, state, slip, target, vx, wheel_acceleration, acceleration, demand):
        """(brake torque [N m], the same as the next state) of one wheel, numbers or symbols.

        Parameters
        ----------
        state : float or casadi.SX
            The wheel's last torque [N m].
        slip : float or casadi.SX
            Its braking slip λ [-].
        target : float or casadi.SX
            Its slip target λ* [-].
        vx : float or casadi.SX
            Speed [m/s].
        wheel_acceleration : float or casadi.SX
            Its circumferential acceleration ω̇ R [m/s²].
        acceleration : float or casadi.SX
            The car's longitudinal acceleration [m/s²].
        demand : float or casadi.SX
            The driver's brake torque [N m].
        """
        v = self.vehicle
        surface = slip - target
        switching = bk.clip(surface / self.boundary_layer, -1.0, 1.0)
        desired = ((1 - slip) * acceleration + self.gain * vx * switching) / v.wheel_radius
        torque = bk.clip(state + v.wheel_inertia * (wheel_acceleration - desired), 0.0, demand)
        return torque, torque
