"""What ESC aims at, and when it acts: the bounded yaw-rate reference and the activation logic.

Yaw-rate reference (lecture slide 136, :func:`linear_models.reference_yaw_rate`), sampled
exactly at the controller rate with the steady-state gain at the current speed:

    r_d,k+1 = a r_d,k + (1 − a) G(v_x) δ_f,k,     a = exp(−dt / τ),  G = v_x / (L + K v_x²),

and clipped to ±k μ g / v_x: in steady state a_y = v_x (r + β̇) ≤ μ g, and the bound keeps
a margin for β̇ with k = 0.85 (lecture slide 108: "15 % to a_y"; ``bound_factor``). The
side-slip limit is β_max = atan(0.02 μ g) (Rajamani 2012, sec. 8.5; slide 108).

Activation: ESC brakes only when it is needed, so a driver never feels it in normal driving.
It enters when v_x ≥ ``min_speed`` and |r − r_d| > ``dead_band`` (or |β| > β_max), and leaves
only once |r − r_d| < ``exit_band`` and |β| < β_max have held for ``exit_time`` (hysteresis:
no chattering on and off at the threshold).
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

from linear_models.reference import (
    DEFAULT_TIME_CONSTANT,
    SIDE_SLIP_BOUND_FACTOR,
    YAW_RATE_BOUND_FACTOR,
)
from vdc import backend as bk
from vdc.conventions import GRAVITY, V_MIN
from vdc.cornering import understeer_gradient, yaw_rate_gain
from vdc.errors import ConfigError, ParameterError
from vdc.params import VehicleParams
from vdc.validation import instance_argument, nonnegative_argument, positive_argument

__all__ = ["YAW_RATE_BOUND_FACTOR", "ActivationLogic", "YawRateReference"]



@dataclass
class YawRateReference:
    """The driver's desired yaw rate, bounded by the road, advanced once per sample.

    Parameters
    ----------
    vehicle : VehicleParams
        Gives G(v_x) through the understeer gradient.
    mu : float
        Friction coefficient assumed for the bound k μ g / v_x (and β_max); ESC sets it each
        sample from a friction estimate where it reads one.
    bound_factor : float
        k in (0, 1] of the bound (0.85: the lecture's margin for β̇, slide 108).
    time_constant : float
        τ [s] of the first-order lag.
    dt : float
        Sample time [s].
    """

    vehicle: VehicleParams
    mu: float = 1.0
    bound_factor: float = YAW_RATE_BOUND_FACTOR
    time_constant: float = DEFAULT_TIME_CONSTANT
    dt: float = 0.01
    value: float = field(init=False, default=0.0)

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        positive_argument("mu", self.mu)
        positive_argument("bound_factor", self.bound_factor)
        if self.bound_factor > 1.0:
            raise ParameterError(f"bound_factor must be in (0, 1] (the share of μ g / v_x "
                                 f"the reference may ask); got {self.bound_factor!r}")
        positive_argument("time_constant", self.time_constant, "s")
        positive_argument("dt", self.dt, "s")
        self._decay = math.exp(-self.dt / self.time_constant)

    @property
    def side_slip_limit(self) -> float:
        """β_max = atan(0.02 μ g) [rad]."""
        return float(self.side_slip_limit_at(self.mu))

    @staticmethod
    def side_slip_limit_at(mu):
        """β_max = atan(0.02 μ g) [rad] at friction ``mu``, on numbers or symbols.

        Parameters
        ----------
        mu : float or casadi.SX
            Road friction [-].
        """
        if bk.is_symbolic(mu):
            return bk.arctan(SIDE_SLIP_BOUND_FACTOR * mu * GRAVITY)
        return math.atan(SIDE_SLIP_BOUND_FACTOR * mu * GRAVITY)

    def bound(self, vx: float, mu=None) -> float:
        """k μ g / v_x [rad/s] (with v_x floored at the slip regularisation speed).

        Parameters
        ----------
        vx : float
            Forward speed [m/s].
        mu : float or casadi.SX, optional
            Road friction [-] (default ``self.mu``).
        """
        mu = self.mu if mu is None else mu
        return self.bound_factor * mu * GRAVITY / bk.safe_positive(bk.abs_(vx), V_MIN)

    def reset(self, value: float = 0.0) -> None:
        """Start a run with r_d = ``value``.

        Parameters
        ----------
        value : float
            The initial reference [rad/s].
        """
        self.value = value

    def update(self, vx: float, steer_front: float) -> float:
        """Advance one sample with the current speed and steer; the new bounded r_d [rad/s].

        Parameters
        ----------
        vx : float
            Forward speed [m/s].
        steer_front : float
            Road-wheel steer δ [rad].
        """
        if not (math.isfinite(vx) and math.isfinite(steer_front)):
            raise ParameterError(f"yaw-rate reference needs finite vx and steer_front; got "
                                 f"vx={vx!r}, steer_front={steer_front!r}")
        gain = yaw_rate_gain(self.vehicle, max(vx, 0.0))
        self.value = float(self.advance(self.value, vx, gain * steer_front))
        return self.value

    def advance(self, value, vx, target, mu=None):
        """r_d one sample on from ``value`` toward ``target`` = G δ [rad/s], bounded by
        ±k μ g / v_x; on numbers or CasADi symbols.

        Parameters
        ----------
        value : float or casadi.SX
            r_d at the last sample [rad/s].
        vx : float or casadi.SX
            Forward speed [m/s].
        target : float or casadi.SX
            G δ [rad/s].
        mu : float or casadi.SX, optional
            Road friction [-] (default ``self.mu``).
        """
        value = self._decay * value + (1 - self._decay) * target
        limit = self.bound(vx, mu)
        return bk.clip(value, -limit, limit)

    def symbolic_target(self, vx, steer_front):
        """G(v_x) δ = v δ / (L + K v²), v = max(v_x, 0), on symbols: for an understeering
        vehicle only, whose L + K v² stays positive at every speed (the numeric
        :func:`~vdc.cornering.yaw_rate_gain` checks the critical speed instead).

        Parameters
        ----------
        vx : casadi.SX
            Forward speed [m/s].
        steer_front : casadi.SX
            Road-wheel steer δ [rad].
        """
        if understeer_gradient(self.vehicle) < 0:
            raise ConfigError("the symbolic yaw-rate reference needs an understeering vehicle "
                              "(K >= 0): an oversteering one has a critical speed")
        speed = bk.maximum(vx, 0.0)
        denominator = self.vehicle.wheelbase + understeer_gradient(self.vehicle) * speed**2
        return speed / denominator * steer_front


@dataclass
class ActivationLogic:
    """ESC on/off with dead band, minimum speed and exit hysteresis.

    Parameters
    ----------
    dead_band : float
        |r − r_d| [rad/s] above which ESC enters.
    exit_band : float
        |r − r_d| [rad/s] below which it may leave (≤ ``dead_band``).
    min_speed : float
        v_x [m/s] below which it is always off.
    exit_time : float
        How long [s] the exit condition must hold before leaving.
    """

    dead_band: float = 0.05
    exit_band: float = 0.02
    min_speed: float = 15 / 3.6
    exit_time: float = 0.3
    active: bool = field(init=False, default=False)

    def __post_init__(self) -> None:
        positive_argument("dead_band", self.dead_band, "rad/s")
        nonnegative_argument("exit_band", self.exit_band, "rad/s")
        nonnegative_argument("min_speed", self.min_speed, "m/s")
        nonnegative_argument("exit_time", self.exit_time, "s")
        if self.exit_band > self.dead_band:
            raise ParameterError(f"exit_band ({self.exit_band}) must not exceed dead_band "
                                 f"({self.dead_band}): the hysteresis would be inverted")
        self.reset()

    def reset(self) -> None:
        self.active = False
        self._calm_for = 0.0

    def update(self, signals: Mapping[str, float], side_slip_limit: float, dt: float) -> bool:
        """Whether ESC acts this sample, from ``vx``, ``yaw_rate_error`` and ``side_slip``.

        Parameters
        ----------
        signals : mapping of str to float
            The sample's ``vx``, ``yaw_rate_error`` and ``side_slip``.
        side_slip_limit : float
            β_max [rad] at this sample.
        dt : float
            The sample time [s].
        """
        active, calm_for = self.next_state(self.active, self._calm_for, signals,
                                           side_slip_limit, dt)
        self.active, self._calm_for = bool(active), float(calm_for)
        return self.active

    def next_state(self, active, calm_for, signals: Mapping, side_slip_limit: float,
                   dt: float):
        """(active, calm time [s]) after one sample, on numbers or CasADi symbols: below
        ``min_speed`` off; off → on when |r − r_d| > dead band or |β| > β_max; on → off once
        |r − r_d| < exit band and |β| < β_max have held for ``exit_time``.

        Parameters
        ----------
        active : bool or casadi.SX
            Whether ESC acted at the last sample.
        calm_for : float or casadi.SX
            How long the exit condition has held [s].
        signals : mapping
            The sample's ``vx``, ``yaw_rate_error`` and ``side_slip``.
        side_slip_limit : float
            β_max [rad].
        dt : float
            The sample time [s].
        """
        error, slip = bk.abs_(signals["yaw_rate_error"]), bk.abs_(signals["side_slip"])
        slow = signals["vx"] < self.min_speed
        enters = bk.either(error > self.dead_band, slip > side_slip_limit)
        calm = bk.both(error < self.exit_band, slip < side_slip_limit)
        calm_next = bk.where(bk.both(active, calm), calm_for + dt, 0.0)
        stays = bk.where(calm, calm_next < self.exit_time, 1.0)
        active_next = bk.where(slow, 0.0, bk.where(active, stays, enters))
        return active_next, bk.where(slow, 0.0, calm_next)
