"""Torque vectoring: a left/right split of one axle's drive torque that yaws the car without
braking, tracking the bounded yaw-rate reference within the motors' torque and power and the
tyres' friction.

Per sample (``dt``):

1. the yaw-rate reference r_d (:class:`controllers.yaw.esc_reference.YawRateReference`, the
   one ESC uses): the steady gain v_x / (L + K* v_x²) of the driver's steer lagged by τ and
   bounded by ±k μ g / v_x, where K* is the **target understeer gradient** (default the
   vehicle's own K: the car as designed, its yaw response kept to it);
2. the yaw moment M_z by the gain-scheduled LQR of ESC's upper level
   (:class:`controllers.yaw.yaw_moment.LQRYawMoment`: bicycle + reference + ∫(r − r_d)),
   acting at every sample (no activation: the integral holds r on r_d in steady state, which
   sets the understeer gradient a constant-radius test measures to K*);
3. the split: the driven wheels' torques T_l = S/2 − D, T_r = S/2 + D around the driver's
   total S. A longitudinal force F = T/R at a corner of yaw arm m_i = y_i cos δ_i − x_i sin δ_i
   (:func:`controllers.yaw.brake_allocation.yaw_moment_arms`) yaws the car by −m_i F, so

       M_z = −((m_l + m_r) S/2 + (m_r − m_l) D) / R
       ⇒  D = −(R M_z + (m_l + m_r) S/2) / (m_r − m_l)

   (D = R M_z / t on an unsteered axle of track t). Each wheel is limited to
   |T_w| ≤ min(T_max, P_max / |ω_w|, R √((μ F_z,w)² − F_y,w²)): the motor's torque and power
   and what the friction circle leaves beside the tyre's lateral force. S is clipped to what
   the two wheels can give together, then D to the range that keeps both wheels inside their
   limits: the yaw moment gives way before the driver's drive. What is achieved is published
   beside what was asked.

A negative wheel torque is the motor braking (regeneration): with S = 0 (the FMVSS 126 sine
with dwell is driven with the throttle released) one wheel drives and the other brakes.

References
----------
De Novellis, Sorniotti, Gruber & Pennycott, "Comparison of feedback control techniques for
torque-vectoring control of fully electric vehicles", IEEE T-VT 63(8), 2014. Rajamani 2012,
ch. 8 (yaw-rate reference). ISO 4138 (steady-state circular driving).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from controllers.yaw.esc_reference import YAW_RATE_BOUND_FACTOR, YawRateReference
from controllers.yaw.yaw_moment import (
    DEFAULT_MOMENT_WEIGHT,
    DEFAULT_TRACKING_WEIGHTS,
    LQRYawMoment,
)
from vdc import backend as bk
from vdc.conventions import GRAVITY, corner_positions
from vdc.cornering import understeer_gradient
from vdc.errors import ConfigError, ParameterError
from vdc.params import VehicleParams
from vdc.symbolic_law import SampledController
from vdc.validation import instance_argument, positive_argument

__all__ = ["AXLES", "TorqueVectoring", "wheel_torque_limit", "yaw_tracking"]

AXLES = {"front": ("fl", "fr"), "rear": ("rl", "rr")}
"""The driven axle by name → its (left, right) wheels."""
SLOWEST_WHEEL = 1.0
"""[rad/s] Floor on |ω| in the power limit P_max / |ω| (a wheel at rest)."""
PUBLISHED_UNITS = {"tv_yaw_rate_reference": "rad/s", "tv_yaw_moment_request": "N m",
                   "tv_yaw_moment": "N m"}
"""What a sample publishes, with units: r_d, the LQR's M_z and the M_z the split achieves."""


def wheel_torque_limit(y, wheel: str, max_torque: float, max_power: float, mu: float,
                       radius: float):
    """|T_w| ≤ min(T_max, P_max / |ω_w|, R √((μ F_z,w)² − F_y,w²)) [N m]: what a motor at
    ``wheel`` may give either way, by its torque and power and by what the friction circle
    leaves beside the tyre's lateral force; on numbers or symbols.

    Parameters
    ----------
    y : mapping
        ``normal_load_<w>``, ``tire_force_y_<w>`` [N] and ``wheel_speed_<w>`` [rad/s].
    wheel : str
        The wheel.
    max_torque : float
        T_max at the wheel [N m].
    max_power : float
        P_max [W].
    mu : float
        Road friction assumed [-].
    radius : float
        R [m].
    """
    spin = bk.safe_positive(bk.abs_(y[f"wheel_speed_{wheel}"]), SLOWEST_WHEEL)
    grip = (mu * bk.maximum(y[f"normal_load_{wheel}"], 0.0)) ** 2
    spare = bk.sqrt(bk.maximum(grip - y[f"tire_force_y_{wheel}"] ** 2, 0.0))
    return bk.minimum(bk.minimum(max_torque, max_power / spin), radius * spare)


def yaw_tracking(settings) -> tuple[YawRateReference, LQRYawMoment]:
    """ESC's bounded yaw-rate reference and gain-scheduled LQR yaw-moment law, built from the
    ``vehicle``, ``assumed_mu``, ``reference_bound_factor``, ``dt``, ``state_weights`` and
    ``moment_weight`` of ``settings`` (a torque vectoring, a coordinator).

    Parameters
    ----------
    settings : object
        Has the six settings above.
    """
    reference = YawRateReference(settings.vehicle, settings.assumed_mu,
                                 bound_factor=settings.reference_bound_factor, dt=settings.dt)
    law = LQRYawMoment(settings.vehicle, settings.dt,
                       state_weights={**DEFAULT_TRACKING_WEIGHTS, **settings.state_weights},
                       moment_weight=settings.moment_weight)
    return reference, law


@dataclass(kw_only=True)
class TorqueVectoring(SampledController):
    """Torque vectoring on one axle of ``PlanarVehicle`` (Controller protocol; the law in
    the module docstring).

    Parameters
    ----------
    vehicle : VehicleParams
        The design vehicle (use ``PlanarVehicle.bicycle_parameters()``): the LQR's bicycle,
        the reference's wheelbase, the wheel positions and radius.
    axle : {"front", "rear"}
        The driven axle whose split yaws the car (the sedan presets drive the front; on the
        rear, at the limit, the split costs the rear tyres the lateral force that holds the
        car: the FMVSS 126 series then fails from its middle amplitudes, see the docs).
    understeer_gradient_deg_per_g : float, optional
        K*, the target understeer gradient [deg/g] (default: the vehicle's own).
    max_motor_torque : float
        T_max per wheel, at the wheel [N m].
    max_motor_power : float
        P_max per wheel [W].
    assumed_mu : float
        μ of the friction limits and the reference bound [-].
    reference_bound_factor : float
        k of the reference bound k μ g / v_x.
    dt : float
        Sample time [s].
    steer_signal : str
        Where the driver's road-wheel steer is read in ``r`` [rad] (``steer_front``: the
        manoeuvre's; ``driver_steer``: what a preview driver publishes).
    demand_signal : str
        Where the driver's total drive torque of the axle is read in ``r`` [N m]
        (``drive_torque_demand``: what a speed driver publishes); empty: the manoeuvre's
        ``drive_torque_<w>`` of the two wheels, summed.
    state_weights : mapping
        Overrides of the LQR's Q by state name
        (:data:`controllers.yaw.yaw_moment.DEFAULT_TRACKING_WEIGHTS`).
    moment_weight : float
        R on M_z [1/(N m)²].

    Notes
    -----
    Measures ``vx``, ``vy``, ``yaw_rate``, ``side_slip`` and, of the driven wheels,
    ``normal_load_<w>``, ``tire_force_y_<w>`` and ``wheel_speed_<w>``; commands their
    ``drive_torque_<w>`` [N m]; publishes :data:`PUBLISHED_UNITS`.
    """

    vehicle: VehicleParams
    axle: str = "front"
    understeer_gradient_deg_per_g: float | None = None
    max_motor_torque: float = 1200.0
    max_motor_power: float = 80e3
    assumed_mu: float = 1.0
    reference_bound_factor: float = YAW_RATE_BOUND_FACTOR
    dt: float = 0.01
    steer_signal: str = "steer_front"
    demand_signal: str = ""
    state_weights: Mapping[str, float] = field(default_factory=dict)
    moment_weight: float = DEFAULT_MOMENT_WEIGHT
    output_names: tuple[str, ...] = field(init=False)
    published_names = tuple(PUBLISHED_UNITS)
    signal_units = PUBLISHED_UNITS

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        if self.axle not in AXLES:
            raise ConfigError(f"axle must be one of {tuple(AXLES)}; got {self.axle!r}")
        if understeer_gradient(self.vehicle) < 0:
            raise ConfigError("TorqueVectoring is designed for an understeering vehicle (its "
                              "LQR's reference has no steady state above an oversteering "
                              "car's critical speed); this one has K < 0")
        for name, unit in (("max_motor_torque", "N m"), ("max_motor_power", "W"),
                           ("assumed_mu", "-"), ("dt", "s"), ("moment_weight", "1/(N m)²")):
            positive_argument(name, getattr(self, name), unit)
        self.target_gradient = (understeer_gradient(self.vehicle)
                                if self.understeer_gradient_deg_per_g is None
                                else math.radians(self.understeer_gradient_deg_per_g) / GRAVITY)
        """K* [rad/(m/s²)]."""
        if not math.isfinite(self.target_gradient) or self.target_gradient < 0:
            raise ParameterError(f"understeer_gradient_deg_per_g must be finite and ≥ 0 (the "
                                 f"reference needs a steady state at every speed); got "
                                 f"{self.understeer_gradient_deg_per_g!r}")
        self.wheels = AXLES[self.axle]
        self.output_names = tuple(f"drive_torque_{w}" for w in self.wheels)
        self.reads = ("vx", "vy", "yaw_rate", "side_slip",
                      *(f"{signal}_{w}" for signal in ("normal_load", "tire_force_y",
                                                       "wheel_speed") for w in self.wheels))
        """What a sample measures."""
        self.demands = (self.steer_signal,
                        *((self.demand_signal,) if self.demand_signal else self.output_names))
        """What a sample reads of the driver (from ``r``)."""
        self.required_demands = self.demands if self.demand_signal else (self.steer_signal,)
        """Of those, what the run must give (checked by the wiring): the steer, the demand."""
        self.reference, self.law = yaw_tracking(self)
        x, y = corner_positions(self.vehicle)
        self._positions = [(getattr(x, w), getattr(y, w)) for w in self.wheels]
        self.reset()

    @property
    def memory_start(self) -> np.ndarray:
        """The memory after ``reset``: [r_d [rad/s], the LQR's states]."""
        return np.concatenate([[0.0], self.law.symbolic_memory])

    def wheel_limits(self, y) -> list:
        """|T_w| limits [N m] of the driven wheels (left, right): motor torque, motor power
        and the friction circle beside the lateral force; on numbers or symbols.

        Parameters
        ----------
        y : mapping
            ``normal_load_<w>``, ``tire_force_y_<w>``, ``wheel_speed_<w>``.
        """
        return [wheel_torque_limit(y, wheel, self.max_motor_torque, self.max_motor_power,
                                   self.assumed_mu, self.vehicle.wheel_radius)
                for wheel in self.wheels]

    def sample(self, memory, y, r):
        """One sample on numbers or CasADi symbols: (the next memory's entries, the commands
        and published values).

        Parameters
        ----------
        memory : sequence or casadi.SX
            [r_d, the LQR's states].
        y : mapping
            The measurements (:attr:`reads`).
        r : mapping
            The driver's steer and drive (:attr:`demands`).
        """
        vehicle, radius = self.vehicle, self.vehicle.wheel_radius
        speed = bk.maximum(y["vx"], 0.0)
        steer = r[self.steer_signal]
        target = speed * steer / (vehicle.wheelbase + self.target_gradient * speed * speed)
        reference = self.reference.advance(memory[0], y["vx"], target)
        signals = {"vx": y["vx"], "vy": y["vy"], "yaw_rate": y["yaw_rate"],
                   "side_slip": y["side_slip"], "steer_front": steer,
                   "yaw_rate_reference": reference,
                   "yaw_rate_error": y["yaw_rate"] - reference}
        states = len(self.law.symbolic_memory)
        law_memory, request = self.law.symbolic_moment([memory[1 + i] for i in range(states)],
                                                       signals)
        demand = (r[self.demand_signal] if self.demand_signal
                  else sum(r[name] for name in self.output_names))
        left_limit, right_limit = self.wheel_limits(y)
        total = bk.clip(demand, -(left_limit + right_limit), left_limit + right_limit)
        steered = self.axle == "front"
        arms = [py * (bk.cos(steer) if steered else 1.0) - px * (bk.sin(steer) if steered
                                                                  else 0.0)
                for px, py in self._positions]
        left_arm, right_arm = arms
        wanted = -(radius * request + (left_arm + right_arm) * total / 2) / (right_arm
                                                                            - left_arm)
        low = bk.maximum(-right_limit - total / 2, total / 2 - left_limit)
        high = bk.minimum(right_limit - total / 2, total / 2 + left_limit)
        half_difference = bk.clip(wanted, low, high)
        left, right = total / 2 - half_difference, total / 2 + half_difference
        achieved = -(left_arm * left + right_arm * right) / radius
        values = {self.output_names[0]: left, self.output_names[1]: right,
                  "tv_yaw_rate_reference": reference, "tv_yaw_moment_request": request,
                  "tv_yaw_moment": achieved}
        return [reference, *(law_memory[i] for i in range(states))], values
