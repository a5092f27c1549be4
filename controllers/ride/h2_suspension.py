"""The H2 active suspension: LQR on the road-velocity model of a quarter, half or full car.

With the road velocity white (:mod:`linear_models.road_noise`), minimising

    J = E[ Σ_c ( q_a z̈_s,c² + q_d (z_s − z_u)_c² + q_e (z_u − z_r)_c² + r u_c² ) ]

over state feedback u = −K x is the classical comfort / travel / road-holding trade-off
(Hrovat 1997): an LQR on output weights, whose cross term comes from the body accelerations'
direct dependence on u. Every state of the design model (travels, tyre deflections, body and
wheel velocities) is an output of the nonlinear ride plants, so the gain closes around them by
name (:class:`controllers.optimal.state_feedback.StateFeedback`, commands clipped to the
actuators' force). For the quarter car the design predicts each output's RMS on an ISO 8608
road (:meth:`H2Suspension.predicted_rms`), which the nonlinear plant reproduces while no limit
is reached (tests: within 5 %).

**Frequency-weighted comfort** (``comfort="wk"``, quarter car): the body acceleration is
weighted through the ISO 2631-1 W_k filter, whose eight states join the design model; the
controller is then the filter run on the measured body acceleration
(:class:`controllers.reference.linear_filter.LinearFilter`, publishing ``wk_filter_<i>``)
followed by the state feedback on the car's and the filter's states (:meth:`controllers`).
The comfort the passengers feel is bought where W_k counts (4–8 Hz), not spent on the body
mode's 1 Hz, which W_k halves. Sample it at 0.5 ms or faster: the filter sees the actuator's
direct effect on the acceleration one sample late, which at 1 ms costs about 6 % of the
predicted W_k RMS (measured; 0.4 % at 0.5 ms).

**The road's warp.** On four wheels the travels and tyre deflections are eight coordinates for
seven degrees of freedom: their combination w ᵀ(d + e), w the corner pattern no body motion
makes (+ − − + , the road's warp), only integrates the road's warp velocity. It is a mode at
zero that no force moves and that loads nothing the cost sees apart from its own drift, so the
design is made on the controllable part x_c = T_cᵀ x (T_c an orthonormal basis of the
controllable subspace) and applied as K = K_c T_cᵀ on the measured states. The design refuses
a model whose uncontrollable part is anything else than such modes at zero.

References
----------
Hrovat, "Survey of advanced suspension developments and related optimal control
applications", Automatica 33(10), 1997, sec. 3 and 5. Rajamani 2012, ch. 9. Kalman's
controllability decomposition: Hespanha, *Linear Systems Theory*, 2nd ed., 2018, ch. 12.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import control
import numpy as np
import scipy.linalg

import linear_models as lm
from controllers.optimal.lqr import LQRDesign, lqr
from controllers.optimal.state_feedback import StateFeedback
from controllers.reference.linear_filter import LinearFilter
from linear_models.road_noise import (
    iso8608_velocity_intensity,
    road_velocity_form,
    stationary_rms,
    wk_filter,
    wk_weighting,
)
from linear_models.signals import named_state_space
from vdc.errors import ConfigError, ParameterError
from vdc.params import FullCarParams, HalfCarParams, QuarterCarParams
from vdc.validation import choice_argument, nonnegative_argument, positive_argument

__all__ = ["DEFAULT_FORCE_WEIGHT", "DEFAULT_QUARTER_CAR", "DEFAULT_WEIGHTS", "H2Suspension",
           "default_weights", "h2_suspension"]

DEFAULT_WEIGHTS = {"body_acceleration": 1.0, "suspension_travel": 1.0 / 0.03**2,
                   "tire_deflection": 1.0 / 0.008**2}
"""q_a, q_d, q_e per corner: Bryson's rule on 1 m/s² of body acceleration, 30 mm of travel
and 8 mm of tyre deflection [1/unit²]."""
DEFAULT_FORCE_WEIGHT = 1e-8
"""r [1/N²]: 1 kN costs 0.01 (m/s²)². On four corners it is needed: the warp pattern of the
forces (+ − − +) moves no body acceleration, so the accelerations alone leave R singular."""
DEFAULT_QUARTER_CAR = QuarterCarParams()
"""The design quarter car when none is given."""
BUILDERS = {QuarterCarParams: lm.quarter_car, HalfCarParams: lm.half_car_pitch,
            FullCarParams: lm.full_car}
"""Parameter set → the linear ride model it is designed on."""
COMFORT_WEIGHTINGS = ("raw", "wk")
"""The body acceleration weighted as it is, or through ISO 2631-1 W_k."""
FILTER_STATE_UNIT = "m/s"
"""Unit of the W_k filter's states (its input, an acceleration, integrated once)."""
KRYLOV_TOLERANCE = 1e-9
"""Relative singular value below which a direction counts as uncontrollable."""


def default_weights(model: control.StateSpace) -> dict[str, float]:
    """:data:`DEFAULT_WEIGHTS` on every corner of ``model`` (by its output names).

    Parameters
    ----------
    model : control.StateSpace
        A ride model.
    """
    weights = {}
    for base, weight in DEFAULT_WEIGHTS.items():
        for name in model.output_labels:
            if name == base or name.startswith(base + "_"):
                weights[name] = weight
    return weights


@dataclass(frozen=True)
class H2Suspension:
    """An H2 (LQR) active-suspension design and the model it was designed on.

    Attributes
    ----------
    design : LQRDesign
        K over the states of ``model`` (its a, b: the controllable part, embedded).
    model : control.StateSpace
        :func:`linear_models.road_noise.road_velocity_form` of the design car (with the W_k
        filter's states for ``comfort="wk"``).
    comfort : {"raw", "wk"}
        How the body acceleration was weighted.
    """

    design: LQRDesign
    model: control.StateSpace
    comfort: str = "raw"

    def closed_loop(self) -> control.StateSpace:
        """The loop closed by u = −K x: inputs the road velocities; outputs the model's and
        the actuator forces."""
        m, k = self.model, self.design.gain
        inputs = list(m.input_labels)
        forces = [inputs.index(n) for n in self.design.input_names]
        roads = [i for i in range(len(inputs)) if i not in forces]
        a, b = np.asarray(m.A), np.asarray(m.B)
        c, d = np.asarray(m.C), np.asarray(m.D)
        return control.ss(
            a - b[:, forces] @ k, b[:, roads], np.vstack([c - d[:, forces] @ k, -k]),
            np.vstack([d[:, roads], np.zeros((len(forces), len(roads)))]),
            states=list(m.state_labels), inputs=[inputs[i] for i in roads],
            outputs=[*m.output_labels, *self.design.input_names],
            name=f"{m.name}_h2_closed_loop")

    def predicted_rms(self, road_class: str, speed: float) -> dict[str, float]:
        """Stationary RMS of every output of :meth:`closed_loop` (and the W_k-weighted body
        acceleration ``body_acceleration_wk``) on ISO 8608 ``road_class`` at ``speed`` [m/s].

        Quarter car only: on several wheels the rear wheel's road is the front's delayed,
        which a white-noise covariance does not describe.

        Parameters
        ----------
        road_class : str
            ISO 8608 class ``"A"`` to ``"H"``.
        speed : float
            Speed [m/s].
        """
        loop = self.closed_loop()
        if list(loop.input_labels) != ["road_velocity"]:
            raise ConfigError("predicted_rms is for the quarter car: on several wheels the "
                              "rear road is the front road delayed, not an independent noise")
        intensity = iso8608_velocity_intensity(road_class, speed)
        weighted = loop if self.comfort == "wk" else wk_weighting(loop)
        return stationary_rms(weighted, {"road_velocity": intensity})

    def controller(self, dt: float = 0.001, max_force: float = 3000.0) -> StateFeedback:
        """The run-time state feedback, each command clipped to ±``max_force`` [N] (a
        ``comfort="wk"`` design needs its filter too: :meth:`controllers`).

        Parameters
        ----------
        dt : float
            Sample time [s].
        max_force : float
            Force limit [N].
        """
        if self.comfort == "wk":
            raise ConfigError("a comfort='wk' design feeds back the W_k filter's states: use "
                              "controllers(), which runs the filter before the feedback")
        return self._feedback(dt, max_force)

    def controllers(self, dt: float = 0.001, max_force: float = 3000.0) -> dict[str, object]:
        """The run-time controllers in order: the W_k filter (``comfort="wk"``), then the
        state feedback (:meth:`controller`).

        Parameters
        ----------
        dt : float
            Sample time [s].
        max_force : float
            Force limit [N].
        """
        feedback = {"h2": self._feedback(dt, max_force)}
        if self.comfort != "wk":
            return feedback
        weighting = wk_filter("body_acceleration")
        units = dict.fromkeys(weighting.output_labels, FILTER_STATE_UNIT)
        units["body_acceleration_wk"] = "m/s²"
        return {"wk_filter": LinearFilter(weighting, dt=dt, signal_units=units), **feedback}

    def _feedback(self, dt: float, max_force: float) -> StateFeedback:
        positive_argument("max_force", max_force, "N")
        return StateFeedback(self.design, dt=dt, limits=dict.fromkeys(
            self.design.input_names, (-max_force, max_force)))


def h2_suspension(params: QuarterCarParams | HalfCarParams | FullCarParams = DEFAULT_QUARTER_CAR,
                  *, weights: Mapping[str, float] | None = None,
                  force_weight: float = DEFAULT_FORCE_WEIGHT,
                  comfort: str = "raw") -> H2Suspension:
    """Design the H2 active suspension of a quarter, half (pitch plane) or full car.

    Parameters
    ----------
    params : QuarterCarParams, HalfCarParams or FullCarParams
        The design car.
    weights : mapping, optional
        ``{output: weight}`` on outputs of the road-velocity model (body accelerations,
        travels, tyre deflections, dynamic tyre forces, ...); default
        :func:`default_weights`.
    force_weight : float
        r on each u² [1/N²] beyond the body accelerations' own (:data:`DEFAULT_FORCE_WEIGHT`).
    comfort : {"raw", "wk"}
        ``"wk"``: the body acceleration weighted through W_k (module text; quarter car), its
        weight given to ``body_acceleration_wk``.

    Raises
    ------
    ConfigError
        A weight on an output the model does not have (with the nearest name).
    """
    builder = BUILDERS.get(type(params))
    if builder is None:
        raise TypeError("params must be a QuarterCarParams, HalfCarParams or FullCarParams; "
                        f"got {type(params).__name__}")
    nonnegative_argument("force_weight", force_weight, "1/N²")
    choice_argument("comfort", comfort, COMFORT_WEIGHTINGS)
    model = road_velocity_form(builder(params))
    weights = default_weights(model) if weights is None else dict(weights)
    if comfort == "wk":
        if builder is not lm.quarter_car:
            raise ConfigError("comfort='wk' weights the quarter car's body_acceleration; for "
                              "several corners weight their accelerations as they are")
        model = wk_weighting(model, "body_acceleration")
        if "body_acceleration" in weights:
            weights["body_acceleration_wk"] = weights.pop("body_acceleration")
    design = _design_on_controllable_part(model, weights, force_weight)
    return H2Suspension(design, model, comfort)


def _design_on_controllable_part(model: control.StateSpace, weights: dict[str, float],
                                 force_weight: float) -> LQRDesign:
    """The LQR of ``model`` made on its controllable part and applied to all its states
    (module text: the road's warp)."""
    controls = lm.control_inputs(model)
    force_weights = dict.fromkeys(controls, force_weight)
    a = np.asarray(model.A, float)
    columns = [list(model.input_labels).index(n) for n in controls]
    basis = _controllable_basis(a, np.asarray(model.B, float)[:, columns])
    if basis.shape[1] == a.shape[0]:  # quarter and half cars: all of it
        return lqr(model, input_weights=force_weights, output_weights=weights)
    rest = scipy.linalg.null_space(basis.T)
    quotient = np.linalg.eigvals(rest.T @ a @ rest)
    if np.abs(quotient).max() > 1e-9 * max(1.0, np.abs(a).max()):
        raise ParameterError(f"{model.name!r} has uncontrollable modes other than the road's "
                             f"warp: eigenvalues {np.round(quotient, 6)}")
    reduced = named_state_space(
        basis.T @ a @ basis, basis.T @ np.asarray(model.B, float),
        np.asarray(model.C, float) @ basis, np.asarray(model.D, float),
        states=[f"controllable_{i + 1}" for i in range(basis.shape[1])],
        inputs=tuple(model.input_labels), outputs=tuple(model.output_labels),
        name=f"{model.name}_controllable", controls=controls)
    part = lqr(reduced, input_weights=force_weights, output_weights=weights)
    return LQRDesign(  # x_c = Tᵀ x
        part.gain @ basis.T, basis @ part.riccati @ basis.T,
        basis @ part.state_weight @ basis.T, part.input_weight, part.closed_loop_poles,
        tuple(model.state_labels), part.input_names, basis @ part.a @ basis.T,
        basis @ part.b, part.dt, basis @ part.cross_weight)


def _controllable_basis(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Orthonormal basis of the controllable subspace span(B, AB, A²B, …), by orthogonal
    Krylov steps on A/‖A‖ (the subspace is the same, the steps stay well conditioned)."""
    scaled = a / max(np.linalg.norm(a, 2), np.finfo(float).tiny)
    basis = scipy.linalg.orth(b, rcond=KRYLOV_TOLERANCE)
    while True:
        grown = scipy.linalg.orth(np.hstack([basis, scaled @ basis]), rcond=KRYLOV_TOLERANCE)
        if grown.shape[1] == basis.shape[1]:
            return grown
        basis = grown
