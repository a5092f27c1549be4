"""Predictive control: linear MPC on OSQP and nonlinear MPC on CasADi, sharing one runtime
(:mod:`controllers.predictive.runtime`): solution and step records, bound and slack checks,
the shifted-plan fallback and the Controller step.
"""
