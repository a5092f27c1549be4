"""Actuators as small plants, to be put in series with a vehicle plant
(:func:`vdc.plants.series.series`).

- :class:`HydraulicBrake`: per wheel, pressure follows the command with a first-order lag,
  limited to the build and dump rates of the modulator; brake torque = gain × pressure.
- :class:`EngineTorque`: drive torque follows the command with a first-order lag and a rate
  limit, split front/rear and equally left/right (open differentials).
- :class:`ElectricMotor`: per driven wheel, an electric motor's torque follows the command
  with its bandwidth, within its torque limit both ways (driving and regenerating).
- :class:`SuspensionActuator`: per corner, force follows the command with a first-order
  bandwidth, saturated at ± the force limit.

A rate limit on a lag is written ṗ = clip((p_cmd − p)/τ, −dump, build): smooth enough for RK4
at 1 ms, exact in the limits.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import numpy as np

from vdc import backend as bk
from vdc.conventions import (
    CONTROL_INPUT,
    WHEELS,
    corner_signal_names,
)
from vdc.errors import ParameterError
from vdc.plants.base import Plant
from vdc.validation import positive_argument

__all__ = ["ElectricMotor", "EngineTorque", "HydraulicBrake", "SuspensionActuator"]

BAR = 1e5
"""[Pa] per bar."""


@dataclass(frozen=True, kw_only=True)
class HydraulicBrake(Plant):
    """Brake pressure per wheel with lag and build/dump rate limits.

    Parameters
    ----------
    time_constant : float
        Pressure lag τ [s].
    build_rate, dump_rate : float
        Largest pressure rise and fall rates [Pa/s] (inlet and outlet valve flow).
    torque_gain : float
        Brake torque per pressure [N m/Pa] (2 μ_pad A_piston r_eff).
    max_pressure : float
        Largest pressure the pump gives [Pa]; commands are clipped to [0, max_pressure].
    wheels : tuple of str
        Wheel names (default ``fl, fr, rl, rr``; ``("",)`` for a single wheel).

    Notes
    -----
    Signals: states ``brake_pressure_<w>`` [Pa]; inputs ``brake_pressure_command_<w>`` [Pa];
    outputs ``brake_pressure_<w>`` [Pa] and ``brake_torque_<w>`` [N m].
    """

    time_constant: float = 0.02
    build_rate: float = 1500 * BAR
    dump_rate: float = 2500 * BAR
    torque_gain: float = 2500.0 / (100 * BAR)
    max_pressure: float = 180 * BAR
    wheels: tuple[str, ...] = WHEELS

    def __post_init__(self) -> None:
        for name in ("time_constant", "build_rate", "dump_rate", "torque_gain", "max_pressure"):
            positive_argument(name, getattr(self, name))

    @functools.cached_property
    def state_names(self):
        return corner_signal_names("brake_pressure", self.wheels)

    @functools.cached_property
    def input_names(self):
        return corner_signal_names("brake_pressure_command", self.wheels)

    @functools.cached_property
    def output_names(self):
        return (*self.state_names, *corner_signal_names("brake_torque", self.wheels))

    def declared_input_roles(self) -> dict[str, str]:
        """Every input of an actuator is a command."""
        return dict.fromkeys(self.input_names, CONTROL_INPUT)

    def equations(self, x, u):
        derivatives, outputs = {}, {}
        torques = corner_signal_names("brake_torque", self.wheels)
        for state, command, torque in zip(self.state_names, self.input_names, torques,
                                          strict=True):
            pressure = getattr(x, state)
            target = bk.clip(getattr(u, command), 0.0, self.max_pressure)
            derivatives[state] = bk.clip((target - pressure) / self.time_constant,
                                         -self.dump_rate, self.build_rate)
            outputs[state] = pressure
            outputs[torque] = self.torque_gain * bk.maximum(pressure, 0.0)
        return derivatives, outputs


@dataclass(frozen=True, kw_only=True)
class EngineTorque(Plant):
    """Drive torque with a first-order lag and a rate limit, distributed to the wheels.

    Parameters
    ----------
    time_constant : float
        Engine/driveline lag τ [s].
    rate_limit : float
        Largest torque rate [N m/s] either way.
    max_torque : float
        Largest wheel torque in total [N m] (commands clipped to ± this).
    split_front : float
        Front share of the torque, 0 (rear drive) to 1 (front drive).

    Notes
    -----
    Signals: state ``engine_torque`` [N m] (total at the wheels); input
    ``drive_torque_command`` [N m]; outputs ``engine_torque`` and ``drive_torque_<w>`` [N m].
    """

    time_constant: float = 0.15
    rate_limit: float = 5000.0
    max_torque: float = 4000.0
    split_front: float = 1.0

    state_names = ("engine_torque",)
    input_names = ("drive_torque_command",)
    output_names = ("engine_torque", *corner_signal_names("drive_torque", WHEELS))

    def declared_input_roles(self) -> dict[str, str]:
        """Every input of an actuator is a command."""
        return dict.fromkeys(self.input_names, CONTROL_INPUT)

    def __post_init__(self) -> None:
        for name in ("time_constant", "rate_limit", "max_torque"):
            positive_argument(name, getattr(self, name))
        if not 0.0 <= self.split_front <= 1.0 or math.isnan(self.split_front):
            raise ParameterError(f"split_front must be in [0, 1]; got {self.split_front!r}")

    def equations(self, x, u):
        target = bk.clip(u.drive_torque_command, -self.max_torque, self.max_torque)
        rate = bk.clip((target - x.engine_torque) / self.time_constant, -self.rate_limit,
                       self.rate_limit)
        front = self.split_front * x.engine_torque / 2
        rear = (1.0 - self.split_front) * x.engine_torque / 2
        outputs = {"engine_torque": x.engine_torque, "drive_torque_fl": front,
                   "drive_torque_fr": front, "drive_torque_rl": rear, "drive_torque_rr": rear}
        return {"engine_torque": rate}, outputs


@dataclass(frozen=True, kw_only=True)
class ElectricMotor(Plant):
    """Electric motors at the driven wheels (or one per axle side): torque with a first-order
    bandwidth, limited to ± the motor's torque at the wheel.

        Ṫ_m = (clip(T_cmd, −T_max, T_max) − T_m) / τ,     τ = 1 / (2π f_c)

    A motor drives (T_m > 0) and brakes by regeneration (T_m < 0) alike; its torque reaches
    the vehicle as ``drive_torque_<w>``. Its power limit |T_m ω| ≤ P_max needs the wheel's
    speed, which a block in front of the vehicle does not see: the controller that commands
    it applies the limit from the measured wheel speed (as
    :class:`controllers.chassis.RegenerativeBraking` does).

    Parameters
    ----------
    bandwidth : float
        f_c of the torque response [Hz] (an inverter's current loop: tens of Hz at the wheel).
    max_torque : float
        T_max at the wheel [N m].
    wheels : tuple of str
        The driven wheels.

    Notes
    -----
    Signals: states ``motor_torque_<w>`` [N m]; inputs ``motor_torque_command_<w>`` [N m];
    outputs ``motor_torque_<w>`` and ``drive_torque_<w>`` [N m].
    """

    bandwidth: float = 20.0
    max_torque: float = 1200.0
    wheels: tuple[str, ...] = ("fl", "fr")

    def __post_init__(self) -> None:
        positive_argument("bandwidth", self.bandwidth, "Hz")
        positive_argument("max_torque", self.max_torque, "N m")
        unknown = [w for w in self.wheels if w not in WHEELS]
        if unknown or not self.wheels or len(set(self.wheels)) != len(self.wheels):
            raise ParameterError(f"wheels must be distinct names of {WHEELS}; got "
                                 f"{self.wheels!r}")

    @functools.cached_property
    def state_names(self):
        return corner_signal_names("motor_torque", self.wheels)

    @functools.cached_property
    def input_names(self):
        return corner_signal_names("motor_torque_command", self.wheels)

    @functools.cached_property
    def output_names(self):
        return (*self.state_names, *corner_signal_names("drive_torque", self.wheels))

    def declared_input_roles(self) -> dict[str, str]:
        """Every input of an actuator is a command."""
        return dict.fromkeys(self.input_names, CONTROL_INPUT)

    def equations(self, x, u):
        rate = 2 * math.pi * self.bandwidth
        derivatives, outputs = {}, {}
        drives = corner_signal_names("drive_torque", self.wheels)
        for state, command, drive in zip(self.state_names, self.input_names, drives,
                                         strict=True):
            torque = getattr(x, state)
            target = bk.clip(getattr(u, command), -self.max_torque, self.max_torque)
            derivatives[state] = rate * (target - torque)
            outputs[state] = outputs[drive] = torque
        return derivatives, outputs


@dataclass(frozen=True, kw_only=True)
class SuspensionActuator(Plant):
    """Active suspension force per corner: first-order bandwidth and force limit.

    Parameters
    ----------
    bandwidth : float
        Corner frequency f_c [Hz] of the force response.
    max_force : float
        Force limit [N].
    corners : tuple of str
        Corner names, matching the ride plant (``("",)`` for the quarter car).

    Notes
    -----
    Signals: states ``actuator_state_<c>`` [N]; inputs ``actuator_force_command_<c>`` [N];
    outputs ``actuator_force_<c>`` [N] (the saturated force).
    """

    bandwidth: float = 10.0
    max_force: float = 3000.0
    corners: tuple[str, ...] = WHEELS

    def __post_init__(self) -> None:
        positive_argument("bandwidth", self.bandwidth, "Hz")
        positive_argument("max_force", self.max_force, "N")

    @functools.cached_property
    def state_names(self):
        return corner_signal_names("actuator_state", self.corners)

    @functools.cached_property
    def input_names(self):
        return corner_signal_names("actuator_force_command", self.corners)

    @functools.cached_property
    def output_names(self):
        return corner_signal_names("actuator_force", self.corners)

    def declared_input_roles(self) -> dict[str, str]:
        """Every input of an actuator is a command."""
        return dict.fromkeys(self.input_names, CONTROL_INPUT)

    def equations(self, x, u):
        omega = 2 * np.pi * self.bandwidth
        derivatives, outputs = {}, {}
        for state, command, force in zip(self.state_names, self.input_names,
                                         self.output_names, strict=True):
            value = getattr(x, state)
            derivatives[state] = omega * (getattr(u, command) - value)
            outputs[force] = bk.clip(value, -self.max_force, self.max_force)
        return derivatives, outputs
