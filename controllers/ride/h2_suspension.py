"""The H2 active suspension of the quarter car: LQR on the road-velocity model.

With the road velocity white (:mod:`linear_models.road_noise`), minimising

    J = E[ q_a z̈_s² + q_d (z_s − z_u)² + q_e (z_u − z_r)² + r u² ]

over state feedback u = −K x is the classical comfort / travel / road-holding trade-off
(Hrovat 1997): an LQR on output weights, whose cross term comes from the body acceleration's
direct dependence on u. Every state of the design model (travel, tyre deflection, body and
wheel velocity) is an output of :class:`vdc.plants.QuarterCar`, so the gain closes around the
nonlinear plant by name (:class:`controllers.optimal.state_feedback.StateFeedback`, commands
clipped to the actuator's force). The design predicts each output's RMS on an ISO 8608 road
(:meth:`H2Suspension.predicted_rms`), which the nonlinear plant reproduces while no limit is
reached (tests: within 5 %).

References
----------
Hrovat, "Survey of advanced suspension developments and related optimal control
applications", Automatica 33(10), 1997, sec. 3. Rajamani 2012, ch. 9.
"""

from __future__ import annotations

from dataclasses import dataclass

import control
import numpy as np

from controllers.optimal.lqr import LQRDesign, lqr
from controllers.optimal.state_feedback import StateFeedback
from linear_models.road_noise import (
    iso8608_velocity_intensity,
    quarter_car_road_velocity,
    stationary_rms,
    wk_weighting,
)
from vdc.params import QuarterCarParams
from vdc.validation import instance_argument, nonnegative_argument, positive_argument

__all__ = ["DEFAULT_WEIGHTS", "H2Suspension", "h2_suspension"]

DEFAULT_WEIGHTS = {"body_acceleration": 1.0, "suspension_travel": 1.0 / 0.03**2,
                   "tire_deflection": 1.0 / 0.008**2}
"""q_a, q_d, q_e: Bryson's rule on 1 m/s² of body acceleration, 30 mm of travel and 8 mm of
tyre deflection [1/unit²]."""


@dataclass(frozen=True)
class H2Suspension:
    """An H2 (LQR) active-suspension design and the model it was designed on.

    Attributes
    ----------
    design : LQRDesign
        K over the states of ``model``.
    model : control.StateSpace
        :func:`linear_models.road_noise.quarter_car_road_velocity` of the design parameters.
    """

    design: LQRDesign
    model: control.StateSpace

    def closed_loop(self) -> control.StateSpace:
        """The loop closed by u = −K x: input ``road_velocity``; outputs the model's and
        ``actuator_force``."""
        m, k = self.model, self.design.gain
        inputs = list(m.input_labels)
        road, force = inputs.index("road_velocity"), inputs.index("actuator_force")
        a, b = np.asarray(m.A), np.asarray(m.B)
        c, d = np.asarray(m.C), np.asarray(m.D)
        return control.ss(
            a - b[:, [force]] @ k, b[:, [road]], np.vstack([c - d[:, [force]] @ k, -k]),
            np.vstack([d[:, [road]], [[0.0]]]), states=list(m.state_labels),
            inputs=["road_velocity"], outputs=[*m.output_labels, "actuator_force"],
            name="h2_suspension_closed_loop")

    def predicted_rms(self, road_class: str, speed: float) -> dict[str, float]:
        """Stationary RMS of every output of :meth:`closed_loop` (and the W_k-weighted body
        acceleration ``body_acceleration_wk``) on ISO 8608 ``road_class`` at ``speed`` [m/s]."""
        intensity = iso8608_velocity_intensity(road_class, speed)
        return stationary_rms(wk_weighting(self.closed_loop()), {"road_velocity": intensity})

    def controller(self, dt: float = 0.001, max_force: float = 3000.0) -> StateFeedback:
        """The run-time state feedback, its command clipped to ±``max_force`` [N]."""
        positive_argument("max_force", max_force, "N")
        return StateFeedback(self.design, dt=dt,
                             limits={"actuator_force": (-max_force, max_force)})


DEFAULT_QUARTER_CAR = QuarterCarParams()
"""The design quarter car when none is given."""


def h2_suspension(params: QuarterCarParams = DEFAULT_QUARTER_CAR, *,
                  weights: dict[str, float] | None = None,
                  force_weight: float = 0.0) -> H2Suspension:
    """Design the H2 active suspension of a quarter car.

    Parameters
    ----------
    params : QuarterCarParams
        The design quarter car.
    weights : mapping, optional
        ``{output: weight}`` on outputs of the road-velocity model
        (``body_acceleration``, ``suspension_travel``, ``tire_deflection``,
        ``dynamic_tire_force``, ``suspension_velocity``, ...); default
        :data:`DEFAULT_WEIGHTS`.
    force_weight : float
        r on u² [1/N²] beyond the body acceleration's own (which makes R > 0 already).

    Raises
    ------
    ConfigError
        A weight on an output the model does not have (with the nearest name).
    """
    instance_argument("params", params, QuarterCarParams)
    nonnegative_argument("force_weight", force_weight, "1/N²")
    model = quarter_car_road_velocity(params)
    design = lqr(model, input_weights={"actuator_force": force_weight},
                 output_weights=dict(DEFAULT_WEIGHTS if weights is None else weights))
    return H2Suspension(design, model)
