"""Nonlinear ride plants: quarter car, half car (pitch plane) and full car.

The same construction as the linear ride models (lecture slides 109–128; signs and signal names
as in ``docs/linear_models.md``), with what makes a real suspension nonlinear:

- an asymmetric damper: c_s in compression, ``rebound_ratio`` × c_s in rebound;
- a progressive spring: F = k_s s (1 + p s²) for a travel s from static, the rate rising to
  k_s (1 + 3 p s²) (``spring_progression`` p [1/m²]; 0, the default, is the linear spring);
- bump and rebound stops: a stiffness ``bump_stop_stiffness`` beyond ``bump_stop_clearance``
  of travel either way;
- tyre lift-off: the tyre pushes but never pulls, F_tyre = max(k_t (z_r − z_u), −F_static).

With ``rebound_ratio = 1``, no progression and the stops out of reach the plants linearise
exactly to the ``linear_models`` builders (tested). Body angles are small (z_s = Gᵀ p). Road
inputs are per corner; :func:`vdc.maneuvers.roads.wheel_road_inputs` gives the rear wheels
the front road delayed by the wheelbase over the speed.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from vdc import backend as bk
from vdc.conventions import (
    CONTROL_INPUT,
    GRAVITY,
    MEASURED_DISTURBANCE,
    WHEELS,
    corner_signal_names,
)
from vdc.errors import ParameterError
from vdc.params import FullCarParams, HalfCarParams, QuarterCarParams
from vdc.plants.base import Plant
from vdc.validation import instance_argument, nonnegative_argument, positive_argument

__all__ = ["CORNER_OUTPUTS", "FullCar", "HalfCar", "QuarterCar", "SuspensionNonlinearity"]

CORNER_OUTPUTS = ("body_acceleration", "suspension_travel", "tire_deflection",
                  "dynamic_tire_force", "suspension_velocity", "body_velocity")
"""Outputs of every corner, in this order after the body's accelerations; the states follow
(a quarter car's corner body velocity is its state ``body_velocity``)."""


@dataclass(frozen=True, kw_only=True)
class SuspensionNonlinearity:
    """The nonlinear parts of every corner's suspension."""

    rebound_ratio: float = 1.0
    """Rebound damping over compression damping [-] (passenger cars: about 1.5–3)."""
    spring_progression: float = 0.0
    """p [1/m²]: the spring's force k_s s (1 + p s²) for a travel s from static (400 doubles
    the rate at 29 mm of travel; 0 is the linear spring)."""
    bump_stop_clearance: float = 0.08
    """Travel from static to the bump and the rebound stop [m]."""
    bump_stop_stiffness: float = 200_000.0
    """Stiffness of the stops once reached [N/m]."""

    def __post_init__(self) -> None:
        positive_argument("rebound_ratio", self.rebound_ratio)
        nonnegative_argument("spring_progression", self.spring_progression, "1/m²")
        positive_argument("bump_stop_clearance", self.bump_stop_clearance, "m")
        nonnegative_argument("bump_stop_stiffness", self.bump_stop_stiffness, "N/m")


@dataclass(frozen=True)
class _Layout:
    coordinates: tuple[str, ...]
    velocities: tuple[str, ...]
    accelerations: tuple[str, ...]
    inertia: tuple[float, ...]
    geometry: np.ndarray  # G: z_s = Gᵀ p, body loads G f
    suffixes: tuple[str, ...]
    corners: tuple  # per corner: unsprung_mass, spring_stiffness, damping, tire_stiffness
    anti_roll_bars: tuple[tuple[int, int, float, float], ...] = ()  # (left, right, k, track)


def _require_undamped(corners, owner: str) -> None:
    for corner in corners:
        if corner.tire_damping != 0.0:
            raise ParameterError(
                f"{owner}: tire_damping must be 0 (the road input is a displacement); got "
                f"{corner.tire_damping!r}"
            )


class _RidePlant(Plant):
    """Shared equations of the ride plants; subclasses provide ``_layout``."""

    nonlinearity: SuspensionNonlinearity

    @functools.cached_property
    def _layout(self) -> _Layout:
        raise NotImplementedError

    def _names(self, base: str) -> tuple[str, ...]:
        return corner_signal_names(base, self._layout.suffixes)

    @functools.cached_property
    def state_names(self) -> tuple[str, ...]:
        layout = self._layout
        return (*layout.coordinates, *self._names("wheel_displacement"), *layout.velocities,
                *self._names("wheel_velocity"))

    @functools.cached_property
    def input_names(self) -> tuple[str, ...]:
        return (*self._names("road_displacement"), *self._names("actuator_force"))

    def declared_input_roles(self) -> dict[str, str]:
        """The road acts under each wheel; the actuator forces are commanded."""
        return {**dict.fromkeys(self._names("road_displacement"), MEASURED_DISTURBANCE),
                **dict.fromkeys(self._names("actuator_force"), CONTROL_INPUT)}

    @functools.cached_property
    def output_names(self) -> tuple[str, ...]:
        names = list(self._layout.accelerations)
        for base in CORNER_OUTPUTS:
            if base != "body_velocity" or self._layout.accelerations:  # quarter car: a state
                names += self._names(base)
        return tuple(names + list(self.state_names))

    @functools.cached_property
    def static_tire_loads(self) -> np.ndarray:
        """Static load of each tyre [N]: the body weight by the lever rule plus the wheel's."""
        layout = self._layout
        weight = np.zeros(len(layout.coordinates))
        weight[0] = layout.inertia[0] * GRAVITY  # the first coordinate is heave (row of ones in G)
        body_share = np.linalg.pinv(layout.geometry) @ weight
        return body_share + np.array([c.unsprung_mass for c in layout.corners]) * GRAVITY

    def equations(self, x, u):
        layout, nl = self._layout, self.nonlinearity
        g = layout.geometry
        p = [getattr(x, n) for n in layout.coordinates]
        p_dot = [getattr(x, n) for n in layout.velocities]
        z_u = [getattr(x, n) for n in self._names("wheel_displacement")]
        z_u_dot = [getattr(x, n) for n in self._names("wheel_velocity")]
        z_r = [getattr(u, n) for n in self._names("road_displacement")]
        actuator = [getattr(u, n) for n in self._names("actuator_force")]
        n_corner = len(layout.corners)
        body_height = [sum(g[j, i] * p[j] for j in range(len(p))) for i in range(n_corner)]
        body_rate = [sum(g[j, i] * p_dot[j] for j in range(len(p))) for i in range(n_corner)]
        travel = [body_height[i] - z_u[i] for i in range(n_corner)]
        rate = [body_rate[i] - z_u_dot[i] for i in range(n_corner)]

        force = []
        for i, corner in enumerate(layout.corners):
            damping = bk.where(rate[i] > 0, nl.rebound_ratio * corner.damping, corner.damping)
            stops = nl.bump_stop_stiffness * (
                bk.maximum(travel[i] - nl.bump_stop_clearance, 0.0)
                - bk.maximum(-travel[i] - nl.bump_stop_clearance, 0.0)
            )
            spring = corner.spring_stiffness * travel[i] * (
                1.0 + nl.spring_progression * travel[i] ** 2)
            force.append(-spring - damping * rate[i] - stops + actuator[i])
        for left, right, stiffness, track in layout.anti_roll_bars:
            twist_force = stiffness / track**2 * (travel[left] - travel[right])
            force[left] -= twist_force
            force[right] += twist_force

        statics = self.static_tire_loads
        tire = [bk.maximum(c.tire_stiffness * (z_r[i] - z_u[i]), -statics[i])
                for i, c in enumerate(layout.corners)]
        body_acceleration = [sum(g[j, i] * force[i] for i in range(n_corner)) / layout.inertia[j]
                             for j in range(len(p))]
        derivatives, outputs = {}, {}
        for j, name in enumerate(layout.coordinates):
            derivatives[name] = p_dot[j]
            derivatives[layout.velocities[j]] = body_acceleration[j]
        for j, name in enumerate(layout.accelerations):
            outputs[name] = body_acceleration[j]
        names = {base: self._names(base) for base in ("wheel_displacement", "wheel_velocity",
                                                       *CORNER_OUTPUTS)}
        for i, corner in enumerate(layout.corners):
            derivatives[names["wheel_displacement"][i]] = z_u_dot[i]
            derivatives[names["wheel_velocity"][i]] = (tire[i] - force[i]) / corner.unsprung_mass
            outputs[names["body_acceleration"][i]] = sum(
                g[j, i] * body_acceleration[j] for j in range(len(p)))
            outputs[names["suspension_travel"][i]] = travel[i]
            outputs[names["tire_deflection"][i]] = z_u[i] - z_r[i]
            outputs[names["dynamic_tire_force"][i]] = tire[i]
            outputs[names["suspension_velocity"][i]] = rate[i]
            outputs[names["body_velocity"][i]] = body_rate[i]
        for name in self.state_names:  # what a ride controller measures or estimates
            outputs[name] = getattr(x, name)
        return derivatives, outputs


@dataclass(frozen=True, kw_only=True)
class QuarterCar(_RidePlant):
    """Nonlinear quarter car (states, inputs and outputs as ``linear_models.quarter_car``).

    Parameters
    ----------
    params : QuarterCarParams
        The car.
    nonlinearity : SuspensionNonlinearity
        Bump stops, progressive rates, rebound damping.
    """

    params: QuarterCarParams = QuarterCarParams()
    nonlinearity: SuspensionNonlinearity = SuspensionNonlinearity()

    def __post_init__(self) -> None:
        instance_argument("params", self.params, QuarterCarParams)
        _require_undamped([self.params], "QuarterCarParams")

    @functools.cached_property
    def _layout(self) -> _Layout:
        return _Layout(("body_displacement",), ("body_velocity",), (), (self.params.sprung_mass,),
                       np.array([[1.0]]), (), (self.params,))


@dataclass(frozen=True, kw_only=True)
class HalfCar(_RidePlant):
    """Nonlinear half car in the pitch plane (signals as ``linear_models.half_car_pitch``).

    Parameters
    ----------
    params : HalfCarParams
        The car.
    nonlinearity : SuspensionNonlinearity
        Bump stops, progressive rates, rebound damping.
    """

    params: HalfCarParams
    nonlinearity: SuspensionNonlinearity = SuspensionNonlinearity()

    def __post_init__(self) -> None:
        instance_argument("params", self.params, HalfCarParams)
        _require_undamped([self.params.front, self.params.rear], "HalfCarParams")

    @functools.cached_property
    def _layout(self) -> _Layout:
        p, v = self.params, self.params.vehicle
        return _Layout(("heave", "pitch_angle"), ("heave_velocity", "pitch_rate"),
                       ("heave_acceleration", "pitch_acceleration"),
                       (p.sprung_mass, p.pitch_inertia), np.array([[1.0, 1.0], [-v.lf, v.lr]]),
                       ("front", "rear"), (p.front, p.rear))


@dataclass(frozen=True, kw_only=True)
class FullCar(_RidePlant):
    """Nonlinear 7-DOF full car with anti-roll bars (signals as ``linear_models.full_car``).

    Parameters
    ----------
    params : FullCarParams
        The car.
    nonlinearity : SuspensionNonlinearity
        Bump stops, progressive rates, rebound damping.
    """

    params: FullCarParams = FullCarParams()
    nonlinearity: SuspensionNonlinearity = SuspensionNonlinearity()

    def __post_init__(self) -> None:
        instance_argument("params", self.params, FullCarParams)
        _require_undamped([self.params.front, self.params.rear], "FullCarParams")

    @functools.cached_property
    def _layout(self) -> _Layout:
        p, v = self.params, self.params.vehicle
        half_f, half_r = v.track_front / 2, v.track_rear / 2
        geometry = np.array([[1.0, 1.0, 1.0, 1.0], [half_f, -half_f, half_r, -half_r],
                             [-v.lf, -v.lf, v.lr, v.lr]])
        index = {w: i for i, w in enumerate(WHEELS)}
        bars = ((index["fl"], index["fr"], p.anti_roll_bar_front, v.track_front),
                (index["rl"], index["rr"], p.anti_roll_bar_rear, v.track_rear))
        return _Layout(("heave", "roll_angle", "pitch_angle"),
                       ("heave_velocity", "roll_rate", "pitch_rate"),
                       ("heave_acceleration", "roll_acceleration", "pitch_acceleration"),
                       (v.sprung_mass, v.roll_inertia, v.pitch_inertia), geometry, WHEELS,
                       (p.front, p.front, p.rear, p.rear), bars)
