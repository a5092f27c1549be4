"""Operating points of the nonlinear plants: steady cornering at a given speed and radius.

A steady turn holds every state's derivative at zero except the pose (x, y, ψ advance):

    v̇_x = v̇_y = ṙ = 0,  ω̇_i = 0,  the load-transfer lags (and the roll) at rest,
    with v_x = v and r = v / R given,

and is solved for the remaining states (v_y, the wheel speeds, the lags, the roll) together
with the steer angle δ_f and a propulsion that holds the speed against drag, rolling resistance
and the tyres' induced drag (equal drive torque on the driven wheels, or the longitudinal
force of the bicycle). Newton's method on the plant's exact CasADi Jacobian
(``scipy.optimize.root``, method ``hybr``), from the linear bicycle's steer; a point that does not
converge to 1e-9 of the scale of the equations (past the friction limit there is none) raises
:class:`~vdc.errors.SolverError`. ``R = inf`` is straight running at constant speed.

References
----------
Gillespie, *Fundamentals of Vehicle Dynamics*, 1992, ch. 6 (steady-state cornering);
Rajamani 2012, sec. 3.2.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.optimize

from vdc.errors import ConfigError, ParameterError, SolverError
from vdc.plants.base import Plant, index_map
from vdc.validation import positive_argument

__all__ = ["OperatingPoint", "cornering_trim"]

POSE_STATES = ("x_position", "y_position", "yaw_angle")
"""States that advance in a steady turn (not trimmed)."""
FIXED_STATES = ("vx", "yaw_rate")
"""States the trim is given: the speed and r = v / R."""
PROPULSION_CHOICES = (("longitudinal_force",), ("drive_torque_rl", "drive_torque_rr"))
"""The plant inputs that hold the speed, the first set the plant has."""
TOLERANCE = 1e-9
"""Largest residual of a trimmed point, relative to the scale of the equations."""


@dataclass(frozen=True)
class OperatingPoint:
    """A trimmed point: every state and input by name, and what it was trimmed for.

    Parameters
    ----------
    state : dict of str to float
        Every state.
    input : dict of str to float
        Every input.
    """

    state: dict[str, float]
    input: dict[str, float]
    speed: float
    """[m/s]"""
    radius: float
    """[m], ``inf`` for straight running."""

    @property
    def lateral_acceleration(self) -> float:
        """v² / R [m/s²] (the steady a_y; 0 on a straight)."""
        return self.speed**2 / self.radius

    def linearize(self, plant: Plant):
        """``plant.linearize`` at this point: the named small-signal model of the turn.

        Parameters
        ----------
        plant : Plant
            The plant it was trimmed on.
        """
        return plant.linearize(self.state, self.input)


def cornering_trim(plant: Plant, speed: float, radius: float = math.inf, *,
                   inputs: dict[str, float] | None = None,
                   propulsion: Sequence[str] | None = None) -> OperatingPoint:
    """Steady cornering of ``plant`` at ``speed`` [m/s] on a circle of ``radius`` [m].

    Parameters
    ----------
    plant : Plant
        A vehicle with states ``vx``, ``vy``, ``yaw_rate`` and input ``steer_front``
        (:class:`~vdc.plants.PlanarVehicle`, :class:`~vdc.plants.NonlinearBicycle`).
    speed : float
        v_x [m/s] > 0.
    radius : float
        Turn radius R [m] > 0, positive for a left turn (r = v / R); ``inf`` for straight.
    inputs : mapping, optional
        Values of the inputs that are not trimmed (μ, a yaw moment); defaults otherwise.
    propulsion : sequence of str, optional
        The inputs that share the drive (equal values); default ``longitudinal_force`` if the
        plant has it, else the rear drive torques.

    Returns
    -------
    OperatingPoint

    Raises
    ------
    SolverError
        No steady turn found (beyond the friction limit, or the solver did not converge).
    """
    speed = positive_argument("speed", speed, "m/s")
    if not (isinstance(radius, int | float) and radius != 0 and not math.isnan(radius)):
        raise ParameterError(f"radius must be a non-zero number [m] or inf; got {radius!r}")
    missing = [n for n in (*FIXED_STATES, "vy") if n not in plant.state_names]
    if missing or "steer_front" not in plant.input_names:
        raise ConfigError(f"{type(plant).__name__} is no vehicle to trim: it needs states vx, "
                          f"vy, yaw_rate and the input steer_front")
    drive = tuple(propulsion) if propulsion is not None else _propulsion(plant)
    unknown = [n for n in drive if n not in plant.input_names]
    if unknown:
        raise ConfigError(f"propulsion {unknown} are no inputs of {type(plant).__name__}")
    yaw_rate = speed / radius
    given = {"vx": speed, "yaw_rate": yaw_rate}
    free = [n for n in plant.state_names if n not in (*POSE_STATES, *FIXED_STATES)]
    balanced = [n for n in plant.state_names if n not in POSE_STATES]
    rows, state_index = index_map(plant.state_names), [plant.state_names.index(n) for n in free]
    u0 = plant.input_vector(inputs)
    inputs_index = index_map(plant.input_names)
    start_state = plant.state_vector(given, speed)

    def point(z: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        x = start_state.copy()
        x[state_index] = z[:len(free)]
        u = u0.copy()
        u[inputs_index["steer_front"]] = z[len(free)]
        for name in drive:
            u[inputs_index[name]] = z[len(free) + 1]
        return x, u

    balance = [rows[n] for n in balanced]
    scale = _equation_scale(plant, speed, balance, u0)

    def residual(z):
        x, u = point(z)
        return plant.derivative(0.0, x, u)[balance] / scale

    z0 = np.concatenate([start_state[state_index], [_kinematic_steer(plant, radius), 0.0]])
    solution = scipy.optimize.root(residual, z0, method="hybr", options={"xtol": 1e-13})
    worst = float(np.max(np.abs(residual(solution.x))))
    if not (np.isfinite(worst) and worst < TOLERANCE):
        raise SolverError(f"no steady turn of {type(plant).__name__} at {speed:g} m/s on "
                          f"R = {radius:g} m (a_y = {speed * yaw_rate:.2f} m/s²): the largest "
                          f"scaled residual is {worst:.2e} ({solution.message}); beyond the "
                          "friction limit there is none")
    x, u = point(solution.x)
    return OperatingPoint(state=dict(zip(plant.state_names, map(float, x), strict=True)),
                          input=dict(zip(plant.input_names, map(float, u), strict=True)),
                          speed=speed, radius=float(radius))


def _propulsion(plant: Plant) -> tuple[str, ...]:
    for names in PROPULSION_CHOICES:
        if all(n in plant.input_names for n in names):
            return names
    raise ConfigError(f"{type(plant).__name__} has none of the propulsion inputs "
                      f"{PROPULSION_CHOICES}; name them with propulsion=")


def _kinematic_steer(plant: Plant, radius: float) -> float:
    """The starting steer: Ackermann's L / R for a plant with vehicle parameters, else 0."""
    vehicle = getattr(plant, "vehicle", None)
    return float((vehicle.lf + vehicle.lr) / radius) if vehicle is not None else 0.0


def _equation_scale(plant: Plant, speed: float, rows: list[int], u0: np.ndarray) -> np.ndarray:
    """Per-equation scale: the derivative's size when every state is disturbed by 1 % of the
    speed (so that v̇ in m/s² and ω̇ in rad/s² weigh alike), at least 1 in SI units (a row
    that no state moves at straight running, the bicycle's v̇_x)."""
    x = plant.state_vector({"vx": speed}, speed)
    jacobian = np.array(plant.state_jacobian(x, u0))[rows]
    typical = np.maximum(np.abs(x), 0.01 * speed)
    return np.maximum(np.abs(jacobian) @ typical, 1.0)
