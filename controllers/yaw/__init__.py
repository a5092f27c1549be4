"""Yaw stability control: ESC with its bounded yaw-rate reference and activation logic, the
yaw-moment laws (LQR, MPC, sliding mode) and the brake allocations (single wheel, QP).
"""
