"""Reference models for yaw-stability control: desired yaw rate and desired side slip.

The driver's intention is the steady-state response of the linear bicycle model to the front
steer angle, reached with a first-order lag (lecture slide 136):

    τ ẋ_d = −x_d + G(v_x) δ_f,     G = v_x / (L + K v_x²)  for the yaw rate,
                                   G = (l_r − l_f m v_x² / (L C_r)) / (L + K v_x²)  for β.

What the road can give bounds it: |r_d| <= k μ g / v_x, since a_y = v_x r cannot exceed μ g
in steady state, with k = 0.85 the margin that leaves for β̇ (lecture slide 108; the one factor
ESC's own reference uses too); |β_d| <= atan(0.02 μ g) (Rajamani's rule for the side slip a
driver still controls). A linear model cannot saturate, so the bound travels with the model in
:class:`ReferenceModel` and a controller applies it with :meth:`ReferenceModel.limit`.

References
----------
Lecture note #2, slide 136. Rajamani, *Vehicle Dynamics and Control*, 2nd ed., 2012,
sec. 8.4–8.5 (Rajamani bounds r_d by 0.85 μ g / v_x, a 15 % margin that can be put into μ).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import control
import numpy as np
from numpy.typing import ArrayLike

from linear_models.signals import named_state_space
from vdc.conventions import GRAVITY
from vdc.cornering import side_slip_gain, yaw_rate_gain
from vdc.errors import ParameterError
from vdc.params import VehicleParams
from vdc.validation import instance_argument, positive_argument

__all__ = ["SIDE_SLIP_BOUND_FACTOR", "YAW_RATE_BOUND_FACTOR", "ReferenceModel",
           "reference_side_slip", "reference_yaw_rate"]

YAW_RATE_BOUND_FACTOR = 0.85
"""k of the yaw-rate reference bound k μ g / v_x (lecture slide 108: 15 % left to β̇)."""

SIDE_SLIP_BOUND_FACTOR = 0.02
"""[s²/m] in β_max = atan(0.02 μ g) (Rajamani 2012, sec. 8.5)."""

DEFAULT_TIME_CONSTANT = 0.1
"""[s] A first-order lag close to the yaw-rate rise time of a passenger car at highway speed."""


@dataclass(frozen=True)
class ReferenceModel:
    """A first-order reference filter and the bound that the road puts on its output.

    Attributes
    ----------
    model : control.StateSpace
        τ ẋ_d = −x_d + G δ_f; input ``steer_front``, state and output ``<tracked>_reference``.
    tracked_output : str
        The plant output this reference is for (``yaw_rate`` or ``side_slip``).
    gain : float
        Steady-state gain G from δ_f.
    time_constant : float
        τ [s].
    bound : float
        Largest |x_d| the road allows (``inf`` when μ was not given).
    """

    model: control.StateSpace
    tracked_output: str
    gain: float
    time_constant: float
    bound: float

    @property
    def output_name(self) -> str:
        """Name of the reference signal, ``<tracked_output>_reference``."""
        return f"{self.tracked_output}_reference"

    def limit(self, value: ArrayLike) -> np.ndarray:
        """The reference clipped to ±``bound``.

        Parameters
        ----------
        value : array_like
            The reference.
        """
        return np.clip(np.asarray(value, dtype=float), -self.bound, self.bound)

    def steady_state(self, steer_front: ArrayLike) -> np.ndarray:
        """Bounded steady-state reference for a constant front steer angle δ_f [rad].

        Parameters
        ----------
        steer_front : array_like
            δ_f [rad].
        """
        return self.limit(self.gain * np.asarray(steer_front, dtype=float))


def _first_order(tracked: str, gain: float, tau: float, bound: float) -> ReferenceModel:
    name = f"{tracked}_reference"
    model = named_state_space(
        [[-1.0 / tau]], [[gain / tau]], [[1.0]], [[0.0]],
        states=(name,), inputs=("steer_front",), outputs=(name,), name=name, controls=(),
    )
    return ReferenceModel(model, tracked, gain, tau, bound)


def _friction(mu: float | None) -> float | None:
    return None if mu is None else positive_argument("mu", mu)


def reference_yaw_rate(
    vehicle: VehicleParams, vx: float, tau: float = DEFAULT_TIME_CONSTANT,
    mu: float | None = None, bound_factor: float = YAW_RATE_BOUND_FACTOR,
) -> ReferenceModel:
    """Desired yaw rate r_d: the bicycle model's steady state, lagged by τ, bounded by
    k μ g / v_x.

    Parameters
    ----------
    vehicle : VehicleParams
    vx : float
        Forward speed v_x [m/s] > 0 (below the critical speed of an oversteering vehicle).
    tau : float
        Time constant τ [s] > 0.
    mu : float, optional
        Road friction coefficient μ > 0; without it the reference is unbounded.
    bound_factor : float
        k in (0, 1] [-] (default 0.85, as ESC's reference).

    Returns
    -------
    ReferenceModel
        ``model`` has input ``steer_front`` and state/output ``yaw_rate_reference`` [rad/s];
        ``bound`` is k μ g / v_x [rad/s] (:class:`controllers.LinearFilter` applies it).
    """
    instance_argument("vehicle", vehicle, VehicleParams)
    speed = positive_argument("vx", vx, "m/s")
    time_constant = positive_argument("tau", tau, "s")
    factor = positive_argument("bound_factor", bound_factor)
    if factor > 1.0:
        raise ParameterError(f"bound_factor must be in (0, 1] (the share of μ g / v_x the "
                             f"reference may ask); got {bound_factor!r}")
    friction = _friction(mu)
    bound = math.inf if friction is None else factor * friction * GRAVITY / speed
    return _first_order("yaw_rate", yaw_rate_gain(vehicle, speed), time_constant, bound)


def reference_side_slip(
    vehicle: VehicleParams, vx: float, tau: float = DEFAULT_TIME_CONSTANT,
    mu: float | None = None,
) -> ReferenceModel:
    """Desired side slip β_d: the bicycle model's steady state, lagged by τ.

    Parameters are those of :func:`reference_yaw_rate`; with μ the bound is
    atan(0.02 μ g) [rad]. Many ESC designs use β_d = 0 and keep |β| below the bound; this model
    gives the steady-state value a linear car would have.

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle.
    vx : float
        Speed [m/s].
    tau : float
        Time constant τ [s].
    mu : float, optional
        Road friction [-] for the bound.

    Returns
    -------
    ReferenceModel
        ``model`` has input ``steer_front`` and state/output ``side_slip_reference`` [rad].

    """
    instance_argument("vehicle", vehicle, VehicleParams)
    speed = positive_argument("vx", vx, "m/s")
    time_constant = positive_argument("tau", tau, "s")
    friction = _friction(mu)
    bound = (
        math.inf if friction is None
        else math.atan(SIDE_SLIP_BOUND_FACTOR * friction * GRAVITY)
    )
    return _first_order("side_slip", side_slip_gain(vehicle, speed), time_constant, bound)
