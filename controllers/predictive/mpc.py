"""Linear MPC on OSQP: sparse formulation built once, per step only bounds and linear cost.

For a discrete model x_{k+1} = A x_k + B u_k + E d_k (d: the model's non-control inputs,
measured and held over the horizon, previewed sample by sample, or unmeasured and taken as
zero) the problem solved each sample is

    min  Σ_{k=0}^{N−1} [ (x_k − x̄_k)ᵀ Q (x_k − x̄_k) + (u_k − ū_k)ᵀ R (u_k − ū_k) ]
         + (x_N − x̄_N)ᵀ P (x_N − x̄_N) + Σ_k (ρ₂ ‖s_k‖² + ρ₁ 1ᵀ s_k)
    s.t. x_0 = x̂,   x_{k+1} = A x_k + B u_k + E d,
         u_min ≤ u_k ≤ u_max,   Δu_min ≤ u_k − u_{k−1} ≤ Δu_max   (u_{−1}: last applied),
         x_min − s_k ≤ x_k ≤ x_max + s_k,  s_k ≥ 0   (soft state bounds, k = 1..N),

over z = (x_0 … x_N, u_0 … u_{N−1}, s_1 … s_N). Weights on outputs z_k = C x_k + D u_k add
to Q and R and give the cross term 2 x_kᵀ N u_k, as in :func:`controllers.optimal.lqr.lqr`.
P is the DARE solution by default, so with no
active constraint the first move equals the infinite-horizon DLQR move. The measurement x̂,
the disturbance and u_{−1} enter only through the constraint bounds and the references only
through the linear cost, so OSQP's P and A never change: ``setup`` once, then
``update(q=, l=, u=)`` and a warm-started ``solve`` per step.

Fallback (docs/optimal_control.md): a solve whose status is not ``solved`` never reaches the
plant. The controller applies the previous solved plan shifted by the samples since it was computed,
while one remains; after that, the saturated DLQR move (clipped to the input bounds). Each
step's status and the source of the applied input are kept in :attr:`LinearMPC.log`.

References
----------
Rawlings, Mayne & Diehl, *Model Predictive Control*, 2nd ed., 2017, ch. 1–2; Stellato et al.,
"OSQP: an operator splitting solver for quadratic programs", Math. Prog. Comp. 2020 (the
MPC example of the OSQP documentation uses the same sparse structure).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from time import perf_counter

import control
import numpy as np
import scipy.sparse as sparse

from controllers.optimal.design_checks import weight_matrix
from controllers.optimal.lqr import lqr, model_matrices, select_inputs
from controllers.optimal.state_feedback import signal_value
from controllers.predictive.horizon_inputs import (
    bounds_by_name,
    trajectory,
    vector,
)
from controllers.predictive.mpc_qp import CondensedQP, MPCProblem, SparseQP
from controllers.predictive.osqp_session import OSQPSession
from controllers.predictive.runtime import (
    DEFAULT_SLACK_WEIGHTS,
    PlanMemory,
    PredictiveController,
    PredictiveSolution,
    StepRecord,
    horizon_bounds,
)
from vdc.errors import ConfigError, ParameterError, did_you_mean
from vdc.validation import choice_argument

__all__ = ["LinearMPC", "MPCSolution", "StepRecord"]

SOLVER_TOLERANCES = {"sparse": 1e-7, "condensed": 1e-9}
"""OSQP eps_abs = eps_rel per formulation: both well below the 1e-6 agreement with DLQR that
the tests ask for. The condensed QP reaches 1e-9 in as many iterations as 1e-7 (measured); the
sparse one needs half again as many, so it stays at 1e-7."""
SOLVER_MAX_ITERATIONS = 4000
CHECK_TERMINATION = 5
"""Iterations between OSQP's convergence checks (default 25): small problems converge in tens.
Solution polishing stays off: it prints to stdout whenever no constraint is active."""
FORMULATIONS = {"sparse": SparseQP, "condensed": CondensedQP}


MPCSolution = PredictiveSolution
"""One solve of the linear MPC (:class:`controllers.predictive.runtime.PredictiveSolution`)."""


@dataclass
class LinearMPC(PredictiveController):
    """Linear MPC for a discrete named model (also a Controller: ``step(t, y, r)``).

    Parameters
    ----------
    model : control.StateSpace
        Discrete model (``dt > 0``; see :func:`linear_models.discretize`).
    horizon : int
        N, prediction steps.
    state_weights, input_weights :
        Q and R, by name or as matrices (see :func:`controllers.optimal.lqr.lqr`).
    terminal_weight : "dare", array or None
        P: the DARE solution (default), a matrix, or None for P = Q.
    inputs : sequence of str, optional
        The inputs the MPC commands (default: the model's control inputs); every other model
        input is a measured disturbance read by name at each step.
    input_bounds, rate_bounds : mapping, optional
        ``{input: (lower, upper)}`` on u [input unit] and on u_k − u_{k−1} [input unit per
        sample].
    soft_state_bounds : mapping, optional
        ``{state: (lower, upper)}``, violated only at the slack cost.
    slack_weights : (float, float)
        (ρ₂, ρ₁) quadratic and linear slack penalties.
    formulation : {"sparse", "condensed"}
        The QP form (:mod:`controllers.predictive.mpc_qp`): states as variables (sparse,
        scales with N)
        or eliminated (dense, faster for short horizons and few inputs). Same optimum.
    reference_trajectory : callable, optional
        ``f(times) -> {state or input name: values}``, sampled at t + k dt by :meth:`step`
        (a previewed reference); without it, constant ``<name>_reference`` from ``r``.
    output_weights : mapping, optional
        ``{output name: weight}`` on z = C x + D u (module text); Q and R then default to 0.
        Not combined with references.
    disturbance_preview : callable, optional
        ``f(times) -> {disturbance name: values}``, sampled at t + k dt, k = 0..N−1, by
        :meth:`step`: what a look-ahead sensor sees of the disturbances (a road preview,
        :class:`controllers.ride.road_preview.RoadPreview`); the others are read from ``r``
        (else ``y``) and held.
    unmeasured_disturbances : sequence of str
        Disturbances nothing measures: taken as zero over the horizon.
    """

    model: control.StateSpace
    horizon: int = 20
    state_weights: object = None
    input_weights: object = None
    terminal_weight: object = "dare"
    inputs: Sequence[str] | None = None
    input_bounds: Mapping[str, tuple[float, float]] | None = None
    rate_bounds: Mapping[str, tuple[float, float]] | None = None
    soft_state_bounds: Mapping[str, tuple[float, float]] | None = None
    slack_weights: tuple[float, float] = DEFAULT_SLACK_WEIGHTS
    formulation: str = "sparse"
    reference_trajectory: Callable[[np.ndarray], Mapping] | None = None
    output_weights: Mapping[str, float] | None = None
    disturbance_preview: Callable[[np.ndarray], Mapping] | None = None
    unmeasured_disturbances: Sequence[str] = ()
    log: list[StepRecord] = field(init=False, default_factory=list)
    output_names: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        if not isinstance(self.model, control.StateSpace):
            raise TypeError(f"model must be a control.StateSpace; got {type(self.model).__name__}")
        if not self.model.dt or self.model.dt is True:
            raise ConfigError(f"LinearMPC needs a discrete model (dt > 0); got dt = "
                              f"{self.model.dt!r}. Use linear_models.discretize(model, dt).")
        if not isinstance(self.horizon, int | np.integer) or self.horizon < 1:
            raise ParameterError(f"horizon must be a positive integer; got {self.horizon!r}")
        self.dt = float(self.model.dt)
        self.output_names = select_inputs(self.model, self.inputs)
        self.disturbance_names = tuple(n for n in self.model.input_labels
                                       if n not in self.output_names)
        self._a, self._b, self.state_names = model_matrices(self.model, self.output_names)
        _, self._e, _ = model_matrices(self.model, self.disturbance_names)
        for name in self.unmeasured_disturbances:
            if name not in self.disturbance_names:
                raise ConfigError(f"unmeasured_disturbances names {name!r}, not a disturbance "
                                  f"of the model {self.disturbance_names}."
                                  f"{did_you_mean(str(name), self.disturbance_names)}")
        if self.output_weights is None:
            q = weight_matrix("Q", self.state_weights, self.state_names, definite=False)
            r = weight_matrix("R", self.input_weights, self.output_names, definite=True)
        else:
            q = weight_matrix("Q", self.state_weights, self.state_names, definite=False,
                              default=0.0)
            r = weight_matrix("R", self.input_weights, self.output_names, definite=False,
                              default=0.0)
        self.lqr = lqr(self.model, q, r, inputs=self.output_names,
                       output_weights=self.output_weights)
        self._q, self._r = self.lqr.state_weight, self.lqr.input_weight
        self._cross = self.lqr.cross_weight
        self._terminal = self._terminal_weight()
        self.bounds = horizon_bounds(self.input_bounds, self.soft_state_bounds,
                                     self.output_names, self.state_names, self.slack_weights)
        self._u_low, self._u_high = self.bounds.input_low, self.bounds.input_high
        self._x_low, self._x_high = self.bounds.state_low, self.bounds.state_high
        self._soft = list(self.bounds.soft)
        self._du_low, self._du_high = bounds_by_name("rate_bounds", self.rate_bounds,
                                                     self.output_names)
        self.plans = PlanMemory(self.horizon)
        choice_argument("formulation", self.formulation, FORMULATIONS)
        self._scale = self._input_scale()
        self._setup()
        self._forget()

    # -- construction -------------------------------------------------------------------
    def _terminal_weight(self) -> np.ndarray:
        if isinstance(self.terminal_weight, str):
            if self.terminal_weight != "dare":
                raise ConfigError(f"terminal_weight must be 'dare', a matrix or None; got "
                                  f"{self.terminal_weight!r}")
            return self.lqr.riccati
        if self.terminal_weight is None:
            return self._q
        return weight_matrix("P (terminal weight)", self.terminal_weight, self.state_names,
                             definite=False)

    def _input_scale(self) -> np.ndarray:
        """σ_j = √(q̄ / R_jj): the QP works in ũ = u / σ so that its weights are of one size.

        Inputs in N m with R ≈ 1e-7 beside states weighted ≈ 1 leave OSQP's ADMM thousands of
        iterations from convergence even after its own equilibration; this change of variables
        brings it to tens (q̄: mean positive diagonal entry of Q, 1 if none).
        """
        diagonal = np.diag(self._q)
        typical = float(np.mean(diagonal[diagonal > 0])) if np.any(diagonal > 0) else 1.0
        return np.sqrt(typical / np.diag(self._r))

    def _setup(self) -> None:
        scale = self._scale
        problem = MPCProblem(
            a=self._a, b=self._b * scale, e=self._e, q=self._q,
            r=scale[:, None] * self._r * scale, terminal=self._terminal, horizon=self.horizon,
            input_low=self._u_low / scale, input_high=self._u_high / scale,
            rate_low=self._du_low / scale, rate_high=self._du_high / scale,
            soft=tuple(self._soft), state_low=self._x_low, state_high=self._x_high,
            slack_weights=tuple(self.slack_weights),
            cross=None if self._cross is None else self._cross * scale)
        self._qp = FORMULATIONS[self.formulation](problem)
        self.tolerance = SOLVER_TOLERANCES[self.formulation]
        self._constraint_rows = self._qp.constraints.shape[0]
        self._solver = OSQPSession(
            P=sparse.triu(self._qp.hessian, format="csc"), q=np.zeros(self._qp.variables),
            A=self._qp.constraints, l=np.zeros(self._constraint_rows),
            u=np.zeros(self._constraint_rows), eps_abs=self.tolerance,
            eps_rel=self.tolerance, max_iter=SOLVER_MAX_ITERATIONS, warm_starting=True,
            polishing=False, check_termination=CHECK_TERMINATION,
        )

    # -- per step -----------------------------------------------------------------------
    def reset(self, previous_input: Mapping[str, float] | None = None) -> None:
        """Forget the plan, the log and OSQP's warm start; u_{−1} from ``previous_input``
        (default 0).

        Parameters
        ----------
        previous_input : mapping of str to float, optional
            u_{−1} by name.
        """
        self._forget(previous_input)
        self._solver.restart()

    def forget_plan(self) -> None:
        """Drop the stored plan, so that a failed solve cannot fall back on it (the solver's
        warm start and the log stay): for a controller that starts a new intervention."""
        self.plans.forget()

    def admissible(self, move: np.ndarray) -> np.ndarray:
        """``move`` inside the input bounds and the rate window around the last applied input,
        u_{−1} + Δu_min ≤ u ≤ u_{−1} + Δu_max, as a solved move is. Where the two do not meet
        (an infeasible step), the input bounds win: they are the actuator's."""
        low = np.maximum(self._u_low, self._previous + self._du_low)
        high = np.minimum(self._u_high, self._previous + self._du_high)
        empty = low > high
        low, high = np.where(empty, self._u_low, low), np.where(empty, self._u_high, high)
        return np.clip(move, low, high)

    def _forget(self, previous_input: Mapping[str, float] | None = None) -> None:
        self.log = []
        self._tracking = True  # the next solve sets q
        self.forget_plan()
        given = dict(previous_input or {})
        self._previous = np.array([float(given.pop(n, 0.0)) for n in self.output_names])
        if given:
            raise ConfigError(f"previous_input names {tuple(given)}, not commanded inputs "
                              f"{self.output_names}")

    def solve(
        self, state, state_reference=None, input_reference=None, disturbance=None, *,
        previous_input=None, time: float = math.nan,
    ) -> MPCSolution:
        """Solve from the state ``state`` (array or {name: value}); apply the fallback if needed.

        ``state_reference``: x̄_k for k = 0..N ((N+1, n) array, (n,) constant, or by name);
        ``input_reference``: ū_k ((N, m), (m,), or by name); ``disturbance``: d_k by name
        (a value held over the horizon or N values) or as an (n_d,) or (N, n_d) array over
        :attr:`disturbance_names`;
        ``previous_input``: u_{−1} for the rate bounds (default: the last applied input).
        Every call appends a :class:`StepRecord` (at ``time``) to :attr:`log`.

        Parameters
        ----------
        state : mapping or array_like
            x̂, by name or as a vector.
        state_reference : array_like or mapping, optional
            x̄_k for k = 0..N.
        input_reference : array_like or mapping, optional
            ū_k for k = 0..N−1.
        disturbance : mapping, optional
            d_k by name over the horizon.
        previous_input : mapping or array_like, optional
            u_{−1} for the rate bounds (default: the last applied).
        time : float
            The sample's time [s], for the log.
        """
        n, m, horizon = len(self.state_names), len(self.output_names), self.horizon
        x0 = vector("state", state, self.state_names)
        x_ref = (None if state_reference is None else
                 trajectory("state_reference", state_reference, self.state_names, horizon + 1))
        u_ref = (None if input_reference is None else
                 trajectory("input_reference", input_reference, self.output_names, horizon))
        if previous_input is not None:
            self._previous = vector("previous_input", previous_input, self.output_names)
        if self._cross is not None and (x_ref is not None or u_ref is not None):
            raise ConfigError("LinearMPC with output_weights regulates to zero; references "
                              "are not combined with the output weights' cross term")
        d = trajectory("disturbance", disturbance, self.disturbance_names, horizon)
        scale = self._scale
        linear, lower, upper = self._qp.vectors(
            x0, d, self._previous / scale, x_ref, None if u_ref is None else u_ref / scale)
        update = {"l": lower, "u": upper}
        if self.formulation == "condensed" or x_ref is not None or u_ref is not None or (
                self._tracking):
            update["q"] = linear
            self._tracking = x_ref is not None or u_ref is not None
        start = perf_counter()
        self._solver.update(**update)
        result = self._solver.solve()
        elapsed = perf_counter() - start
        status = result.status
        if status == "solved":
            states, plan = self._qp.unpack(result.x, x0, d)
            plan = plan * scale
            # u_0's constraints are boxes: project away the solver's tolerance-sized violations
            applied = self.admissible(plan[0])
            self.plans.remember(plan)
            source = "mpc"
        else:
            states = np.full((horizon + 1, n), np.nan)
            plan = np.full((horizon, m), np.nan)
            state_target = np.zeros(n) if x_ref is None else x_ref[0]
            input_target = np.zeros(m) if u_ref is None else u_ref[0]
            applied, source = self.fallback(lambda: (self.admissible(
                input_target - self.lqr.gain @ (x0 - state_target)), "lqr"))
        self._previous = applied
        self.log.append(StepRecord(float(time), status, source, result.iterations, elapsed))
        return PredictiveSolution(plan, states, status, applied, source)

    # -- Controller protocol --------------------------------------------------------------
    def uncommanded_inputs(self, y, r, t: float = math.nan) -> dict[str, object] | None:
        """The disturbances at the sample at ``t``: previewed over the horizon where
        :attr:`disturbance_preview` gives them, zero where unmeasured, else from ``r`` (else
        ``y``) and held."""
        previewed = {}
        if self.disturbance_preview is not None:
            previewed = dict(self.disturbance_preview(t + self.dt * np.arange(self.horizon)))
            unknown = set(previewed) - set(self.disturbance_names)
            if unknown:
                raise ConfigError(f"disturbance_preview gives {sorted(unknown)}, which are not "
                                  f"disturbances of the model {self.disturbance_names}")
        disturbance = {}
        for name in self.disturbance_names:
            if name in previewed:
                disturbance[name] = np.asarray(previewed[name], dtype=float)
            elif name in self.unmeasured_disturbances:
                disturbance[name] = 0.0
            else:
                disturbance[name] = signal_value(name, r, y)
        return disturbance or None
