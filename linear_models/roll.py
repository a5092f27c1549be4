"""One-degree-of-freedom roll model of the sprung mass about the roll axis.

    I_x φ̈ = m_s h a_y − C_φ φ̇ − (K_φ − m_s g h) φ + M_φ

ISO 8855 signs: φ positive with the left side up, so a left turn (a_y > 0) rolls the body to
φ > 0. K_φ = k_φf + k_φr, C_φ = c_φf + c_φr, h = h_cg − h_rc.

References
----------
Lecture note #2, slide 129. Rajamani, *Vehicle Dynamics and Control*, 2nd ed., 2012, sec. 8.6.
"""

from __future__ import annotations

import control

from linear_models.signals import named_state_space
from vdc.conventions import GRAVITY
from vdc.errors import ParameterError
from vdc.params import VehicleParams
from vdc.validation import instance_argument

__all__ = ["require_roll_stable", "roll_1d"]


def require_roll_stable(vehicle: VehicleParams) -> None:
    """The roll stiffness must exceed the gravity destabilisation m_s g h (static stability).

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle.
    """
    stiffness = vehicle.roll_stiffness_front + vehicle.roll_stiffness_rear
    gravity_term = vehicle.sprung_mass * GRAVITY * vehicle.roll_arm
    if stiffness <= gravity_term:
        raise ParameterError(
            "VehicleParams.roll_stiffness_front + roll_stiffness_rear must exceed "
            f"m_s g h = {gravity_term:.6g} N m/rad for a body that stands upright; "
            f"got {stiffness!r}"
        )


def roll_1d(vehicle: VehicleParams) -> control.StateSpace:
    """Roll model with the lateral-acceleration disturbance and a roll-moment input.

    Parameters
    ----------
    vehicle : VehicleParams
        Sprung mass m_s [kg], roll inertia I_x [kg m²], roll arm h [m], axle roll stiffnesses
        [N m/rad] and dampings [N m s/rad].

    Returns
    -------
    control.StateSpace
        States ``roll_angle`` φ [rad], ``roll_rate`` φ̇ [rad/s]. Inputs ``lateral_acceleration``
        a_y [m/s²] (disturbance) and ``roll_moment`` M_φ [N m] (control). Outputs
        ``roll_angle``, ``roll_rate`` and ``roll_acceleration`` φ̈ [rad/s²]. The steady-state
        roll gradient is φ/a_y = m_s h / (K_φ − m_s g h).
    """
    instance_argument("vehicle", vehicle, VehicleParams)
    require_roll_stable(vehicle)
    v = vehicle
    inertia = v.roll_inertia
    gravity_moment = v.sprung_mass * GRAVITY * v.roll_arm
    stiffness = v.roll_stiffness_front + v.roll_stiffness_rear - gravity_moment
    damping = v.roll_damping_front + v.roll_damping_rear
    acceleration_row = [-stiffness / inertia, -damping / inertia]
    acceleration_inputs = [v.sprung_mass * v.roll_arm / inertia, 1.0 / inertia]
    return named_state_space(
        [[0.0, 1.0], acceleration_row],
        [[0.0, 0.0], acceleration_inputs],
        [[1.0, 0.0], [0.0, 1.0], acceleration_row],
        [[0.0, 0.0], [0.0, 0.0], acceleration_inputs],
        states=("roll_angle", "roll_rate"),
        inputs=("lateral_acceleration", "roll_moment"),
        outputs=("roll_angle", "roll_rate", "roll_acceleration"),
        name="roll_1d", controls=("roll_moment",),
    )
