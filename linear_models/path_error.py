"""Linear bicycle model in path-error coordinates: the lateral path-tracking model.

With e_y the lateral distance of the centre of gravity from the path (left positive), e_ψ the
heading relative to the path tangent and κ the path curvature [1/m], for small errors at
constant v_x (Rajamani 2012, sec. 2.5, written in v_y instead of ė_y):

    ė_y = v_y + v_x e_ψ
    ė_ψ = r − v_x κ
    (v̇_y, ṙ) = the bicycle model (:func:`linear_models.bicycle`)

States ``lateral_error`` [m], ``heading_error`` [rad], ``vy`` [m/s],
``yaw_rate`` [rad/s]. Inputs ``steer_front`` [rad] (here the controller's command, e.g. of a
lane-keeping MPC: pass ``inputs=("steer_front",)`` to the design) and ``path_curvature``
[1/m] (a measured disturbance). Outputs: the states.
"""

from __future__ import annotations

import control
import numpy as np

from linear_models.bicycle import bicycle
from linear_models.signals import named_state_space
from vdc.params import VehicleParams

__all__ = ["path_error_bicycle"]

STATES = ("lateral_error", "heading_error", "vy", "yaw_rate")


def path_error_bicycle(vehicle: VehicleParams, vx: float) -> control.StateSpace:
    """The bicycle model at ``vx`` [m/s] augmented with the path errors (e_y, e_ψ).

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle.
    vx : float
        Speed [m/s].

    Returns
    -------
    control.StateSpace
        States (e_y, e_ψ, v_y, r); inputs ``steer_front``, ``path_curvature``.

    """
    lateral = bicycle(vehicle, vx)
    steer = list(lateral.input_labels).index("steer_front")
    a_lateral = np.asarray(lateral.A)
    b_steer = np.asarray(lateral.B)[:, steer]
    a = np.zeros((4, 4))
    a[0, 1], a[0, 2] = vx, 1.0  # ė_y = v_y + v_x e_ψ
    a[1, 3] = 1.0               # ė_ψ = r − v_x κ
    a[2:, 2:] = a_lateral
    b = np.zeros((4, 2))
    b[2:, 0] = b_steer
    b[1, 1] = -vx
    return named_state_space(a, b, np.eye(4), np.zeros((4, 2)), states=STATES,
                             inputs=("steer_front", "path_curvature"), outputs=STATES,
                             name="path_error_bicycle", controls=("steer_front",))
