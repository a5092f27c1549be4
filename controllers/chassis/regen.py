"""Regenerative braking blended with the friction brakes, handing over to ABS.

An electric motor at a driven wheel (:class:`vdc.plants.ElectricMotor`) brakes by
regeneration and returns energy; the friction brake (:class:`vdc.plants.HydraulicBrake`) does
the rest. The blender splits the driver's demand per wheel, T_d = k_p p_d (the driver's
pressure command times the brake's torque gain):

    T_regen,w = a_w · f(v_x) · min(T_d,w, T_max, P_max / |ω_w|)      on a driven wheel
    p_friction,w = p_d,w − T_regen,w / k_p

with f(v) = clip((v − v_off) / (v_on − v_off), 0, 1) fading regeneration out at low speed
(a motor's torque is poorly controlled near standstill, and the friction brake must hold the
car), and a_w ∈ [0, 1] its share, ramped in and out over ``handover_time``. The friction
demands go to a rule-based ABS (:class:`controllers.slip.abs_rule.RuleBasedABS`), which
modulates them as it modulates a driver's. Where ABS leaves *apply* on a driven wheel (its
slip at the peak), a_w ramps out and stays out until the driver releases the pedal: the motor
cannot follow ABS's cycling (and a wheel pulled by a motor at the slip peak would lock), so
the friction brake takes the whole demand and ABS modulates it.

The motor commands are ``motor_torque_command_<w>`` = −T_regen,w. The energy returned is
η ∫ Σ max(−T_m ω, 0) dt over the motors (:func:`vdc.metrics.regenerated_energy`).

References
----------
Gao & Ehsani, "Electronic braking system of EV and HEV — integration of regenerative braking,
automatic braking force control and ABS", SAE 2001-01-2478. Ehsani, Gao & Emadi, *Modern
Electric, Hybrid Electric and Fuel Cell Vehicles*, 2nd ed., 2010, ch. 14.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from controllers.slip.abs_rule import PHASE_CODES, RuleBasedABS
from vdc import backend as bk
from vdc.conventions import WHEELS
from vdc.errors import ConfigError, ParameterError
from vdc.maneuvers import KPH
from vdc.params import VehicleParams
from vdc.plants import HydraulicBrake
from vdc.symbolic_law import SampledController
from vdc.validation import instance_argument, positive_argument

__all__ = ["RegenerativeBraking", "regeneration_fade"]

SLOWEST_WHEEL = 1.0
"""[rad/s] Floor on |ω| in the motor's power limit P_max / |ω|."""


def regeneration_fade(speed, start: float, end: float):
    """f(v) = clip((v − v_off) / (v_on − v_off), 0, 1): the share of a motor's braking left at
    ``speed`` [m/s] between ``start`` v_on and ``end`` v_off [m/s]; on numbers or symbols.

    Parameters
    ----------
    speed : float or casadi.SX
        v_x [m/s].
    start : float
        v_on [m/s].
    end : float
        v_off [m/s].
    """
    return bk.clip((speed - end) / (start - end), 0.0, 1.0)


@dataclass(kw_only=True)
class RegenerativeBraking(SampledController):
    """The blender in front of ABS (Controller protocol; the law in the module docstring) on
    ``series(ElectricMotor(), series(HydraulicBrake(), PlanarVehicle()))``.

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle (wheel radius for its ABS).
    motor_wheels : tuple of str
        The wheels with a motor (those of the plant's :class:`~vdc.plants.ElectricMotor`:
        another wheel is refused by the wiring, having no motor command).
    max_motor_torque : float
        T_max per motor at the wheel [N m]: the blender asks no more (the motor block's own
        limit clips what it is asked beyond its own).
    max_motor_power : float
        P_max per motor [W].
    brake : HydraulicBrake
        Its ``torque_gain`` k_p.
    fade_start_speed : float
        v_on, below which regeneration fades [m/s].
    fade_end_speed : float
        v_off, at which it is gone [m/s].
    handover_time : float
        Time over which a motor's share ramps in or out [s].
    dt : float
        Sample time [s] (its ABS samples at it too).

    Notes
    -----
    Measures what its ABS measures; reads the driver's ``brake_pressure_command_<w>``;
    commands those (through ABS) and ``motor_torque_command_<w>``; publishes the ABS's
    ``abs_phase_<w>`` and ``regen_torque_<w>`` [N m] (the share taken by regeneration).
    """

    vehicle: VehicleParams
    motor_wheels: tuple[str, ...] = ("fl", "fr")
    max_motor_torque: float = 1200.0
    max_motor_power: float = 80e3
    brake: HydraulicBrake = field(default_factory=HydraulicBrake)
    fade_start_speed: float = 15.0 * KPH
    fade_end_speed: float = 5.0 * KPH
    handover_time: float = 0.05
    dt: float = 0.002
    output_names: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        instance_argument("brake", self.brake, HydraulicBrake)
        if tuple(self.brake.wheels) != WHEELS:
            raise ConfigError(f"the blender brakes the four wheels {WHEELS}; the brake "
                              f"actuator has {tuple(self.brake.wheels)}")
        if not self.motor_wheels or not set(self.motor_wheels) <= set(WHEELS) or len(
                set(self.motor_wheels)) != len(self.motor_wheels):
            raise ParameterError(f"motor_wheels must be distinct names of {WHEELS}; got "
                                 f"{self.motor_wheels!r}")
        for name, unit in (("max_motor_torque", "N m"), ("max_motor_power", "W"),
                           ("fade_start_speed", "m/s"), ("fade_end_speed", "m/s"),
                           ("handover_time", "s"), ("dt", "s")):
            positive_argument(name, getattr(self, name), unit)
        if not self.fade_end_speed < self.fade_start_speed:
            raise ParameterError(f"fade_end_speed must lie below fade_start_speed; got "
                                 f"{self.fade_end_speed!r} and {self.fade_start_speed!r} m/s")
        self.abs = RuleBasedABS(self.vehicle, build_rate=self.brake.build_rate, dt=self.dt)
        """The ABS that modulates the friction demands."""
        self.wheels = tuple(self.motor_wheels)
        self._motors = tuple(f"motor_torque_command_{w}" for w in self.wheels)
        self.output_names = (*self.abs.output_names, *self._motors)
        self.published_names = (*self.abs.published_names,
                                *(f"regen_torque_{w}" for w in self.wheels))
        self.signal_units = dict.fromkeys((f"regen_torque_{w}" for w in self.wheels), "N m")
        self.reads = tuple(dict.fromkeys((*self.abs.reads,
                                          *(f"wheel_speed_{w}" for w in self.wheels))))
        """What a sample measures."""
        self.demands = self.abs.output_names
        """What a sample reads of the driver (from ``r``)."""
        self.reset()

    @property
    def memory_start(self) -> np.ndarray:
        """The memory after ``reset``: [the ABS's memory, per motor wheel: its share a_w and
        whether ABS has engaged it in this stop]."""
        return np.concatenate([np.zeros(self.abs.memory_size),
                               np.ones(len(self.wheels)), np.zeros(len(self.wheels))])

    def sample(self, memory, y, r):
        """One sample on numbers or CasADi symbols: (the next memory's entries, the commands
        and published values).

        Parameters
        ----------
        memory : sequence or casadi.SX
            :attr:`memory_start`'s layout.
        y : mapping
            The measurements (:attr:`reads`).
        r : mapping
            The driver's ``brake_pressure_command_<w>`` [Pa].
        """
        gain, size, count = self.brake.torque_gain, self.abs.memory_size, len(self.wheels)
        shares = [memory[size + i] for i in range(count)]
        engaged = [memory[size + count + i] for i in range(count)]
        fade = regeneration_fade(y["vx"], self.fade_start_speed, self.fade_end_speed)
        friction = {name: r[name] for name in self.demands}
        regen = {}
        for i, wheel in enumerate(self.wheels):
            demand = gain * bk.maximum(r[f"brake_pressure_command_{wheel}"], 0.0)
            spin = bk.safe_positive(bk.abs_(y[f"wheel_speed_{wheel}"]), SLOWEST_WHEEL)
            capacity = bk.minimum(self.max_motor_torque, self.max_motor_power / spin)
            regen[wheel] = shares[i] * fade * bk.minimum(demand, capacity)
            friction[f"brake_pressure_command_{wheel}"] = (
                r[f"brake_pressure_command_{wheel}"] - regen[wheel] / gain)
        abs_memory, values = self.abs.sample([memory[i] for i in range(size)],
                                              {name: y[name] for name in self.abs.reads},
                                              friction)
        step = self.dt / self.handover_time
        next_shares, next_engaged = [], []
        for i, wheel in enumerate(self.wheels):
            pressing = r[f"brake_pressure_command_{wheel}"] > 0
            acting = values[f"abs_phase_{wheel}"] != PHASE_CODES["apply"]
            now = bk.both(pressing, bk.either(engaged[i], acting))
            next_engaged.append(bk.where(now, 1.0, 0.0))
            next_shares.append(bk.clip(shares[i] + bk.where(now, -step, step), 0.0, 1.0))
            values[f"motor_torque_command_{wheel}"] = -regen[wheel]
            values[f"regen_torque_{wheel}"] = regen[wheel]
        return [*abs_memory, *next_shares, *next_engaged], values
