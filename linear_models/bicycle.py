"""Linear single-track (bicycle) model of the lateral and yaw motion at constant forward speed.

Equations (per-axle cornering stiffnesses C_f, C_r [N/rad], small angles, constant v_x):

    m (v̇_y + v_x r) = F_yf + F_yr
    I_z ṙ          = l_f F_yf − l_r F_yr + M_z
    F_yf = C_f α_f,  α_f = δ_f − (v_y + l_f r) / v_x
    F_yr = C_r α_r,  α_r = −(v_y − l_r r) / v_x

References
----------
Lecture note #2, slides 101–108. Rajamani, *Vehicle Dynamics and Control*, 2nd ed., 2012,
sec. 2.3, eqs. (2.31) and (2.45).
"""

from __future__ import annotations

from typing import Literal

import control
import numpy as np

from linear_models.signals import named_state_space
from vdc.params import VehicleParams
from vdc.validation import choice_argument, instance_argument, positive_argument

__all__ = ["BICYCLE_FORMS", "bicycle"]

BICYCLE_FORMS = ("vy", "side_slip")
"""State choices: (v_y, r) or (β, r) with β = v_y / v_x."""

INPUTS = ("steer_front", "yaw_moment")
OUTPUTS = (
    "yaw_rate", "side_slip", "vy", "lateral_acceleration",
    "slip_angle_front", "slip_angle_rear",
)


def bicycle(
    vehicle: VehicleParams, vx: float,
    form: Literal["vy", "side_slip"] = "vy",
    rear_steer: bool = False,
) -> control.StateSpace:
    """Linear bicycle model at forward speed ``vx``.

    Parameters
    ----------
    vehicle : VehicleParams
        Mass m, yaw inertia I_z, axle distances l_f, l_r, axle cornering stiffnesses C_f, C_r.
    vx : float
        Forward speed v_x [m/s] > 0 (the model divides by it).
    form : {"vy", "side_slip"}
        States (``vy`` v_y [m/s], ``yaw_rate`` r [rad/s]) or
        (``side_slip`` β [rad], ``yaw_rate`` r [rad/s]).
    rear_steer : bool
        Add the input ``steer_rear`` δ_r [rad], a control input (active rear steering).

    Returns
    -------
    control.StateSpace
        Inputs ``steer_front`` δ_f [rad] (disturbance) and ``yaw_moment`` M_z [N m] (control),
        then ``steer_rear`` δ_r [rad] (control) with ``rear_steer``.
        Outputs ``yaw_rate`` [rad/s], ``side_slip`` β [rad], ``vy`` [m/s],
        ``lateral_acceleration`` a_y = v̇_y + v_x r [m/s²], ``slip_angle_front`` α_f and
        ``slip_angle_rear`` α_r [rad].

    Notes
    -----
    With Σ = C_f + C_r, Δ = l_f C_f − l_r C_r, Γ = l_f² C_f + l_r² C_r, the (v_y, r) form is

        v̇_y = −Σ/(m v_x) v_y − (Δ/(m v_x) + v_x) r + C_f/m δ_f
        ṙ   = −Δ/(I_z v_x) v_y − Γ/(I_z v_x) r + l_f C_f/I_z δ_f + M_z/I_z

    and the (β, r) form divides the first row by v_x:

        β̇ = −Σ/(m v_x) β − (Δ/(m v_x²) + 1) r + C_f/(m v_x) δ_f
        ṙ  = −Δ/I_z β − Γ/(I_z v_x) r + l_f C_f/I_z δ_f + M_z/I_z

    Rear steer adds the rear axle's force C_r δ_r: + C_r/m δ_r to v̇_y (C_r/(m v_x) δ_r to β̇),
    − l_r C_r/I_z δ_r to ṙ, + C_r/m δ_r to a_y and δ_r to α_r (Rajamani 2006, sec. 2.3 with
    α_r = δ_r − (v_y − l_r r)/v_x).
    """
    instance_argument("vehicle", vehicle, VehicleParams)
    speed = positive_argument("vx", vx, "m/s")
    choice_argument("form", form, BICYCLE_FORMS)
    m, iz = vehicle.mass, vehicle.yaw_inertia
    lf, lr = vehicle.lf, vehicle.lr
    cf, cr = vehicle.cornering_stiffness_front, vehicle.cornering_stiffness_rear
    total = cf + cr
    moment = lf * cf - lr * cr
    inertia_term = lf**2 * cf + lr**2 * cr

    if form == "vy":
        a = [
            [-total / (m * speed), -moment / (m * speed) - speed],
            [-moment / (iz * speed), -inertia_term / (iz * speed)],
        ]
        b = [[cf / m, 0.0], [lf * cf / iz, 1.0 / iz]]
        to_vy = 1.0  # v_y per unit of the first state
        states = ("vy", "yaw_rate")
    else:
        a = [
            [-total / (m * speed), -moment / (m * speed**2) - 1.0],
            [-moment / iz, -inertia_term / (iz * speed)],
        ]
        b = [[cf / (m * speed), 0.0], [lf * cf / iz, 1.0 / iz]]
        to_vy = speed
        states = ("side_slip", "yaw_rate")

    # Slip angles in terms of (v_y, r), then mapped to the chosen first state.
    slip_front = np.array([-1.0 / speed, -lf / speed])
    slip_rear = np.array([-1.0 / speed, lr / speed])
    lateral_force_per_mass = (cf * slip_front + cr * slip_rear) / m  # a_y without the δ term
    state_map = np.diag([to_vy, 1.0])  # (v_y, r) = state_map @ x
    c_vy_r = np.array([
        [0.0, 1.0],                       # yaw_rate
        [1.0 / speed, 0.0],               # side_slip
        [1.0, 0.0],                       # vy
        lateral_force_per_mass,           # lateral_acceleration
        slip_front,                       # slip_angle_front
        slip_rear,                        # slip_angle_rear
    ])
    d = np.array([
        [0.0, 0.0], [0.0, 0.0], [0.0, 0.0], [cf / m, 0.0], [1.0, 0.0], [0.0, 0.0],
    ])
    inputs, controls = INPUTS, ("yaw_moment",)
    if rear_steer:
        rear_force_per_mass = cr / m
        first_row = (rear_force_per_mass if form == "vy"
                     else rear_force_per_mass / speed)
        b = np.hstack([np.asarray(b), [[first_row], [-lr * cr / iz]]])
        d = np.hstack([d, [[0.0], [0.0], [0.0], [rear_force_per_mass], [0.0], [1.0]]])
        inputs, controls = (*INPUTS, "steer_rear"), ("yaw_moment", "steer_rear")
    return named_state_space(
        a, b, c_vy_r @ state_map, d, states=states, inputs=inputs, outputs=OUTPUTS,
        name=f"bicycle_{form}", controls=controls,
    )
