"""Optimal-control design: LQR (continuous and discrete, weights by signal name, checks
before the Riccati solver), gain schedules over v_x, and the run-time state feedback.
"""
