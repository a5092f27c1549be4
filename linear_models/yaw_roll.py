"""Combined yaw-roll model: the bicycle model with a rolling sprung mass.

Equations (lecture slides 133–135; ISO 8855 signs, roll φ positive with the left side up, so a
left turn rolls the body to φ > 0):

    m v_x (β̇ + r) − m_s h φ̈ = F_yf + F_yr
    I_z ṙ = l_f F_yf − l_r F_yr + M_z
    I_x φ̈ − m_s h v_x (β̇ + r) = −C_φ φ̇ − (K_φ − m_s g h) φ + M_φ

with the linear axle forces F_yf = C_f (δ_f − β − l_f r / v_x), F_yr = C_r (−β + l_r r / v_x),
roll arm h = h_cg − h_rc, total roll stiffness K_φ = k_φf + k_φr and damping C_φ = c_φf + c_φr.
In descriptor form E ẋ = A x + B1 w + B2 u with x = (β, r, φ̇, φ), w = δ_f, u = (M_z, M_φ);
the builder returns the standard form ẋ = E⁻¹A x + E⁻¹B1 w + E⁻¹B2 u.

References
----------
Lecture note #2, slides 133–135. Rajamani, *Vehicle Dynamics and Control*, 2nd ed., 2012,
sec. 8.6 (yaw-roll coupling); Mammar & Koenig, Vehicle handling improvement by active steering,
Vehicle System Dynamics 38(3), 2002.
"""

from __future__ import annotations

import control
import numpy as np

from linear_models.roll import require_roll_stable
from linear_models.signals import named_state_space
from vdc.conventions import GRAVITY
from vdc.params import VehicleParams
from vdc.validation import instance_argument, positive_argument

__all__ = ["descriptor_matrices", "yaw_roll"]

STATES = ("side_slip", "yaw_rate", "roll_rate", "roll_angle")
INPUTS = ("steer_front", "yaw_moment", "roll_moment")
OUTPUTS = (
    "side_slip", "yaw_rate", "roll_rate", "roll_angle", "vy",
    "lateral_acceleration",
)


def descriptor_matrices(
    vehicle: VehicleParams, vx: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """E, A, B1, B2 of E ẋ = A x + B1 δ_f + B2 (M_z, M_φ) with x = (β, r, φ̇, φ) (slide 135).

    Parameters
    ----------
    vehicle : VehicleParams
    vx : float
        Forward speed v_x [m/s] > 0.
    """
    instance_argument("vehicle", vehicle, VehicleParams)
    speed = positive_argument("vx", vx, "m/s")
    require_roll_stable(vehicle)
    v = vehicle
    m, ms, h = v.mass, v.sprung_mass, v.roll_arm
    cf, cr, lf, lr = v.cornering_stiffness_front, v.cornering_stiffness_rear, v.lf, v.lr
    roll_stiffness = v.roll_stiffness_front + v.roll_stiffness_rear
    roll_damping = v.roll_damping_front + v.roll_damping_rear
    e = np.array([
        [m * speed, 0.0, -ms * h, 0.0],
        [0.0, v.yaw_inertia, 0.0, 0.0],
        [-ms * h * speed, 0.0, v.roll_inertia, 0.0],
        [0.0, 0.0, 0.0, 1.0],
    ])
    a = np.array([
        [-(cf + cr), -(lf * cf - lr * cr) / speed - m * speed, 0.0, 0.0],
        [-(lf * cf - lr * cr), -(lf**2 * cf + lr**2 * cr) / speed, 0.0, 0.0],
        [0.0, ms * h * speed, -roll_damping, ms * GRAVITY * h - roll_stiffness],
        [0.0, 0.0, 1.0, 0.0],
    ])
    b1 = np.array([[cf], [lf * cf], [0.0], [0.0]])
    b2 = np.array([[0.0, 0.0], [1.0, 0.0], [0.0, 1.0], [0.0, 0.0]])
    return e, a, b1, b2


def yaw_roll(vehicle: VehicleParams, vx: float) -> control.StateSpace:
    """Linear yaw-roll model at forward speed ``vx`` in standard state-space form.

    Parameters
    ----------
    vehicle : VehicleParams
        Also uses the sprung mass m_s, roll inertia I_x (about the roll axis), roll arm h and
        the axle roll stiffnesses and dampings.
    vx : float
        Forward speed v_x [m/s] > 0.

    Returns
    -------
    control.StateSpace
        States ``side_slip`` β [rad], ``yaw_rate`` r [rad/s], ``roll_rate`` φ̇ [rad/s],
        ``roll_angle`` φ [rad]. Inputs ``steer_front`` δ_f [rad] (disturbance), ``yaw_moment``
        M_z [N m] and ``roll_moment`` M_φ [N m] (control: brakes, active suspension or an
        active anti-roll bar). Outputs the states, ``vy`` v_x β [m/s] and
        ``lateral_acceleration`` a_y = v_x (β̇ + r) [m/s²] of the roll-axis point below the
        centre of gravity.
    """
    e, a, b1, b2 = descriptor_matrices(vehicle, vx)
    speed = float(vx)
    a_std = np.linalg.solve(e, a)
    b_std = np.linalg.solve(e, np.hstack([b1, b2]))
    side_slip_row = STATES.index("side_slip")
    yaw_rate_row = STATES.index("yaw_rate")
    identity = np.eye(len(STATES))
    lateral_acceleration = speed * (a_std[side_slip_row] + identity[yaw_rate_row])
    c = np.vstack([identity, speed * identity[side_slip_row], lateral_acceleration])
    d = np.vstack([
        np.zeros((len(STATES) + 1, len(INPUTS))), speed * b_std[side_slip_row],
    ])
    return named_state_space(
        a_std, b_std, c, d, states=STATES, inputs=INPUTS, outputs=OUTPUTS, name="yaw_roll",
        controls=("yaw_moment", "roll_moment"),
    )
