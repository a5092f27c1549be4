"""Linear MPC on OSQP: sparse formulation built once, per step only bounds and linear cost.

For a discrete model x_{k+1} = A x_k + B u_k + E d_k (d: measured disturbances, the model's
non-control inputs held over the horizon) the problem solved each sample is

    min  Σ_{k=0}^{N−1} [ (x_k − x̄_k)ᵀ Q (x_k − x̄_k) + (u_k − ū_k)ᵀ R (u_k − ū_k) ]
         + (x_N − x̄_N)ᵀ P (x_N − x̄_N) + Σ_k (ρ₂ ‖s_k‖² + ρ₁ 1ᵀ s_k)
    s.t. x_0 = x̂,   x_{k+1} = A x_k + B u_k + E d,
         u_min ≤ u_k ≤ u_max,   Δu_min ≤ u_k − u_{k−1} ≤ Δu_max   (u_{−1}: last applied),
         x_min − s_k ≤ x_k ≤ x_max + s_k,  s_k ≥ 0   (soft state bounds, k = 1..N),

over z = (x_0 … x_N, u_0 … u_{N−1}, s_1 … s_N). P is the DARE solution by default, so with no
active constraint the first move equals the infinite-horizon DLQR move. The measurement x̂,
the disturbance and u_{−1} enter only through the constraint bounds and the references only
through the linear cost, so OSQP's P and A never change: ``setup`` once, then
``update(q=, l=, u=)`` and a warm-started ``solve`` per step.

Fallback (DESIGN §5): a solve whose status is not ``solved`` never reaches the plant. The
controller applies the previous solved plan shifted by the samples since it was computed,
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
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from time import perf_counter

import control
import numpy as np
import osqp
import scipy.sparse as sparse

from controllers.design_checks import weight_matrix
from controllers.lqr import lqr, model_matrices, select_inputs
from controllers.osqp_restart import INITIAL_RHO, restart
from controllers.state_feedback import signal_value
from vdc.errors import ConfigError, ParameterError, did_you_mean
from vdc.params.validation import positive_argument

__all__ = ["LinearMPC", "MPCSolution", "StepRecord", "bounds_by_name", "trajectory"]

SOLVER_TOLERANCE = 1e-7
"""OSQP eps_abs = eps_rel: well below the 1e-6 agreement with DLQR that the tests ask for."""
SOLVER_MAX_ITERATIONS = 4000
DEFAULT_SLACK_WEIGHTS = (1e4, 1e2)
"""(ρ₂, ρ₁): quadratic and linear penalties on soft-bound violations."""


@dataclass(frozen=True)
class MPCSolution:
    """One solve: the plan, its status and where the applied input came from.

    Attributes
    ----------
    inputs : numpy.ndarray
        (N, m) input plan (only meaningful when ``status == "solved"``).
    states : numpy.ndarray
        (N + 1, n) predicted states.
    status : str
        OSQP status (or ``"invalid_input"`` is never used: bad input raises).
    applied : numpy.ndarray
        The input actually applied, (m,).
    source : str
        ``"mpc"``, ``"shifted_plan"`` or ``"lqr"``.
    """

    inputs: np.ndarray
    states: np.ndarray
    status: str
    applied: np.ndarray
    source: str


@dataclass(frozen=True)
class StepRecord:
    """Log entry of a controller step: time [s], OSQP status, source, iterations, solve time [s]."""

    time: float
    status: str
    source: str
    iterations: int
    solve_time: float


def bounds_by_name(name, spec, names) -> tuple[np.ndarray, np.ndarray]:
    """Lower/upper vectors (default ∓inf) from {name: (low, high)}; lower > upper is an error."""
    lower = np.full(len(names), -np.inf)
    upper = np.full(len(names), np.inf)
    for signal, pair in (spec or {}).items():
        if signal not in names:
            raise ConfigError(f"{name} names {signal!r}, not one of {tuple(names)}."
                              f"{did_you_mean(str(signal), names)}")
        try:
            low, high = (float(v) for v in pair)
        except (TypeError, ValueError) as error:
            raise ParameterError(f"{name}[{signal!r}] must be a (lower, upper) pair; got "
                                 f"{pair!r}") from error
        if math.isnan(low) or math.isnan(high) or low > high:
            raise ParameterError(f"{name}[{signal!r}]: lower {low} must not exceed upper "
                                 f"{high} (and neither may be NaN)")
        index = list(names).index(signal)
        lower[index], upper[index] = low, high
    return lower, upper


@dataclass
class LinearMPC:
    """Linear MPC for a discrete named model (also a Controller: ``step(t, y, r)``).

    Parameters
    ----------
    model : control.StateSpace
        Discrete model (``dt > 0``; see :func:`linear_models.discretize`).
    horizon : int
        N, prediction steps.
    state_weights, input_weights :
        Q and R, by name or as matrices (see :func:`controllers.lqr.lqr`).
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
        self._q = weight_matrix("Q", self.state_weights, self.state_names, definite=False)
        self._r = weight_matrix("R", self.input_weights, self.output_names, definite=True)
        self.lqr = lqr(self.model, self._q, self._r, inputs=self.output_names)
        self._terminal = self._terminal_weight()
        self._u_low, self._u_high = bounds_by_name("input_bounds", self.input_bounds,
                                                   self.output_names)
        self._du_low, self._du_high = bounds_by_name("rate_bounds", self.rate_bounds,
                                                     self.output_names)
        self._x_low, self._x_high = bounds_by_name("soft_state_bounds",
                                                   self.soft_state_bounds, self.state_names)
        self._soft = [i for i in range(len(self.state_names))
                      if np.isfinite(self._x_low[i]) or np.isfinite(self._x_high[i])]
        for weight in self.slack_weights:
            positive_argument("slack_weights", weight)
        self._scale = self._input_scale()
        self._setup()
        self.reset()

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
        n, m, horizon = len(self.state_names), len(self.output_names), self.horizon
        soft = len(self._soft)
        self._sizes = (n * (horizon + 1), m * horizon, soft * horizon)
        hessian = 2 * sparse.block_diag(  # OSQP minimises ½ zᵀ P z + qᵀ z
            [sparse.kron(sparse.eye(horizon), self._q), self._terminal,
             sparse.kron(sparse.eye(horizon), self._scale[:, None] * self._r * self._scale),
             self.slack_weights[0] * sparse.eye(soft * horizon)], format="csc")
        # equality rows: x_0 = x̂ and −x_{k+1} + A x_k + B u_k = −E d
        shift = sparse.kron(sparse.eye(horizon + 1), -sparse.eye(n)) + sparse.kron(
            sparse.eye(horizon + 1, k=-1), self._a)
        inputs = sparse.kron(sparse.vstack([sparse.csc_matrix((1, horizon)),
                                            sparse.eye(horizon)]), self._b * self._scale)
        no_slack = sparse.csc_matrix((n * (horizon + 1), soft * horizon))
        rows = [sparse.hstack([shift, inputs, no_slack])]
        # input bounds and rate bounds
        zeros_x = sparse.csc_matrix((m * horizon, n * (horizon + 1)))
        zeros_s = sparse.csc_matrix((m * horizon, soft * horizon))
        difference = sparse.kron(sparse.eye(horizon) - sparse.eye(horizon, k=-1),
                                 sparse.eye(m))
        rows.append(sparse.hstack([zeros_x, sparse.eye(m * horizon), zeros_s]))
        rows.append(sparse.hstack([zeros_x, difference, zeros_s]))
        if soft:  # x_k(i) + s ≥ x_min and x_k(i) − s ≤ x_max, and s ≥ 0, for k = 1..N
            pick = sparse.csc_matrix(
                (np.ones(soft), (np.arange(soft), self._soft)), shape=(soft, n))
            select = sparse.hstack([sparse.csc_matrix((soft * horizon, n)),
                                    sparse.kron(sparse.eye(horizon), pick)])
            zeros_u = sparse.csc_matrix((soft * horizon, m * horizon))
            slack = sparse.eye(soft * horizon)
            rows.append(sparse.hstack([select, zeros_u, slack]))
            rows.append(sparse.hstack([select, zeros_u, -slack]))
            rows.append(sparse.hstack([sparse.csc_matrix((soft * horizon, n * (horizon + 1))),
                                       zeros_u, slack]))
        constraints = sparse.vstack(rows, format="csc")
        self._constraint_rows = constraints.shape[0]
        self._solver = osqp.OSQP()
        self._solver.setup(
            P=sparse.triu(hessian, format="csc"), q=np.zeros(hessian.shape[0]),
            A=constraints, l=np.zeros(self._constraint_rows), u=np.zeros(self._constraint_rows),
            eps_abs=SOLVER_TOLERANCE, eps_rel=SOLVER_TOLERANCE,
            max_iter=SOLVER_MAX_ITERATIONS, rho=INITIAL_RHO, warm_starting=True,
            polishing=True, verbose=False,
        )

    # -- per step -----------------------------------------------------------------------
    def reset(self, previous_input: Mapping[str, float] | None = None) -> None:
        """Forget the plan, the log and OSQP's warm start; u_{−1} from ``previous_input``
        (default 0)."""
        self.log = []
        restart(self._solver, sum(self._sizes), self._constraint_rows)
        self._plan = None
        self._plan_age = 0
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
        ``input_reference``: ū_k ((N, m), (m,), or by name); ``disturbance``: d by name or
        as an array over :attr:`disturbance_names`, held over the horizon;
        ``previous_input``: u_{−1} for the rate bounds (default: the last applied input).
        Every call appends a :class:`StepRecord` (at ``time``) to :attr:`log`.
        """
        n, m, horizon = len(self.state_names), len(self.output_names), self.horizon
        x0 = trajectory("state", state, self.state_names, 1)[0]
        x_ref = trajectory("state_reference", state_reference, self.state_names,
                                 horizon + 1)
        u_ref = trajectory("input_reference", input_reference, self.output_names, horizon)
        d = (trajectory("disturbance", disturbance, self.disturbance_names, 1)[0]
             if self.disturbance_names else np.zeros(0))
        if previous_input is not None:
            self._previous = trajectory("previous_input", previous_input,
                                              self.output_names, 1)[0]
        n_x, n_u, n_s = self._sizes
        linear = np.concatenate([
            -2 * (x_ref[:-1] @ self._q).ravel(), -2 * (x_ref[-1] @ self._terminal),
            -2 * (u_ref @ (self._r * self._scale)).ravel(), np.full(n_s, self.slack_weights[1])])
        drift = -(self._e @ d) if self.disturbance_names else np.zeros(n)
        equality = np.concatenate([-x0, np.tile(drift, horizon)])
        scale = self._scale
        rate_low = np.tile(self._du_low / scale, horizon)
        rate_high = np.tile(self._du_high / scale, horizon)
        rate_low[:m] += self._previous / scale
        rate_high[:m] += self._previous / scale
        lower = [equality, np.tile(self._u_low / scale, horizon), rate_low]
        upper = [equality, np.tile(self._u_high / scale, horizon), rate_high]
        if self._soft:
            soft_low = np.tile(self._x_low[self._soft], horizon)
            soft_high = np.tile(self._x_high[self._soft], horizon)
            lower += [soft_low, np.full(n_s, -np.inf), np.zeros(n_s)]
            upper += [np.full(n_s, np.inf), soft_high, np.full(n_s, np.inf)]
        start = perf_counter()
        self._solver.update(q=linear, l=np.concatenate(lower), u=np.concatenate(upper))
        result = self._solver.solve(raise_error=False)
        elapsed = perf_counter() - start
        status = str(result.info.status)
        if status == "solved":
            states = result.x[:n_x].reshape(horizon + 1, n)
            plan = result.x[n_x:n_x + n_u].reshape(horizon, m) * scale
            applied = np.clip(plan[0], self._u_low, self._u_high)
            self._plan, self._plan_age, source = plan, 0, "mpc"
        else:
            states = np.full((horizon + 1, n), np.nan)
            plan = np.full((horizon, m), np.nan)
            applied, source = self._fallback(x0, x_ref[0], u_ref[0])
        self._previous = applied
        self.log.append(StepRecord(float(time), status, source, int(result.info.iter), elapsed))
        return MPCSolution(plan, states, status, applied, source)

    def _fallback(self, x0, x_ref, u_ref) -> tuple[np.ndarray, str]:
        """Shifted previous plan while one remains, else the saturated DLQR move."""
        if self._plan is not None and self._plan_age + 1 < self.horizon:
            self._plan_age += 1
            move, source = self._plan[self._plan_age], "shifted_plan"
        else:
            self._plan = None
            move, source = u_ref - self.lqr.gain @ (x0 - x_ref), "lqr"
        return np.clip(move, self._u_low, self._u_high), source

    # -- Controller protocol --------------------------------------------------------------
    def step(self, t, y, r) -> dict[str, float]:
        """One sample: states from ``y`` (else ``r``), references ``<state>_reference`` and
        disturbances from ``r`` (else ``y``)."""
        state = {name: signal_value(name, y, r) for name in self.state_names}
        reference = {name: float(r[f"{name}_reference"]) for name in self.state_names
                     if f"{name}_reference" in r}
        disturbance = {name: signal_value(name, r, y) for name in self.disturbance_names}
        solution = self.solve(state, reference or None, None, disturbance or None, time=t)
        return dict(zip(self.output_names, map(float, solution.applied), strict=True))


def trajectory(name, value, names, length) -> np.ndarray:
    """(length, len(names)) array from None, {name: scalar or sequence}, or an array.

    Every entry must be finite: a NaN reference is an error before any solver runs.
    """
    if value is None:
        return np.zeros((length, len(names)))
    if isinstance(value, Mapping):
        table = np.zeros((length, len(names)))
        for signal, entry in value.items():
            if signal not in names:
                raise ConfigError(f"{name} names {signal!r}, not one of {tuple(names)}."
                                  f"{did_you_mean(str(signal), names)}")
            column = np.broadcast_to(np.asarray(entry, dtype=float), (length,)) if np.ndim(
                entry) == 0 else np.asarray(entry, dtype=float)
            if column.shape != (length,):
                raise ParameterError(f"{name}[{signal!r}] must be a scalar or hold {length} "
                                     f"values; got shape {column.shape}")
            table[:, list(names).index(signal)] = column
    else:
        table = np.asarray(value, dtype=float)
        if table.ndim == 1:
            if table.shape != (len(names),):
                raise ParameterError(f"{name} must hold {len(names)} values for "
                                     f"{tuple(names)}; got shape {table.shape}")
            table = np.broadcast_to(table, (length, len(names)))
        if table.shape != (length, len(names)):
            raise ParameterError(f"{name} must have shape ({length}, {len(names)}) for "
                                 f"{tuple(names)}; got {table.shape}")
    if not np.all(np.isfinite(table)):
        raise ParameterError(f"{name} holds NaN or inf; every reference must be finite")
    return table
