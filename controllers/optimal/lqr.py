"""Linear-quadratic regulator design on named state-space models.

Continuous time (``model.dt == 0``): minimise J = ∫ (xᵀQx + uᵀRu) dt; S solves the algebraic
Riccati equation

    AᵀS + SA − SBR⁻¹BᵀS + Q = 0,        K = R⁻¹BᵀS,

discrete time (``dt > 0``): J = Σ (xᵀQx + uᵀRu) and

    S = AᵀSA − AᵀSB (R + BᵀSB)⁻¹ BᵀSA + Q,      K = (R + BᵀSB)⁻¹ BᵀSA,

with u = −K x. Weights are given per signal name or as matrices; Q ⪰ 0, R ≻ 0, (A, B)
stabilisable and (A, Q) detectable are checked before solving

Weights on **outputs** z = C_z x + D_z u (``output_weights``, what suspension design needs:
body acceleration, travel, tyre deflection) add to the state and input weights and give a cross
term N (J = ∫ xᵀQx + 2xᵀNu + uᵀRu dt):

    Q ← Q + C_zᵀ W C_z,     N = C_zᵀ W D_z,     R ← R + D_zᵀ W D_z,

and the Riccati equation and the gain become AᵀS + SA − (SB + N)R⁻¹(BᵀS + Nᵀ) + Q = 0,
K = R⁻¹(BᵀS + Nᵀ) (discrete: K = (R + BᵀSB)⁻¹(BᵀSA + Nᵀ)). Detectability is then checked on
(A − BR⁻¹Nᵀ, Q − NR⁻¹Nᵀ), the pair the cross term leaves
(:mod:`controllers.optimal.design_checks`). The design only uses the model's control inputs
(:func:`linear_models.control_inputs`, e.g. ``yaw_moment``) unless told otherwise: the driver's
steer is a disturbance, not something the regulator may choose.

Integral action and reference tracking come from the model: design on
:func:`linear_models.augment_with_reference` and the states ``<x>_reference`` and
``<x>_error_integral`` get gains like any other
(:class:`controllers.optimal.state_feedback.StateFeedback`
rebuilds them at run time).

References
----------
Anderson & Moore, *Optimal Control: Linear Quadratic Methods*, 1990, ch. 3 and 6 (the return
difference |1 + K(jωI − A)⁻¹B| ≥ 1 of a single-input LQR: gain margin [1/2, ∞), phase
margin ≥ 60°). Rajamani 2012, sec. 8.6 (LQR yaw control).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import control
import numpy as np
import scipy.linalg

from controllers.optimal.design_checks import (
    require_detectable,
    require_stabilizable,
    unstable_modes,
    weight_matrix,
)
from linear_models import control_inputs
from vdc.errors import ConfigError, ParameterError, SolverError, did_you_mean

__all__ = ["LQRDesign", "lqr", "output_weight_terms", "select_inputs"]


@dataclass(frozen=True)
class LQRDesign:
    """A state-feedback gain u = −K x and what it came from.

    Attributes
    ----------
    gain : numpy.ndarray
        K, shape (inputs, states).
    riccati : numpy.ndarray
        S, the stabilising solution of the Riccati equation.
    state_weight, input_weight : numpy.ndarray
        Q and R.
    closed_loop_poles : numpy.ndarray
        Eigenvalues of A − BK.
    state_names, input_names : tuple of str
    a, b : numpy.ndarray
        The model matrices for the designed inputs.
    dt : float
        0 for continuous, the sample time [s] for discrete designs.
    """

    gain: np.ndarray
    riccati: np.ndarray
    state_weight: np.ndarray
    input_weight: np.ndarray
    closed_loop_poles: np.ndarray
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    a: np.ndarray
    b: np.ndarray
    dt: float
    cross_weight: np.ndarray | None = None
    """N of the cost's cross term 2xᵀNu (from output weights), ``None`` for none."""

    def riccati_residual(self) -> float:
        """Riccati residual relative to the size of its terms (Frobenius norms).

        Continuous: ‖AᵀS + SA − SBR⁻¹BᵀS + Q‖ / (‖AᵀS‖ + ‖SA‖ + ‖SBR⁻¹BᵀS‖ + ‖Q‖);
        discrete: ‖AᵀSA − AᵀSB(R + BᵀSB)⁻¹BᵀSA + Q − S‖ over the sum of the four terms' norms.
        Round-off makes each term wrong by about machine ε times its own size, so this ratio
        is ≈ 1e-15 for a good solve whatever the scale of A, Q and S (an absolute residual, or
        one relative to ‖S‖ alone, grows with ‖A‖ and the gains).
        """
        a, b, s, q, r = self.a, self.b, self.riccati, self.state_weight, self.input_weight
        n = np.zeros(b.shape) if self.cross_weight is None else self.cross_weight
        if self.dt == 0:
            coupling = b.T @ s + n.T
            terms = (a.T @ s, s @ a, -(coupling.T @ np.linalg.solve(r, coupling)), q)
        else:
            coupling = b.T @ s @ a + n.T
            terms = (a.T @ s @ a, -(coupling.T @ np.linalg.solve(r + b.T @ s @ b, coupling)),
                     q, -s)
        scale = sum(np.linalg.norm(term) for term in terms)
        return float(np.linalg.norm(sum(terms)) / max(scale, np.finfo(float).tiny))

    def gain_for(self, input_name: str) -> dict[str, float]:
        """One row of K by state name: the gains of input ``input_name``.

        Parameters
        ----------
        input_name : str
            The input.
        """
        if input_name not in self.input_names:
            raise ConfigError(f"{input_name!r} is not a designed input; they are "
                              f"{self.input_names}.{did_you_mean(input_name, self.input_names)}")
        row = self.gain[self.input_names.index(input_name)]
        return dict(zip(self.state_names, map(float, row), strict=True))


def select_inputs(model: control.StateSpace, inputs: Sequence[str] | None) -> tuple[str, ...]:
    """The inputs a design may use: ``inputs`` checked by name, or the control inputs the
    model declares (every input of a model that declares no roles).

    Parameters
    ----------
    model : control.StateSpace
        The model.
    inputs : sequence of str or None
        The inputs asked for.
    """
    labels = tuple(model.input_labels)
    if inputs is None:
        chosen = control_inputs(model)
        if not chosen:
            raise ConfigError(f"model {model.name!r} declares no control input (its inputs "
                              f"{labels} are disturbances); name the inputs to design for "
                              "with inputs=")
    else:
        chosen = (inputs,) if isinstance(inputs, str) else tuple(inputs)
        for name in chosen:
            if name not in labels:
                raise ConfigError(f"input {name!r} is not an input of {model.name!r}; it has "
                                  f"{labels}.{did_you_mean(name, labels)}")
        if not chosen:
            raise ConfigError("inputs must name at least one model input")
    return chosen


def model_matrices(model: control.StateSpace, inputs: Sequence[str]):
    """(A, B) of a named model restricted to ``inputs``, and its state names."""
    if not isinstance(model, control.StateSpace):
        raise TypeError(f"model must be a control.StateSpace; got {type(model).__name__}")
    columns = [list(model.input_labels).index(name) for name in inputs]
    a = np.asarray(model.A, dtype=float)
    b = np.asarray(model.B, dtype=float)[:, columns]
    return a, b, tuple(model.state_labels)


def output_weight_terms(model: control.StateSpace, output_weights: Mapping[str, float],
                        inputs: Sequence[str]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(C_zᵀWC_z, C_zᵀWD_z, D_zᵀWD_z) of ``{output name: weight}`` over the designed
    ``inputs`` (module docstring). A weight on an output that does not exist is a ConfigError
    naming the nearest one; a negative weight is a ParameterError.

    Parameters
    ----------
    model : control.StateSpace
        The model.
    output_weights : mapping of str to float
        Output → weight.
    inputs : sequence of str
        The designed inputs.
    """
    labels = tuple(model.output_labels)
    if not isinstance(output_weights, Mapping) or not output_weights:
        raise ConfigError("output_weights must map output names to weights, e.g. "
                          "{'body_acceleration': 1.0}; got " f"{output_weights!r:.60}")
    rows = []
    for name in output_weights:
        if name not in labels:
            raise ConfigError(f"output_weights weights {name!r}, which is not an output of "
                              f"{model.name!r}; it has {labels}.{did_you_mean(name, labels)}")
        rows.append(labels.index(name))
    weights = np.array([float(v) for v in output_weights.values()])
    if not np.all(np.isfinite(weights)) or np.any(weights < 0):
        raise ParameterError(f"output weights must be finite and >= 0; got {dict(output_weights)}")
    columns = [list(model.input_labels).index(name) for name in inputs]
    c = np.asarray(model.C, dtype=float)[rows]
    d = np.asarray(model.D, dtype=float)[np.ix_(rows, columns)]
    w = np.diag(weights)
    return c.T @ w @ c, c.T @ w @ d, d.T @ w @ d


def lqr(
    model: control.StateSpace, state_weights=None, input_weights=None, *,
    inputs: Sequence[str] | None = None, output_weights: Mapping[str, float] | None = None,
) -> LQRDesign:
    """Design an LQR gain for a continuous or discrete named model.

    Parameters
    ----------
    model : control.StateSpace
        Named model; continuous (``dt = 0``) or discrete (``dt > 0``).
    state_weights : mapping, array or None
        Q: ``{state name: weight}`` (diagonal, unnamed states 0), the diagonal, the full
        matrix, or None for the identity. Must be symmetric positive semi-definite.
    input_weights : mapping, array or None
        R over the designed inputs, the same forms; positive definite.
    inputs : sequence of str, optional
        The inputs the regulator commands; default the model's control inputs.
    output_weights : mapping, optional
        ``{output name: weight}`` on z = C_z x + D_z u (module docstring); with it, Q and R
        default to zero, and the total R must still be positive definite.

    Returns
    -------
    LQRDesign

    Raises
    ------
    ParameterError
        Q not symmetric PSD, R not PD or of the wrong size, (A, B) not stabilisable, (A, Q)
        not detectable: all before the Riccati solver runs.
    SolverError
        The solver's answer does not stabilise the loop (not expected after the checks).
    """
    chosen = select_inputs(model, inputs)
    a, b, states = model_matrices(model, chosen)
    dt = float(model.dt)
    if output_weights is None:
        q = weight_matrix("Q", state_weights, states, definite=False)
        r = weight_matrix("R", input_weights, chosen, definite=True)
        n = None
    else:
        q_z, n, r_z = output_weight_terms(model, output_weights, chosen)
        q = weight_matrix("Q", state_weights, states, definite=False, default=0.0) + q_z
        r = weight_matrix("R", input_weights, chosen, definite=False, default=0.0) + r_z
        r = weight_matrix("R (input weights plus D_zᵀWD_z of the output weights)", r, chosen,
                          definite=True)
    require_stabilizable(a, b, dt, states, chosen)
    if n is None:
        require_detectable(a, q, dt, states)
    else:  # the pair the cross term leaves (module docstring)
        coupling = np.linalg.solve(r, n.T)
        try:
            require_detectable(a - b @ coupling, q - n @ coupling, dt, states)
        except ParameterError as error:
            raise ParameterError(f"{error} With output weights this is the pair (A − BR⁻¹Nᵀ, "
                                 "Q − NR⁻¹Nᵀ): what the cost still sees once the inputs cancel "
                                 "what they can of the weighted outputs.") from None
    try:
        if dt == 0:
            s = scipy.linalg.solve_continuous_are(a, b, q, r, s=n)
            gain = np.linalg.solve(r, b.T @ s + (0 if n is None else n.T))
        else:
            s = scipy.linalg.solve_discrete_are(a, b, q, r, s=n)
            gain = np.linalg.solve(r + b.T @ s @ b, b.T @ s @ a + (0 if n is None else n.T))
    except (np.linalg.LinAlgError, ValueError) as error:
        raise SolverError(f"Riccati solver failed: {error}", status=str(error)) from error
    poles = np.linalg.eigvals(a - b @ gain)
    if unstable_modes(a - b @ gain, dt):
        raise SolverError(f"LQR closed loop is not stable; poles {np.round(poles, 6)}",
                          status="unstable")
    return LQRDesign(gain, 0.5 * (s + s.T), q, r, poles, states, chosen, a, b, dt, n)
