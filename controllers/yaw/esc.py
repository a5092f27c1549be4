"""Electronic stability control: yaw-moment request, brake allocation, hydraulic brake commands.

Per sample (``dt``):

1. the bounded yaw-rate reference r_d from the driver's steer and the speed
   (:class:`controllers.yaw.esc_reference.YawRateReference`), side-slip limit β_max;
2. activation with dead band, minimum speed and exit hysteresis
   (:class:`controllers.yaw.esc_reference.ActivationLogic`);
3. while active, the upper level's yaw moment M_z (LQR, MPC or sliding mode,
   :mod:`controllers.yaw.yaw_moment`), zero otherwise; each intervention starts the law afresh
   (``start()``: integral and rate memories to zero);
4. the lower level's brake torques (single-wheel rule or QP allocation,
   :mod:`controllers.yaw.brake_allocation`), added to the driver's brake demand and sent as
   ``brake_pressure_command_<w>`` = T_w / k_p to :class:`vdc.plants.HydraulicBrake`.

The plant is ``series(HydraulicBrake(), PlanarVehicle(...))``. ESC reads (``reads``) ``vx``,
``vy``, ``yaw_rate``, ``side_slip``, the wheel loads (and the lateral forces for the QP
allocation), and the driver's ``steer_front`` from the manoeuvre schedule. By default these are
the plant's true signals; :class:`vdc.simulation.measured.Measured` closes ESC on sensors and
estimators
instead (:mod:`controllers.estimation`), and ``friction_signal`` names a friction estimate
that sets μ of the reference bound and of the wheel limits each sample.

References
----------
van Zanten 2000 (SAE 2000-01-1633); Rajamani 2012, ch. 8; lecture note #2, slide 136.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from controllers.slip.friction_estimation import FRICTION_RANGE
from controllers.yaw.brake_allocation import QPAllocation, SingleWheelAllocation
from controllers.yaw.esc_reference import (
    YAW_RATE_BOUND_FACTOR,
    ActivationLogic,
    YawRateReference,
)
from controllers.yaw.interfaces import BrakeAllocation, YawMomentLaw
from controllers.yaw.yaw_moment import (
    DEFAULT_MOMENT_WEIGHT,
    DEFAULT_TRACKING_WEIGHTS,
    LQRYawMoment,
    SlidingModeYawMoment,
    TrackingLawSettings,
)
from controllers.yaw.yaw_moment_mpc import MPCYawMoment
from vdc import backend as bk
from vdc.conventions import WHEELS
from vdc.cornering import understeer_gradient
from vdc.errors import ConfigError
from vdc.params import VehicleParams
from vdc.plants import HydraulicBrake
from vdc.signals import read_signals
from vdc.symbolic_law import SymbolicLaw, build_law
from vdc.validation import choice_argument, instance_argument, positive_argument

__all__ = ["ALLOCATIONS", "ESC", "UPPER_LEVELS"]

UPPER_LEVELS: dict[str, type] = {
    "lqr": LQRYawMoment, "mpc": MPCYawMoment, "sliding_mode": SlidingModeYawMoment}
"""Yaw-moment laws by name, each built as ``law(vehicle, dt)``."""
PUBLISHED = ("yaw_rate_reference", "side_slip_limit", "esc_active", "yaw_moment_command")
"""The signals ESC publishes (logged in the run beside the plant's)."""
ALLOCATIONS: dict[str, type] = {"single_wheel": SingleWheelAllocation, "qp": QPAllocation}
"""Brake allocations by name, each built as ``allocation(vehicle, max_torque, assumed_mu)``."""


@dataclass
class ESC:
    """Yaw stability control by differential braking (Controller protocol).

    Parameters
    ----------
    vehicle : VehicleParams
    upper : {"lqr", "mpc", "sliding_mode"} or a YawMomentLaw
        The yaw-moment law, by name (:data:`UPPER_LEVELS`) or any object of the
        :class:`~controllers.yaw.interfaces.YawMomentLaw` protocol.
    allocation : {"single_wheel", "qp"} or a BrakeAllocation
        The brake allocation, by name (:data:`ALLOCATIONS`) or any object of the
        :class:`~controllers.yaw.interfaces.BrakeAllocation` protocol.
    brake : HydraulicBrake
        The actuator model: its ``torque_gain`` converts torque to pressure command.
    assumed_mu : float
        The friction coefficient ESC assumes for its reference bound and the wheel limits; not
        the road's, which ESC does not know. With ``friction_signal``, μ before the first
        estimate.
    friction_signal : str, optional
        A friction estimate to read each sample (``mu_estimate`` of
        :class:`controllers.estimation.road_friction.RoadFrictionEstimator`): it sets μ of
        the reference bound and of the allocation's wheel limits (clipped to 0.05–1.3).
    reference_bound_factor : float
        k of the yaw-rate reference bound k μ g / v_x (0.85, lecture slide 108).
    dt : float
        Sample time [s].
    activation : ActivationLogic
    max_torque : float
        Brake torque limit per wheel [N m] for the allocation.
    state_weights : mapping
        Overrides of the LQR / MPC law's Q by state name (``vy``,
        ``yaw_rate_error_integral``, ... : :func:`controllers.yaw.yaw_moment.tracking_weights`)
        when ``upper`` is named; the others keep their defaults. What a tuning varies.
    moment_weight : float
        R on M_z [1/(N m)²] of a named LQR / MPC law (default theirs,
        :data:`controllers.yaw.yaw_moment.DEFAULT_MOMENT_WEIGHT`).
    """

    vehicle: VehicleParams = field(default_factory=VehicleParams)
    upper: object = "lqr"
    allocation: object = "single_wheel"
    brake: HydraulicBrake = field(default_factory=HydraulicBrake)
    assumed_mu: float = 1.0
    friction_signal: str | None = None
    reference_bound_factor: float = YAW_RATE_BOUND_FACTOR
    dt: float = 0.01
    activation: ActivationLogic = field(default_factory=ActivationLogic)
    max_torque: float = 3000.0
    state_weights: Mapping[str, float] = field(default_factory=dict)
    moment_weight: float = DEFAULT_MOMENT_WEIGHT
    output_names: tuple[str, ...] = field(init=False)
    published_names = PUBLISHED
    """What ESC publishes each sample: its reference r_d [rad/s], the side-slip bound β_max
    [rad], its activation (1 while it intervenes) and the yaw moment it requests [N m]."""

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        instance_argument("brake", self.brake, HydraulicBrake)
        instance_argument("activation", self.activation, ActivationLogic)
        if tuple(self.brake.wheels) != WHEELS:
            raise ConfigError(f"ESC brakes the four wheels {WHEELS}; the brake actuator has "
                              f"{tuple(self.brake.wheels)}")
        positive_argument("dt", self.dt, "s")
        positive_argument("assumed_mu", self.assumed_mu)
        self.reference = YawRateReference(self.vehicle, self.assumed_mu,
                                          bound_factor=self.reference_bound_factor, dt=self.dt)
        self.law = self._upper_level(self.upper)
        self.allocator = self._allocation(self.allocation)
        if self.friction_signal is not None and not hasattr(self.allocator, "set_friction"):
            raise ConfigError(f"friction_signal needs an allocation with set_friction(mu); "
                              f"{type(self.allocator).__name__} has none")
        self.output_names = tuple(f"brake_pressure_command_{w}" for w in self.brake.wheels)
        lateral = () if isinstance(self.allocator, SingleWheelAllocation) else WHEELS
        self.reads = ("vx", "vy", "yaw_rate", "side_slip",
                      *(f"normal_load_{w}" for w in WHEELS),
                      *(f"tire_force_y_{w}" for w in lateral),
                      *(() if self.friction_signal is None else (self.friction_signal,)))
        """What a sample measures."""
        self.demands = ("steer_front",)
        """What a sample reads of the driver (from ``r``)."""
        self.reset()

    def _upper_level(self, upper) -> YawMomentLaw:
        positive_argument("moment_weight", self.moment_weight, "1/(N m)²")
        weighted = bool(self.state_weights) or self.moment_weight != DEFAULT_MOMENT_WEIGHT
        if isinstance(upper, str):
            law = UPPER_LEVELS[choice_argument("upper", upper, UPPER_LEVELS)]
            if not weighted:
                return law(self.vehicle, self.dt)
            if not issubclass(law, TrackingLawSettings):
                raise ConfigError(f"state_weights and moment_weight set the LQR and MPC laws; "
                                  f"upper {upper!r} has none")
            return law(self.vehicle, self.dt,
                       state_weights={**DEFAULT_TRACKING_WEIGHTS, **self.state_weights},
                       moment_weight=self.moment_weight)
        if weighted:
            raise ConfigError("state_weights and moment_weight set a law named by upper; give "
                              "the weights to the law object itself")
        if not isinstance(upper, YawMomentLaw):
            raise ConfigError(f"upper must be one of {tuple(UPPER_LEVELS)} or have reset(), "
                              f"start() and moment(signals); got {type(upper).__name__}")
        return upper

    def _allocation(self, allocation) -> BrakeAllocation:
        if isinstance(allocation, str):
            cls = ALLOCATIONS[choice_argument("allocation", allocation, ALLOCATIONS)]
            return cls(self.vehicle, self.max_torque, self.assumed_mu)
        if not isinstance(allocation, BrakeAllocation):
            raise ConfigError(f"allocation must be one of {tuple(ALLOCATIONS)} or have reset() "
                              f"and torques(yaw_moment, signals); got {type(allocation).__name__}")
        return allocation

    def reset(self) -> None:
        """Reference, activation, upper and lower level to rest (μ back to ``assumed_mu``)."""
        self._use_friction(self.assumed_mu)
        self.reference.reset()
        self.activation.reset()
        self.law.reset()
        self.allocator.reset()
        self.yaw_moment = 0.0

    def step(self, t, y, r) -> dict[str, float]:
        """One sample: the driver's brake pressure commands plus ESC's own, per wheel [Pa], and
        the published signals."""
        steer = float(r.get("steer_front", y.get("steer_front", 0.0)))
        if self.friction_signal is not None:
            mu = read_signals((self.friction_signal,), y, r)[self.friction_signal]
            self._use_friction(float(np.clip(mu, *FRICTION_RANGE)))
        reference = self.reference.update(y["vx"], steer)
        signals = {
            "vx": y["vx"], "vy": y["vy"], "yaw_rate": y["yaw_rate"],
            "side_slip": y["side_slip"], "steer_front": steer,
            "yaw_rate_reference": reference, "yaw_rate_error": y["yaw_rate"] - reference,
        }
        was_active = self.activation.active
        if self.activation.update(signals, self.reference.side_slip_limit, self.dt):
            if not was_active:
                self.law.start()
            self.yaw_moment = self.law.moment(signals)
        else:
            self.yaw_moment = 0.0
        torques = (self.allocator.torques(self.yaw_moment, {**y, **signals})
                   if self.yaw_moment else dict.fromkeys(WHEELS, 0.0))
        gain = self.brake.torque_gain
        commands = {
            name: float(r.get(name, 0.0)) + torques[wheel] / gain
            for name, wheel in zip(self.output_names, self.brake.wheels, strict=True)
        }
        return {**commands, "yaw_rate_reference": reference,
                "side_slip_limit": self.reference.side_slip_limit,
                "esc_active": float(self.activation.active),
                "yaw_moment_command": self.yaw_moment}

    def _use_friction(self, mu: float) -> None:
        """μ of the reference bound and of the wheel limits."""
        self.reference.mu = mu
        if hasattr(self.allocator, "set_friction"):
            self.allocator.set_friction(mu)

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw | None:
        """The sample as a :class:`~vdc.symbolic_law.SymbolicLaw`, where its upper level
        offers ``symbolic_moment`` (LQR, sliding mode), its allocation ``symbolic_torques`` (single
        wheel), the vehicle understeers and the plant does not measure the steer (which
        :meth:`step` would read where no schedule gives it); else ``None`` (the numeric loop).
        A friction estimate (``friction_signal``) sets the reference's bound, the side-slip
        limit and the wheel limits at each sample, as in :meth:`step`.

        Memory: [r_d [rad/s], active, calm time [s], the upper level's memory...]. The driver's
        ``steer_front`` comes from ``r`` (0 where no schedule gives it).

        Parameters
        ----------
        measured : tuple of str
            The signals the plant measures (read from ``y``; any other from ``r``).
        """
        law, allocator = self.law, self.allocator
        if not (hasattr(law, "symbolic_moment") and hasattr(allocator, "symbolic_torques")
                and understeer_gradient(self.vehicle) >= 0 and "steer_front" not in measured):
            return None
        start = np.asarray(law.symbolic_memory, dtype=float)
        friction = self.friction_signal
        reads = [n for n in self.reads if n != friction or n in measured]
        given = {"steer_front": 0.0, **dict.fromkeys(self.output_names, 0.0),
                 **({friction: None} if friction is not None and friction not in reads else {})}

        def body(memory, y, r):
            steer = r["steer_front"]
            if friction is None:
                mu = self.assumed_mu
            else:  # the estimate, as step() clips it
                mu = bk.clip({**r, **y}[friction], *FRICTION_RANGE)
            limit = self.reference.side_slip_limit_at(mu)
            reference = self.reference.advance(
                memory[0], y["vx"], self.reference.symbolic_target(y["vx"], steer), mu)
            signals = {"vx": y["vx"], "vy": y["vy"], "yaw_rate": y["yaw_rate"],
                       "side_slip": y["side_slip"], "steer_front": steer,
                       "yaw_rate_reference": reference,
                       "yaw_rate_error": y["yaw_rate"] - reference}
            was_active = memory[1]
            active, calm_for = self.activation.next_state(was_active, memory[2], signals, limit,
                                                          self.dt)
            law_memory = [bk.where(was_active, memory[3 + i], start[i])
                          for i in range(start.size)]  # start() at each new intervention
            moved, moment = law.symbolic_moment(ca.vertcat(*law_memory, ca.SX(0, 1)), signals)
            moment = bk.where(active, moment, 0.0)
            law_memory = [bk.where(active, moved[i], memory[3 + i]) for i in range(start.size)]
            torques = allocator.symbolic_torques(moment, {**y, **signals}, mu)
            values = {name: r[name] + torques[wheel] / self.brake.torque_gain
                      for name, wheel in zip(self.output_names, self.brake.wheels, strict=True)}
            values.update({"yaw_rate_reference": reference, "side_slip_limit": limit,
                           "esc_active": active, "yaw_moment_command": moment})
            return [reference, active, calm_for, *law_memory], values

        return build_law(self, measured, reads, given, np.concatenate([np.zeros(3), start]),
                         body)
