"""Electronic stability control: yaw-moment request, brake allocation, hydraulic brake commands.

Per sample (``dt``):

1. the bounded yaw-rate reference r_d from the driver's steer and the speed
   (:class:`controllers.esc_reference.YawRateReference`), side-slip limit β_max;
2. activation with dead band, minimum speed and exit hysteresis
   (:class:`controllers.esc_reference.ActivationLogic`);
3. while active, the upper level's yaw moment M_z (LQR, MPC or sliding mode,
   :mod:`controllers.yaw_moment`), zero otherwise; each intervention starts the law afresh
   (``start()``: integral and rate memories to zero);
4. the lower level's brake torques (single-wheel rule or QP allocation,
   :mod:`controllers.brake_allocation`), added to the driver's brake demand and sent as
   ``brake_pressure_command_<w>`` = T_w / k_p to :class:`vdc.plants.HydraulicBrake`.

The plant is ``series(HydraulicBrake(), PlanarVehicle(...))``. ESC reads ``vx``, ``vy``,
``yaw_rate``, ``side_slip``, the wheel loads and lateral forces (a production ESC estimates
β, F_z and F_y from its sensors; here they are taken as measured), and the driver's
``steer_front`` from the manoeuvre schedule.

References
----------
van Zanten 2000 (SAE 2000-01-1633); Rajamani 2012, ch. 8; lecture note #2, slide 136.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from controllers.brake_allocation import ALLOCATIONS, QPAllocation, SingleWheelAllocation
from controllers.esc_reference import ActivationLogic, YawRateReference
from controllers.yaw_moment import LQRYawMoment, SlidingModeYawMoment
from controllers.yaw_moment_mpc import MPCYawMoment
from vdc.conventions import WHEELS
from vdc.errors import ConfigError, did_you_mean
from vdc.params import VehicleParams
from vdc.params.validation import instance_argument, positive_argument
from vdc.plants import HydraulicBrake

__all__ = ["ESC", "UPPER_LEVELS"]

UPPER_LEVELS = ("lqr", "mpc", "sliding_mode")


@dataclass
class ESC:
    """Yaw stability control by differential braking (Controller protocol).

    Parameters
    ----------
    vehicle : VehicleParams
    upper : {"lqr", "mpc", "sliding_mode"} or a yaw-moment law object
        The yaw-moment law (an object with ``reset()``, ``start()`` and ``moment(signals)``).
    allocation : {"single_wheel", "qp"} or an allocation object
        The brake allocation (an object with ``reset()`` and ``torques(M_z, signals)``).
    brake : HydraulicBrake
        The actuator model: its ``torque_gain`` converts torque to pressure command.
    mu : float
        Friction coefficient assumed for the reference bound and the wheel limits.
    dt : float
        Sample time [s].
    activation : ActivationLogic
    max_torque : float
        Brake torque limit per wheel [N m] for the allocation.
    """

    vehicle: VehicleParams = field(default_factory=VehicleParams)
    upper: object = "lqr"
    allocation: object = "single_wheel"
    brake: HydraulicBrake = field(default_factory=HydraulicBrake)
    mu: float = 1.0
    dt: float = 0.01
    activation: ActivationLogic = field(default_factory=ActivationLogic)
    max_torque: float = 3000.0
    output_names: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        instance_argument("brake", self.brake, HydraulicBrake)
        instance_argument("activation", self.activation, ActivationLogic)
        if tuple(self.brake.wheels) != WHEELS:
            raise ConfigError(f"ESC brakes the four wheels {WHEELS}; the brake actuator has "
                              f"{tuple(self.brake.wheels)}")
        positive_argument("dt", self.dt, "s")
        self.reference = YawRateReference(self.vehicle, self.mu, dt=self.dt)
        self.law = self._upper_level(self.upper)
        self.allocator = self._allocation(self.allocation)
        self.output_names = tuple(f"brake_pressure_command_{w}" for w in self.brake.wheels)
        self.reset()

    def _upper_level(self, upper):
        if not isinstance(upper, str):
            return upper
        if upper == "lqr":
            return LQRYawMoment(self.vehicle, self.dt)
        if upper == "mpc":
            return MPCYawMoment(self.vehicle, self.dt)
        if upper == "sliding_mode":
            return SlidingModeYawMoment(self.vehicle, self.dt)
        raise ConfigError(f"upper must be one of {UPPER_LEVELS} or a yaw-moment law; got "
                          f"{upper!r}.{did_you_mean(upper, UPPER_LEVELS)}")

    def _allocation(self, allocation):
        if not isinstance(allocation, str):
            return allocation
        if allocation == "single_wheel":
            return SingleWheelAllocation(self.vehicle, self.max_torque, self.mu)
        if allocation == "qp":
            return QPAllocation(self.vehicle, self.max_torque, self.mu)
        raise ConfigError(f"allocation must be one of {ALLOCATIONS} or an allocation object; "
                          f"got {allocation!r}.{did_you_mean(allocation, ALLOCATIONS)}")

    def reset(self) -> None:
        """Reference, activation, upper and lower level to rest."""
        self.reference.reset()
        self.activation.reset()
        self.law.reset()
        self.allocator.reset()
        self.yaw_moment = 0.0

    def step(self, t, y, r) -> dict[str, float]:
        """One sample: the driver's brake pressure commands plus ESC's own, per wheel [Pa]."""
        steer = float(r.get("steer_front", y.get("steer_front", 0.0)))
        reference = self.reference.update(y["vx"], steer)
        signals = {
            "vx": y["vx"], "lateral_velocity": y["vy"], "yaw_rate": y["yaw_rate"],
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
        return {
            name: float(r.get(name, 0.0)) + torques[wheel] / gain
            for name, wheel in zip(self.output_names, self.brake.wheels, strict=True)
        }
