"""One yaw controller over every actuator: torque vectoring first, then rear steer, the brakes
only for what those two cannot give.

Per sample (``dt``):

1. the yaw moment wanted, M_z: ESC's bounded yaw-rate reference and gain-scheduled LQR
   (:class:`controllers.yaw.yaw_moment.LQRYawMoment`), acting at every sample;
2. **stage 1**, a QP on OSQP over the actuators that do not slow the car, the drive forces
   F_l, F_r of the vectoring axle and the rear steer angle δ_r:

       min  (b·u − M_z)² + W_F ((F_l + F_r) R − S)² + ε Σ_j c_j (b_j u_j)²
       s.t. max(−L_j, u_j,prev − ρ_j dt) ≤ u_j ≤ min(L_j, u_j,prev + ρ_j dt)

   (solved in each actuator's moment share b_j u_j [kN m]) with the yaw effectiveness
   b = (−m_l, −m_r, −l_r C_r) (a drive force F at a corner of yaw
   arm m_i yaws the car by −m_i F; a rear steer angle by −l_r C_r δ_r, the rear axle's
   cornering stiffness C_r), the axle torque S asked for kept (W_F), each actuator's limit L_j
   (a motor's torque and power and the tyre's friction circle beside its lateral force; the
   rear steer's angle, and the angle C_r δ_r that takes the rear axle's lateral force to
   ±μ F_z,r: a linear effectiveness promises a moment that saturated rear tyres do not give,
   and with the rear steer unbounded by grip the car spun in the FMVSS 126 series once the
   motors were out) and rate ρ_j (the motor's torque rate, the steer rate) about its last
   command. The costs c_j set the priority (vectoring 1, rear steer ``rear_steer_cost``): the
   moment is shared in inverse proportion to them while neither is at a bound, ε = 1e-3 keeps
   the moment error under 0.1 %;
3. **stage 2**: the part of M_z that stage 1 could not give, beyond a dead band (2 % of M_z
   and 50 N m), goes to the brakes through ESC's QP brake allocation
   (:class:`controllers.yaw.brake_allocation.QPAllocation`), on top of the driver's pressure.

The longitudinal force asked for is the driver's: S is the axle's drive torque minus the
braking demand k_p p_d of its two wheels, so the motors brake by regeneration first (faded out
between ``fade_start_speed`` and ``fade_end_speed``, as
:class:`controllers.chassis.regen.RegenerativeBraking` fades them). What they could not brake
of that demand goes to those two wheels' friction brakes in equal shares (an unequal share
would undo the vectoring's moment); the other wheels get the driver's pressure.

So the car is braked only when the vectoring and the rear steer are saturated, failed (their
limit set to zero) or not fitted. Every solution is checked against its bounds and recorded
(``records``: what each actuator was given, its bounds, the OSQP statuses).

The anti-roll bars are not in the allocation: their moments move load transfer between the
axles, which changes the yaw moment only through the tyres' load sensitivity, a second-order
effect without a linear effectiveness;
:class:`controllers.ride.active_anti_roll_bar.ActiveAntiRollBar` runs beside the coordinator.

References
----------
Johansen & Fossen, "Control allocation — a survey", Automatica 49(5), 2013. Tøndel & Johansen,
"Control allocation for yaw stabilization in automotive vehicles", ACC 2005. Rajamani 2012,
ch. 8.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sparse

from controllers.chassis.regen import regeneration_fade
from controllers.chassis.torque_vectoring import AXLES, wheel_torque_limit, yaw_tracking
from controllers.predictive.osqp_session import OSQPSession
from controllers.yaw.brake_allocation import QPAllocation, brake_force_limits, yaw_moment_arms
from controllers.yaw.esc_reference import YAW_RATE_BOUND_FACTOR
from controllers.yaw.yaw_moment import (
    DEFAULT_MOMENT_WEIGHT,
)
from vdc.conventions import WHEELS
from vdc.cornering import understeer_gradient, yaw_rate_gain
from vdc.errors import ConfigError, ParameterError, SolverError
from vdc.maneuvers import KPH
from vdc.params import VehicleParams
from vdc.plants import HydraulicBrake
from vdc.validation import (
    instance_argument,
    nonnegative_argument,
    positive_argument,
    refuse_unused_settings,
)

__all__ = ["ChassisCoordinator", "CoordinatorRecord"]

MOMENT_SCALE = 1e3
"""[N m] The QP's moments in kN m, its forces in kN: numbers of order one."""
DRIVE_WEIGHT = 10.0
"""W_F on the drive-force error (kN)², against 1 on the moment error (kN m)²."""
REGULARISATION = 1e-3
"""ε on each actuator's moment share (kN m)²."""
DEAD_BAND = (0.02, 50.0)
"""(share of M_z, N m): the stage-1 shortfall below which the brakes stay off."""
BOUND_SLACK = 1e-6
"""Relative slack of the bound check on a solution (OSQP's tolerance)."""
PUBLISHED_UNITS = {"coordinator_yaw_rate_reference": "rad/s", "coordinator_yaw_moment": "N m",
                   "coordinator_moment_vectoring": "N m", "coordinator_moment_rear_steer": "N m",
                   "coordinator_moment_brakes": "N m"}
"""What a sample publishes, with units: r_d, the moment wanted and each actuator's share."""


@dataclass(frozen=True)
class CoordinatorRecord:
    """One sample's allocation: stage 1's solution and bounds, stage 2's brake forces and
    their limits.

    Parameters
    ----------
    time : float
        [s]
    names : tuple of str
        Stage 1's actuators.
    solution, lower, upper : numpy.ndarray
        Their commands and bounds (drive forces [N], rear steer [rad]).
    brake_forces, brake_limits : numpy.ndarray
        Stage 2's braking force per wheel and its limit [N].
    status : str
        OSQP's status of stage 1.
    """

    time: float
    names: tuple[str, ...]
    solution: np.ndarray
    lower: np.ndarray
    upper: np.ndarray
    brake_forces: np.ndarray
    brake_limits: np.ndarray
    status: str

    def within_bounds(self) -> bool:
        """Every command inside its bounds (to OSQP's tolerance)."""
        span = np.maximum(np.abs(self.lower), np.abs(self.upper)) + 1.0
        slack = BOUND_SLACK * span
        return bool(np.all(self.solution >= self.lower - slack)
                    and np.all(self.solution <= self.upper + slack)
                    and np.all(self.brake_forces >= -BOUND_SLACK)
                    and np.all(self.brake_forces <= self.brake_limits * (1 + BOUND_SLACK)
                               + BOUND_SLACK))


@dataclass(kw_only=True)
class ChassisCoordinator:
    """Yaw control over vectoring, rear steer and brakes on
    ``series(HydraulicBrake(), PlanarVehicle(rear_steer=True))`` (Controller protocol; the law
    in the module docstring). Numeric only (the QPs run on OSQP).

    Parameters
    ----------
    vehicle : VehicleParams
        The design vehicle (``PlanarVehicle.bicycle_parameters()``).
    axle : {"front", "rear"}
        The vectoring axle.
    rear_steer : bool
        The plant has a rear steer (``PlanarVehicle(rear_steer=True)``) to command.
    max_motor_torque : float
        Per vectoring wheel, at the wheel [N m] (0: the motors failed).
    max_motor_power : float
        Per vectoring wheel [W].
    max_motor_torque_rate : float
        Per vectoring wheel [N m/s].
    max_rear_steer : float
        |δ_r| limit [rad] (0: failed).
    max_rear_steer_rate : float
        |δ̇_r| limit [rad/s].
    max_brake_torque : float
        Per wheel [N m] (0: the brakes are not used).
    rear_steer_cost : float
        c of the rear steer against the vectoring's 1 [-].
    fade_start_speed, fade_end_speed : float
        The motors' braking fades out between these speeds [m/s] (the friction brake holds
        the car at standstill).
    brake : HydraulicBrake
        Its ``torque_gain`` turns brake torque into pressure command.
    assumed_mu : float
        μ of the friction limits and the reference bound [-].
    reference_bound_factor : float
        k of the reference bound k μ g / v_x.
    dt : float
        Sample time [s].
    state_weights : mapping
        Overrides of the LQR's Q by state name.
    moment_weight : float
        R on M_z [1/(N m)²].

    Notes
    -----
    Measures ``vx``, ``vy``, ``yaw_rate``, ``side_slip`` and each wheel's ``normal_load_<w>``,
    ``tire_force_y_<w>``, ``wheel_speed_<w>``; reads the driver's ``steer_front``, the
    vectoring axle's ``drive_torque_<w>`` and every ``brake_pressure_command_<w>`` from the
    manoeuvre; commands those and ``steer_rear``; publishes :data:`PUBLISHED_UNITS`. Its
    motors are the vehicle's ``drive_torque_<w>`` inputs (ideal), not an
    :class:`vdc.plants.ElectricMotor` block.
    """

    vehicle: VehicleParams
    axle: str = "front"
    rear_steer: bool = True
    max_motor_torque: float = 1200.0
    max_motor_power: float = 80e3
    max_motor_torque_rate: float = 50e3
    max_rear_steer: float = math.radians(5.0)
    max_rear_steer_rate: float = math.radians(30.0)
    max_brake_torque: float = 3000.0
    rear_steer_cost: float = 10.0
    fade_start_speed: float = 15.0 * KPH
    fade_end_speed: float = 5.0 * KPH
    brake: HydraulicBrake = field(default_factory=HydraulicBrake)
    assumed_mu: float = 1.0
    reference_bound_factor: float = YAW_RATE_BOUND_FACTOR
    dt: float = 0.01
    state_weights: Mapping[str, float] = field(default_factory=dict)
    moment_weight: float = DEFAULT_MOMENT_WEIGHT
    output_names: tuple[str, ...] = field(init=False)
    published_names = tuple(PUBLISHED_UNITS)
    signal_units = PUBLISHED_UNITS

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        instance_argument("brake", self.brake, HydraulicBrake)
        if self.axle not in AXLES:
            raise ConfigError(f"axle must be one of {tuple(AXLES)}; got {self.axle!r}")
        if tuple(self.brake.wheels) != WHEELS:
            raise ConfigError(f"the coordinator brakes the four wheels {WHEELS}; the brake "
                              f"actuator has {tuple(self.brake.wheels)}")
        if understeer_gradient(self.vehicle) < 0:
            raise ConfigError("ChassisCoordinator is designed for an understeering vehicle; "
                              "this one has K < 0")
        for name, unit in (("max_motor_torque", "N m"), ("max_rear_steer", "rad"),
                           ("max_brake_torque", "N m")):
            nonnegative_argument(name, getattr(self, name), unit)
        if not 0 < self.fade_end_speed < self.fade_start_speed:
            raise ParameterError(f"the fade needs 0 < fade_end_speed < fade_start_speed; got "
                                 f"{self.fade_end_speed!r} and {self.fade_start_speed!r} m/s")
        for name, unit in (("max_motor_power", "W"), ("max_motor_torque_rate", "N m/s"),
                           ("max_rear_steer_rate", "rad/s"), ("rear_steer_cost", "-"),
                           ("assumed_mu", "-"), ("dt", "s")):
            positive_argument(name, getattr(self, name), unit)
        if not self.rear_steer:
            refuse_unused_settings(self, ("max_rear_steer", "max_rear_steer_rate",
                                          "rear_steer_cost"), "without rear_steer")
        self.wheels = AXLES[self.axle]
        self._drives = tuple(f"drive_torque_{w}" for w in self.wheels)
        self._brakes = tuple(f"brake_pressure_command_{w}" for w in WHEELS)
        self.output_names = (*self._drives, *(("steer_rear",) if self.rear_steer else ()),
                             *self._brakes)
        self.reads = ("vx", "vy", "yaw_rate", "side_slip",
                      *(f"{signal}_{w}" for signal in ("normal_load", "tire_force_y",
                                                       "wheel_speed") for w in WHEELS))
        """What a sample measures."""
        self.demands = ("steer_front", *self._drives, *self._brakes)
        """What a sample reads of the driver (from ``r``)."""
        self.required_demands = ("steer_front",)
        """Of those, what the run must give (checked by the wiring): the driver's steer."""
        self.stage_names = (*self._drives, *(("steer_rear",) if self.rear_steer else ()))
        """Stage 1's actuators, in the order of :attr:`CoordinatorRecord.solution`."""
        self.reference, self.law = yaw_tracking(self)
        self._brake_allocation = (QPAllocation(self.vehicle, self.max_brake_torque,
                                               self.assumed_mu)
                                  if self.max_brake_torque > 0 else None)
        size = len(self.stage_names)
        self._pattern = sparse.triu(np.ones((size, size)), format="csc")
        self._entries = (self._pattern.indices,
                         np.repeat(np.arange(size), np.diff(self._pattern.indptr)))
        self._solver = OSQPSession(P=self._pattern, q=np.zeros(size),
                                   A=sparse.eye(size, format="csc"), l=-np.ones(size),
                                   u=np.ones(size), eps_abs=1e-7, eps_rel=1e-7)
        self.reset()

    def reset(self) -> None:
        """Reference, LQR, last commands, records and OSQP's warm start back to the start."""
        self.reference.reset()
        self.law.reset()
        self._last = np.zeros(len(self.stage_names))
        self._solver.restart()
        if self._brake_allocation is not None:
            self._brake_allocation.reset()
        self.records: list[CoordinatorRecord] = []
        """Every sample's allocation (:class:`CoordinatorRecord`)."""

    # ------------------------------------------------------------------ stage 1
    def _stage_one(self, moment: float, total: float, y: Mapping[str, float], steer: float):
        """(commands, their bounds, the moment they give [N m], the OSQP status)."""
        radius = self.vehicle.wheel_radius
        arms = yaw_moment_arms(self.vehicle, steer)
        effect, limits, rates = [], [], []
        for wheel in self.wheels:
            torque = float(wheel_torque_limit(y, wheel, self.max_motor_torque,
                                              self.max_motor_power, self.assumed_mu, radius))
            effect.append(-arms[WHEELS.index(wheel)])
            limits.append(torque / radius)
            rates.append(self.max_motor_torque_rate * self.dt / radius)
        costs = [1.0, 1.0]
        if self.rear_steer:
            effect.append(-self.vehicle.lr * self.vehicle.cornering_stiffness_rear)
            limits.append(self.max_rear_steer)
            rates.append(self.max_rear_steer_rate * self.dt)
            costs.append(self.rear_steer_cost)
        effect, limits, rates = (np.array(v, dtype=float) for v in (effect, limits, rates))
        low_limit, high_limit = -limits, limits.copy()
        low_limit[:2] *= regeneration_fade(y["vx"], self.fade_start_speed, self.fade_end_speed)
        if self.rear_steer:  # the rear axle's force may move only as far as its grip
            lateral = y["tire_force_y_rl"] + y["tire_force_y_rr"]
            grip = self.assumed_mu * (max(y["normal_load_rl"], 0.0)
                                      + max(y["normal_load_rr"], 0.0))
            stiffness = self.vehicle.cornering_stiffness_rear
            low_limit[2] = max(low_limit[2], min((-grip - lateral) / stiffness, 0.0))
            high_limit[2] = min(high_limit[2], max((grip - lateral) / stiffness, 0.0))
        lower = np.clip(self._last - rates, low_limit, high_limit)
        upper = np.clip(self._last + rates, low_limit, high_limit)
        # the QP's variables: each actuator's moment share z_j = effect_j u_j [kN m]
        scale = effect / MOMENT_SCALE
        low_share = np.minimum(lower * scale, upper * scale)
        high_share = np.maximum(lower * scale, upper * scale)
        drive = np.zeros(scale.size)  # the axle's torque Σ F R [kN m] in the shares
        drive[:2] = radius / MOMENT_SCALE / scale[:2]
        ones = np.ones(scale.size)
        hessian = 2 * (np.outer(ones, ones) + DRIVE_WEIGHT * np.outer(drive, drive)
                       + REGULARISATION * np.diag(costs))
        gradient = -2 * (moment / MOMENT_SCALE * ones
                         + DRIVE_WEIGHT * total / MOMENT_SCALE * drive)
        self._solver.update_hessian(hessian[self._entries])
        self._solver.update(q=gradient, l=low_share, u=high_share)
        result = self._solver.solve()
        if result.status != "solved":
            raise SolverError(f"the coordinator's allocation QP ended {result.status!r} "
                              f"(bounds {lower} to {upper})")
        solution = np.clip(result.x / scale, lower, upper)
        return solution, lower, upper, float(effect @ solution), result.status, effect

    # ------------------------------------------------------------------ the sample
    def step(self, t, y, r) -> dict[str, float]:
        """One sample: the commands and the published shares."""
        steer = float(r.get("steer_front", 0.0))
        vx = float(y["vx"])
        reference = self.reference.advance(self.reference.value, vx,
                                           yaw_rate_gain(self.vehicle, max(vx, 0.0)) * steer)
        self.reference.value = float(reference)
        signals = {"vx": vx, "vy": y["vy"], "yaw_rate": y["yaw_rate"],
                   "side_slip": y["side_slip"], "steer_front": steer,
                   "yaw_rate_reference": self.reference.value,
                   "yaw_rate_error": y["yaw_rate"] - self.reference.value}
        moment = float(self.law.moment(signals))
        gain, radius = self.brake.torque_gain, self.vehicle.wheel_radius
        demand = {w: gain * max(float(r.get(f"brake_pressure_command_{w}", 0.0)), 0.0)
                  for w in self.wheels}
        total = (sum(float(r.get(name, 0.0)) for name in self._drives)
                 - sum(demand.values()))  # braking is asked of the motors first
        solution, lower, upper, given, status, effect = self._stage_one(moment, total, y, steer)
        self._last = solution
        shortfall = moment - given
        brake_forces = np.zeros(len(WHEELS))
        brake_limits = np.zeros(len(WHEELS))
        if (self._brake_allocation is not None
                and abs(shortfall) > max(DEAD_BAND[0] * abs(moment), DEAD_BAND[1])):
            brake_signals = {**y, "steer_front": steer}
            brake_forces = self._brake_allocation.forces(shortfall, brake_signals)
            brake_limits = brake_force_limits(self.vehicle, y, self.assumed_mu,
                                              self.max_brake_torque)
        brake_moment = float(yaw_moment_arms(self.vehicle, steer) @ brake_forces)
        self.records.append(CoordinatorRecord(float(t), self.stage_names, solution, lower,
                                              upper, brake_forces, brake_limits, status))
        commands = {name: float(force * radius) for name, force in zip(
            self._drives, solution[:2], strict=True)}
        if self.rear_steer:
            commands["steer_rear"] = float(solution[2])
        # what the motors could not brake of the driver's demand, shared by their wheels'
        # friction brakes equally (an unequal share would undo the vectoring's moment)
        achieved = sum(commands[name] for name in self._drives)
        friction = min(max(achieved - total, 0.0), sum(demand.values())) / len(self.wheels)
        for wheel, name, force in zip(WHEELS, self._brakes, brake_forces, strict=True):
            driver = friction / gain if wheel in demand else float(r.get(name, 0.0))
            commands[name] = driver + float(force) * radius / gain
        return {**commands, "coordinator_yaw_rate_reference": self.reference.value,
                "coordinator_yaw_moment": moment,
                "coordinator_moment_vectoring": float(effect[:2] @ solution[:2]),
                "coordinator_moment_rear_steer": float(effect[2] * solution[2])
                if self.rear_steer else 0.0,
                "coordinator_moment_brakes": brake_moment}
