"""Predictive control: linear MPC on OSQP and nonlinear MPC on CasADi, sharing one runtime
(:mod:`controllers.predictive.runtime`): solution and step records, bound and slack checks,
the shifted-plan fallback and the Controller step.
"""

from controllers.lazy_names import lazy_exports

HOMES = {
    "bounds_by_name": "horizon_inputs",
    "horizon_references": "horizon_inputs",
    "trajectory": "horizon_inputs",
    "vector": "horizon_inputs",
    "LinearMPC": "mpc",
    "MPCSolution": "mpc",
    "CondensedQP": "mpc_qp",
    "MPCProblem": "mpc_qp",
    "SparseQP": "mpc_qp",
    "NMPCSolution": "nmpc",
    "NMPC_SOLVERS": "nmpc",
    "NonlinearMPC": "nmpc",
    "INITIAL_RHO": "osqp_session",
    "OSQPSession": "osqp_session",
    "QPResult": "osqp_session",
    "DEFAULT_SLACK_WEIGHTS": "runtime",
    "HorizonBounds": "runtime",
    "PlanMemory": "runtime",
    "PredictiveController": "runtime",
    "PredictiveSolution": "runtime",
    "StepRecord": "runtime",
    "horizon_bounds": "runtime",
}
"""Public name → the module of this package that defines it (each module's ``__all__``)."""

__all__ = sorted(HOMES)
__getattr__, __dir__ = lazy_exports(__name__, HOMES)
