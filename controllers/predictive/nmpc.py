"""Nonlinear MPC on CasADi: multiple shooting on a vdc plant's own equations.

The prediction model is the plant's CasADi expression (:class:`vdc.plants.base.Plant`), so the
controller predicts with exactly the physics it controls. Over z = (X, U, S),

    min  Σ_{k=0}^{N−1} [ ‖x_k − x̄_k‖²_Q + ‖u_k − ū_k‖²_R ] + ‖x_N − x̄_N‖²_P
         + Σ_k (ρ₂ ‖s_k‖² + ρ₁ 1ᵀ s_k)
    s.t. x_0 = x̂,   x_{k+1} = Φ(x_k, u_k, d)        (RK4, ``substeps`` per interval),
         u_min ≤ u_k ≤ u_max,   x_min − s_k ≤ x_k ≤ x_max + s_k,  s_k ≥ 0,

with d the plant inputs the controller does not command (μ, a driver's torque), held over
the horizon. Everything that changes per sample — x̂, the references, d — is an NLP
parameter: the solver is built once and called with numbers.

Solvers:

- ``"ipopt"``: interior point, robust from a cold start (the default);
- ``"sqp"``: CasADi's ``sqpmethod`` with a QP solver (``qrqp`` or the OSQP plugin), exact
  Hessian regularised to be positive definite, iterated to convergence;
- ``"rti"``: real-time iteration (Diehl et al. 2005): one SQP step per sample from the
  previous solution shifted by one interval, primal and dual. Its cost is one QP; it tracks
  the converged solution when the sample time is short compared with the dynamics.

Failure is detected from the solver's stats (``success``, ``return_status``, finiteness); the
applied input then comes from the previous solved plan shifted by the samples since it was
computed while one remains, else the last applied input, and :attr:`NonlinearMPC.log` records
the status and the source of every step.

References
----------
Rawlings, Mayne & Diehl, *Model Predictive Control*, 2nd ed., 2017, ch. 8 (direct multiple
shooting); Diehl, Bock & Schlöder, "A real-time iteration scheme for nonlinear optimization
in optimal feedback control", SIAM J. Control Optim. 43(5), 2005; Andersson et al.,
"CasADi", Math. Prog. Comp. 11, 2019.
"""

from __future__ import annotations

import math
import os
import tempfile
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from time import perf_counter

import casadi as ca
import numpy as np

from controllers.optimal.design_checks import weight_matrix
from controllers.predictive.horizon_inputs import trajectory
from controllers.predictive.runtime import (
    DEFAULT_SLACK_WEIGHTS,
    PlanMemory,
    PredictiveController,
    PredictiveSolution,
    StepRecord,
    horizon_bounds,
)
from vdc.compiled import build_library
from vdc.errors import ConfigError, ParameterError, did_you_mean
from vdc.plants.base import Plant
from vdc.validation import choice_argument, positive_argument

__all__ = ["NMPC_SOLVERS", "NMPCSolution", "NonlinearMPC"]

NMPC_SOLVERS = ("ipopt", "sqp", "rti")
QP_SOLVERS = ("qrqp", "osqp")
NMPC_COMPILER_FLAGS = ("-O1", "-fPIC", "-shared")
"""-O1: the NLP code is large; -O2 builds far longer for little extra speed."""
CONVERGENCE_TOLERANCE = 1e-10
"""Primal/dual tolerance of the converged solvers: dynamics residuals far below 1e-6."""
RTI_ACCEPTED = ("Solve_Succeeded", "Maximum_Iterations_Exceeded")
"""sqpmethod statuses of a real-time iteration that did its one step."""


NMPCSolution = PredictiveSolution
"""One solve of the nonlinear MPC (:class:`controllers.predictive.runtime.PredictiveSolution`)."""


@dataclass
class NonlinearMPC(PredictiveController):
    """Nonlinear MPC for a vdc plant (also a Controller: ``step(t, y, r)``).

    Parameters
    ----------
    plant : Plant
        The prediction model; its states must be measured (plant outputs of the same name).
    dt : float
        Shooting interval and sample time [s].
    horizon : int
        N intervals.
    inputs : sequence of str
        The plant inputs the MPC commands; the others are held at ``r`` or their defaults.
    state_weights, input_weights, terminal_weights :
        Q, R and P by name or as matrices (P defaults to Q).
    input_bounds, soft_state_bounds : mapping, optional
        ``{name: (lower, upper)}``.
    slack_weights : tuple of float
        (linear, quadratic) weights of the soft bounds' slacks.
    solver : {"ipopt", "sqp", "rti"}
    qp_solver : {"qrqp", "osqp"}
        QP solver of ``sqp``/``rti``.
    substeps : int
        RK4 steps per shooting interval.
    max_iterations : int
        The solver's iterations per solve.
    reference_trajectory : callable, optional
        ``f(times) -> {state or input name: values}`` sampled at t + k dt over the horizon;
        without it, constant references ``<name>_reference`` are read from ``r``.
    compile : bool
        Generate C for the NLP's functions and build it with the system compiler (cached by
        hash under ``$VDC_CACHE_DIR``; the first build takes seconds). Falls back to the CasADi
        virtual machine, with a warning, when there is no compiler. :attr:`compiled` tells
        which one runs.

    """

    plant: Plant
    dt: float
    horizon: int = 20
    inputs: Sequence[str] = ()
    state_weights: object = None
    input_weights: object = None
    terminal_weights: object = None
    input_bounds: Mapping[str, tuple[float, float]] | None = None
    soft_state_bounds: Mapping[str, tuple[float, float]] | None = None
    slack_weights: tuple[float, float] = DEFAULT_SLACK_WEIGHTS
    solver: str = "ipopt"
    qp_solver: str = "qrqp"
    substeps: int = 1
    max_iterations: int = 100
    reference_trajectory: Callable[[np.ndarray], Mapping] | None = None
    compile: bool = False
    log: list[StepRecord] = field(init=False, default_factory=list)
    output_names: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        if not isinstance(self.plant, Plant):
            raise TypeError(f"plant must be a vdc Plant; got {type(self.plant).__name__}")
        positive_argument("dt", self.dt, "s")
        for name in ("horizon", "substeps", "max_iterations"):
            value = getattr(self, name)
            if not isinstance(value, int | np.integer) or value < 1:
                raise ParameterError(f"{name} must be a positive integer; got {value!r}")
        choice_argument("solver", self.solver, NMPC_SOLVERS)
        choice_argument("qp_solver", self.qp_solver, QP_SOLVERS)
        plant_inputs = self.plant.input_names
        self.output_names = tuple(self.inputs)
        if not self.output_names:
            raise ConfigError(f"inputs must name the plant inputs to command, from {plant_inputs}")
        for name in self.output_names:
            if name not in plant_inputs:
                raise ConfigError(f"input {name!r} is not a plant input {plant_inputs}."
                                  f"{did_you_mean(name, plant_inputs)}")
        self.held_names = tuple(n for n in plant_inputs if n not in self.output_names)
        self.state_names = tuple(self.plant.state_names)
        self._q = weight_matrix("Q", self.state_weights, self.state_names, definite=False)
        self._r = weight_matrix("R", self.input_weights, self.output_names, definite=True)
        self._p = (self._q if self.terminal_weights is None else weight_matrix(
            "P (terminal weight)", self.terminal_weights, self.state_names, definite=False))
        self.bounds = horizon_bounds(self.input_bounds, self.soft_state_bounds,
                                     self.output_names, self.state_names, self.slack_weights)
        self._u_low, self._u_high = self.bounds.input_low, self.bounds.input_high
        self._x_low, self._x_high = self.bounds.state_low, self.bounds.state_high
        self._soft = list(self.bounds.soft)
        self.plans = PlanMemory(self.horizon)
        self._build()
        self.reset()

    # -- construction -------------------------------------------------------------------
    def _interval(self) -> ca.Function:
        """Φ(x, u, d): ``substeps`` RK4 steps of the plant over one interval."""
        step = self.plant.step_function(self.dt / self.substeps, "rk4")
        x = ca.SX.sym("x", len(self.state_names))
        u = ca.SX.sym("u", len(self.output_names))
        d = ca.SX.sym("d", len(self.held_names))
        by_name = {**dict(zip(self.output_names, ca.vertsplit(u), strict=True)),
                   **dict(zip(self.held_names, ca.vertsplit(d), strict=True))}
        full = ca.vertcat(*(by_name[n] for n in self.plant.input_names))
        state = x
        for _ in range(self.substeps):
            state = step(state, full)[0]
        return ca.Function("interval", [x, u, d], [state], ["x", "u", "d"], ["x_next"])

    def _build(self) -> None:
        n, m, horizon = len(self.state_names), len(self.output_names), self.horizon
        soft = len(self._soft)
        states = ca.MX.sym("X", n, horizon + 1)
        inputs = ca.MX.sym("U", m, horizon)
        slacks = ca.MX.sym("S", soft, horizon)
        measured = ca.MX.sym("x0", n)
        state_ref = ca.MX.sym("Xref", n, horizon + 1)
        input_ref = ca.MX.sym("Uref", m, horizon)
        held = ca.MX.sym("d", len(self.held_names))
        self.interval = self._interval()
        # one interval function mapped over the horizon: the code (and its derivatives) exist
        # once, not N times, which keeps the generated C small enough to compile in seconds
        predicted = self.interval.map(horizon)(states[:, :horizon], inputs,
                                                ca.repmat(held, 1, horizon))
        error = states - state_ref
        effort = inputs - input_ref
        q, r, p = (ca.DM(w) for w in (self._q, self._r, self._p))
        cost = (ca.sum1(ca.sum2(error[:, :horizon] * ca.mtimes(q, error[:, :horizon])))
                + ca.sum1(ca.sum2(effort * ca.mtimes(r, effort)))
                + ca.bilin(p, error[:, horizon], error[:, horizon]))
        constraints = [states[:, 0] - measured, ca.vec(states[:, 1:] - predicted)]
        lower = [np.zeros(n * (horizon + 1))]
        upper = [np.zeros(n * (horizon + 1))]
        if soft:
            picked = states[self._soft, 1:]
            constraints += [ca.vec(picked + slacks), ca.vec(picked - slacks)]
            lower += [np.tile(self._x_low[self._soft], horizon), np.full(soft * horizon, -np.inf)]
            upper += [np.full(soft * horizon, np.inf), np.tile(self._x_high[self._soft], horizon)]
            cost += (self.slack_weights[0] * ca.sumsqr(slacks)
                     + self.slack_weights[1] * ca.sum1(ca.vec(slacks)))
        variables = ca.vertcat(ca.vec(states), ca.vec(inputs), ca.vec(slacks))
        parameters = ca.vertcat(measured, ca.vec(state_ref), ca.vec(input_ref), held)
        problem = {"x": variables, "p": parameters, "f": cost, "g": ca.vertcat(*constraints)}
        self._lbg, self._ubg = np.concatenate(lower), np.concatenate(upper)
        self._lbx = np.concatenate([np.full(n * (horizon + 1), -np.inf),
                                    np.tile(self._u_low, horizon), np.zeros(soft * horizon)])
        self._ubx = np.concatenate([np.full(n * (horizon + 1), np.inf),
                                    np.tile(self._u_high, horizon),
                                    np.full(soft * horizon, np.inf)])
        self._sizes = (n * (horizon + 1), m * horizon, soft * horizon)
        plugin, options = self._solver_options()
        self.compiled = self.compile and self._compile(problem, plugin, options)
        if not self.compiled:  # the virtual machine runs the expanded (SX) graph fastest
            self._nlp = ca.nlpsol("nmpc", plugin, problem, {**options, "expand": True})

    def _compile(self, problem: dict, plugin: str, options: dict) -> bool:
        """The NLP's functions as C, built once per model (cached by hash), then loaded.

        The MX graph is kept (not expanded), so that the mapped interval function and its
        derivatives are generated once rather than N times.
        """
        self._nlp = ca.nlpsol("nmpc", plugin, problem, options)
        generator = ca.CodeGenerator("nmpc.c", {"with_header": False})
        generator.add(self._nlp.oracle())  # "nlp": (x, p) -> (f, g), then its derivatives
        for name in self._nlp.get_function():
            generator.add(self._nlp.get_function(name))
        with tempfile.TemporaryDirectory() as work:
            generator.generate(work + os.sep)
            library = build_library(Path(work) / "nmpc.c", f"nmpc_{type(self.plant).__name__}",
                                    NMPC_COMPILER_FLAGS)
        if library is None:
            return False
        self._nlp = ca.nlpsol("nmpc", plugin, str(library), options)
        return True

    def _solver_options(self) -> tuple[str, dict]:
        if self.solver == "ipopt":
            return "ipopt", {
                "print_time": False, "ipopt.print_level": 0, "ipopt.sb": "yes",
                "ipopt.tol": CONVERGENCE_TOLERANCE, "ipopt.constr_viol_tol":
                CONVERGENCE_TOLERANCE, "ipopt.max_iter": self.max_iterations,
                "ipopt.warm_start_init_point": "yes"}
        qp_options = ({"print_iter": False, "print_header": False, "error_on_fail": False}
                      if self.qp_solver == "qrqp" else
                      {"error_on_fail": False, "osqp": {"verbose": False, "eps_abs": 1e-9,
                                                        "eps_rel": 1e-9, "polish": True}})
        return "sqpmethod", {
            "qpsol": self.qp_solver, "qpsol_options": qp_options, "print_time": False,
            "print_header": False, "print_iteration": False, "print_status": False,
            "max_iter": 1 if self.solver == "rti" else self.max_iterations,
            "tol_pr": CONVERGENCE_TOLERANCE, "tol_du": CONVERGENCE_TOLERANCE,
            "convexify_strategy": "eigen-clip", "error_on_fail": False,
            **({"max_iter_ls": 0} if self.solver == "rti" else {})}

    # -- per step -----------------------------------------------------------------------
    def reset(self) -> None:
        """Forget the warm start, the plan and the log."""
        self.log = []
        self._guess = None
        self.plans.forget()
        self._last_applied = np.clip(np.zeros(len(self.output_names)), self._u_low,
                                     self._u_high)

    def _initial_guess(self, x0: np.ndarray) -> tuple[np.ndarray, dict]:
        """The previous solution shifted by one interval (primal and dual), or x̂ held."""
        n, m, horizon = len(self.state_names), len(self.output_names), self.horizon
        if self._guess is None:
            states = np.tile(x0, horizon + 1)
            inputs = np.tile(self._last_applied, horizon)
            return np.concatenate([states, inputs, np.zeros(self._sizes[2])]), {}
        w, lam_x, lam_g = self._guess
        n_x, n_u, _ = self._sizes
        states = w[:n_x].reshape(horizon + 1, n)
        inputs = w[n_x:n_x + n_u].reshape(horizon, m)
        slacks = w[n_x + n_u:].reshape(horizon, -1)
        shifted = np.concatenate([
            np.vstack([x0, states[2:], states[-1:]]).ravel(),
            np.vstack([inputs[1:], inputs[-1:]]).ravel(),
            np.vstack([slacks[1:], slacks[-1:]]).ravel()])
        return shifted, {"lam_x0": lam_x, "lam_g0": lam_g}

    def solve(self, state, state_reference=None, input_reference=None, held=None, *,
              time: float = math.nan) -> NMPCSolution:
        """Solve from ``state`` (by name or vector); references as in
        :meth:`controllers.predictive.mpc.LinearMPC.solve`; ``held``: the uncommanded plant
        inputs by
        name (default the plant's defaults).

        Parameters
        ----------
        state : mapping or array_like
            The state, by name or as a vector.
        state_reference, input_reference : optional
            As :meth:`controllers.predictive.mpc.LinearMPC.solve`.
        held : mapping of str to float, optional
            The uncommanded plant inputs.
        time : float
            The sample's time [s], for the log.
        """
        n, m, horizon = len(self.state_names), len(self.output_names), self.horizon
        x0 = trajectory("state", state, self.state_names, 1)[0]
        x_ref = trajectory("state_reference", state_reference, self.state_names, horizon + 1)
        u_ref = trajectory("input_reference", input_reference, self.output_names, horizon)
        defaults = self.plant.default_input()
        given = dict(held or {})
        for name in given:
            if name not in self.held_names:
                raise ConfigError(f"held input {name!r} is not an uncommanded plant input "
                                  f"{self.held_names}.{did_you_mean(name, self.held_names)}")
        d = np.array([float(given.get(name, defaults[name])) for name in self.held_names])
        if not np.all(np.isfinite(d)):
            bad = [n for n, v in zip(self.held_names, d, strict=True) if not np.isfinite(v)]
            raise ParameterError(f"held inputs must be finite; {bad} are not")
        # CasADi stores matrices column-major: vec(Xref) is x̄_0, x̄_1, ... one after another
        parameters = np.concatenate([x0, x_ref.ravel(), u_ref.ravel(), d])
        guess, duals = self._initial_guess(x0)
        start = perf_counter()
        result = self._nlp(x0=guess, p=parameters, lbx=self._lbx, ubx=self._ubx,
                           lbg=self._lbg, ubg=self._ubg, **duals)
        elapsed = perf_counter() - start
        stats = self._nlp.stats()
        status = str(stats.get("return_status", "unknown"))
        w = np.array(result["x"]).ravel()
        n_x, n_u, _ = self._sizes
        accepted = stats.get("success", False) or (self.solver == "rti"
                                                   and status in RTI_ACCEPTED)
        if accepted and np.all(np.isfinite(w)):
            states = w[:n_x].reshape(horizon + 1, n)
            inputs = w[n_x:n_x + n_u].reshape(horizon, m)
            applied = np.clip(inputs[0], self._u_low, self._u_high)
            self._guess = (w, np.array(result["lam_x"]).ravel(),
                           np.array(result["lam_g"]).ravel())
            self.plans.remember(inputs)
            source = "nmpc"
        else:
            states = np.full((horizon + 1, n), np.nan)
            inputs = np.full((horizon, m), np.nan)
            self._guess = None
            applied, source = self.fallback(lambda: (self._last_applied, "hold"))
        self._last_applied = applied
        iterations = int(stats.get("iter_count", 0))
        self.log.append(StepRecord(float(time), status, source, iterations, elapsed))
        return PredictiveSolution(inputs, states, status, applied, source)

    def dynamics_residual(self, solution: NMPCSolution, held=None) -> float:
        """max |x_{k+1} − Φ(x_k, u_k, d)| over the horizon of a solution.

        Parameters
        ----------
        solution : NMPCSolution
            A solution.
        held : mapping of str to float, optional
            The uncommanded plant inputs it was solved with.
        """
        defaults = {**self.plant.default_input(), **dict(held or {})}
        d = np.array([defaults[name] for name in self.held_names])
        mapped = self.interval.map(self.horizon)
        predicted = np.array(mapped(solution.states[:-1].T, solution.inputs.T,
                                    np.tile(d[:, None], self.horizon)))
        return float(np.max(np.abs(solution.states[1:].T - predicted)))

    # -- Controller protocol --------------------------------------------------------------
    def uncommanded_inputs(self, y, r, t: float = math.nan) -> dict[str, float]:
        """The held plant inputs given in ``r`` (the others keep the plant's defaults)."""
        return {name: float(r[name]) for name in self.held_names if name in r}
