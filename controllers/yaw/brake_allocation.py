"""Lower level of ESC: turn a yaw-moment request into wheel brake torques.

A braking force f_i ≥ 0 [N] at wheel i, acting backwards along the wheel heading δ_i at the
corner (x_i, y_i), gives the yaw moment (ISO 8855, counter-clockwise positive)

    M_i = m_i f_i,      m_i = y_i cos δ_i − x_i sin δ_i        [N m],

so braking a left wheel yaws the car left. Two allocations:

- :class:`SingleWheelAllocation`, the classical rule (van Zanten 2000): for a request that
  opposes the yaw rate (oversteer) brake the **outer front** wheel, for one that adds to it
  (understeer) the **inner rear** wheel; f = |M_z| / |m_i|, clipped to the wheel's limit;
- :class:`QPAllocation`, an optimal allocation over all four wheels,

      min_f  (Σ m_i f_i − M_z)² + ε Σ (f_i / (μ F_z,i))²
      s.t.   0 ≤ f_i ≤ min( √((μ F_z,i)² − F_y,i²), T_max / R )

  which spreads the moment over the wheels with spare friction (the second term weights each
  wheel's friction use), never asks a wheel for more than its friction circle leaves beside
  the lateral force it carries, nor an actuator for more than its torque. Solved by OSQP
  (4 variables, set up once; each sample updates P, q and the bounds). A solve that is not
  "solved" falls back to the single-wheel rule, and the status is recorded.

The brake torque is T_i = R f_i (wheel radius R), sent as a pressure command T_i / k_p through
:class:`vdc.plants.HydraulicBrake`.

References
----------
van Zanten, "Bosch ESP systems: 5 years of experience", SAE 2000-01-1633. Tøndel & Johansen,
"Control allocation for yaw stabilization in automotive vehicles", ACC 2005.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sparse

from controllers.predictive.osqp_session import OSQPSession
from vdc import backend as bk
from vdc.conventions import WHEELS, corner_positions
from vdc.params import VehicleParams
from vdc.validation import instance_argument, nonnegative_argument, positive_argument

__all__ = ["QPAllocation", "SingleWheelAllocation", "brake_force_limits", "yaw_moment_arms"]

UTILISATION_WEIGHT = 1e-4
"""ε [N² m²]: the friction-use term is a tie-breaker, far below the moment error."""
QP_TOLERANCE = 1e-6
"""OSQP absolute/relative tolerance, scaled problem (forces in kN, moments in kN m)."""
FORCE_SCALE = 1e3
"""[N] Forces enter the QP in kN so that its numbers are of order one."""
SHORTEST_ARM = 1e-3
"""[m] Floor on |m_i| (a front wheel steered so far that it has no yaw arm)."""
LIGHTEST_LOAD = 1.0
"""[N] Floor on F_z in the friction-use weight (a lifted wheel)."""


def yaw_moment_arms(vehicle: VehicleParams, steer_front: float) -> np.ndarray:
    """m_i = y_i cos δ_i − x_i sin δ_i [m] for the wheels fl, fr, rl, rr.

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle.
    steer_front : float
        Road-wheel steer δ [rad].
    """
    x, y = (np.array(c, dtype=float) for c in corner_positions(vehicle))
    steer = np.array([steer_front, steer_front, 0.0, 0.0])
    return y * np.cos(steer) - x * np.sin(steer)


def brake_force_limits(vehicle: VehicleParams, signals: Mapping[str, float], mu: float,
                       max_torque: float) -> np.ndarray:
    """Largest braking force [N] per wheel (fl, fr, rl, rr): min(√((μ F_z)² − F_y²), T_max / R),
    the friction circle beside the lateral force and the actuator.

    Parameters
    ----------
    vehicle : VehicleParams
        The wheel radius R.
    signals : mapping
        ``normal_load_<w>`` and ``tire_force_y_<w>`` [N].
    mu : float
        Road friction [-].
    max_torque : float
        T_max, the brake torque limit [N m].
    """
    limits = np.empty(len(WHEELS))
    for i, wheel in enumerate(WHEELS):
        circle = mu * max(signals[f"normal_load_{wheel}"], 0.0)
        lateral = signals[f"tire_force_y_{wheel}"]
        friction = math.sqrt(max(circle * circle - lateral * lateral, 0.0))
        limits[i] = min(friction, max_torque / vehicle.wheel_radius)
    return limits


@dataclass
class SingleWheelAllocation:
    """Outer front wheel for oversteer, inner rear for understeer.

    Parameters
    ----------
    vehicle : VehicleParams
    max_torque : float
        Brake torque limit per wheel [N m].
    mu : float
        Friction coefficient for the wheel limit μ F_z (the friction circle is not used here:
        the rule brakes one wheel as far as its grip allows).
    """

    vehicle: VehicleParams
    max_torque: float = 3000.0
    mu: float = 1.0

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        positive_argument("max_torque", self.max_torque, "N m")
        positive_argument("mu", self.mu)

    def reset(self) -> None:
        """Nothing to forget."""

    def set_friction(self, mu: float) -> None:
        """Use ``mu`` for the wheel limits from now on (a friction estimate).

        Parameters
        ----------
        mu : float
            Road friction [-].
        """
        self.mu = mu

    def wheel(self, yaw_moment: float, yaw_rate: float) -> str:
        """The wheel to brake: front for a moment against the yaw rate, rear otherwise.

        Parameters
        ----------
        yaw_moment : float
            The request M_z [N m].
        yaw_rate : float
            r [rad/s].
        """
        left = yaw_moment > 0  # braking a left wheel yaws the car left
        oversteer = yaw_moment * yaw_rate < 0
        return ("f" if oversteer else "r") + ("l" if left else "r")

    def torques(self, yaw_moment: float, signals: Mapping[str, float]) -> dict[str, float]:
        """Brake torque [N m] per wheel for the request ``yaw_moment`` [N m]."""
        torques = dict.fromkeys(WHEELS, 0.0)
        if yaw_moment == 0:
            return torques
        wheel = self.wheel(yaw_moment, signals["yaw_rate"])
        index = WHEELS.index(wheel)
        arm = abs(yaw_moment_arms(self.vehicle, signals["steer_front"])[index])
        load = max(signals[f"normal_load_{wheel}"], 0.0)
        force = min(abs(yaw_moment) / max(arm, SHORTEST_ARM), self.mu * load)
        torques[wheel] = min(force * self.vehicle.wheel_radius, self.max_torque)
        return torques

    def symbolic_torques(self, yaw_moment, signals: Mapping, mu=None) -> dict:
        """:meth:`torques` on CasADi symbols: every wheel's torque, zero but at the chosen
        one.

        Parameters
        ----------
        yaw_moment : casadi.SX
            The request M_z [N m].
        signals : mapping
            The signals on symbols, by name.
        mu : casadi.SX, optional
            Road friction [-] of the wheel limits (default ``self.mu``).
        """
        mu = self.mu if mu is None else mu
        x, y = corner_positions(self.vehicle)
        steer = signals["steer_front"]
        left = yaw_moment > 0
        oversteer = yaw_moment * signals["yaw_rate"] < 0
        chosen = {"fl": bk.both(oversteer, left), "fr": bk.both(oversteer, 1 - left),
                  "rl": bk.both(1 - oversteer, left), "rr": bk.both(1 - oversteer, 1 - left)}
        torques = {}
        for i, wheel in enumerate(WHEELS):
            angle = steer if wheel[0] == "f" else 0.0
            arm = bk.abs_(y[i] * bk.cos(angle) - x[i] * bk.sin(angle))
            load = bk.maximum(signals[f"normal_load_{wheel}"], 0.0)
            force = bk.minimum(bk.abs_(yaw_moment) / bk.maximum(arm, SHORTEST_ARM),
                               mu * load)
            torque = bk.minimum(force * self.vehicle.wheel_radius, self.max_torque)
            torques[wheel] = bk.where(bk.both(chosen[wheel], yaw_moment != 0), torque, 0.0)
        return torques


@dataclass
class QPAllocation:
    """Optimal four-wheel brake allocation on OSQP with friction-circle and actuator limits.

    Parameters
    ----------
    vehicle, max_torque, mu :
        As for :class:`SingleWheelAllocation` (μ sets the friction circle here).
    utilisation_weight : float
        ε [N² m²] on each wheel's friction use (f_i / μ F_z,i)².

    Notes
    -----
    ``statuses`` records the OSQP status of every solve.
    """

    vehicle: VehicleParams
    max_torque: float = 3000.0
    mu: float = 1.0
    utilisation_weight: float = UTILISATION_WEIGHT
    statuses: list[str] = field(init=False, default_factory=list)

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        positive_argument("max_torque", self.max_torque, "N m")
        positive_argument("mu", self.mu)
        nonnegative_argument("utilisation_weight", self.utilisation_weight)
        self._fallback = SingleWheelAllocation(self.vehicle, self.max_torque, self.mu)
        size = len(WHEELS)
        pattern = sparse.triu(np.ones((size, size)), format="csc")
        # OSQP updates P by its stored (column-major) upper-triangle entries
        self._entries = (pattern.indices, np.repeat(np.arange(size), np.diff(pattern.indptr)))
        self._solver = OSQPSession(P=pattern, q=np.zeros(size), A=sparse.eye(size, format="csc"),
                                   l=np.zeros(size), u=np.ones(size), eps_abs=QP_TOLERANCE,
                                   eps_rel=QP_TOLERANCE)
        self.statuses = []

    def reset(self) -> None:
        """Forget the statuses and OSQP's warm start."""
        self.statuses = []
        self._solver.restart()

    def set_friction(self, mu: float) -> None:
        """Use ``mu`` for the friction circles from now on (a friction estimate).

        Parameters
        ----------
        mu : float
            Road friction [-].
        """
        self.mu = mu
        self._fallback.set_friction(mu)

    def forces(self, yaw_moment: float, signals: Mapping[str, float]) -> np.ndarray:
        """Braking forces f_i [N] for the request ``yaw_moment`` [N m].

        Parameters
        ----------
        yaw_moment : float
            The request M_z [N m].
        signals : mapping of str to float
            ``steer_front``, ``normal_load_<w>`` and ``tire_force_y_<w>``.
        """
        arms = yaw_moment_arms(self.vehicle, signals["steer_front"])
        limits = brake_force_limits(self.vehicle, signals, self.mu,
                                    self.max_torque) / FORCE_SCALE
        loads = np.array([max(signals[f"normal_load_{w}"], LIGHTEST_LOAD) for w in WHEELS])
        capacity = self.mu * loads / FORCE_SCALE
        moment = yaw_moment / FORCE_SCALE
        hessian = 2 * (np.outer(arms, arms) + np.diag(self.utilisation_weight / capacity**2))
        gradient = -2 * moment * arms
        self._solver.update_hessian(hessian[self._entries])
        self._solver.update(q=gradient, u=limits)
        result = self._solver.solve()
        status = result.status
        self.statuses.append(status)
        if status != "solved":
            torques = self._fallback.torques(yaw_moment, signals)
            return np.array([torques[w] for w in WHEELS]) / self.vehicle.wheel_radius
        return np.clip(result.x, 0.0, limits) * FORCE_SCALE

    def torques(self, yaw_moment: float, signals: Mapping[str, float]) -> dict[str, float]:
        """Brake torque [N m] per wheel for the request ``yaw_moment`` [N m]."""
        forces = self.forces(yaw_moment, signals)
        return {w: float(f * self.vehicle.wheel_radius) for w, f in zip(WHEELS, forces,
                                                                          strict=True)}
