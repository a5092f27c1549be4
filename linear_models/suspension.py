"""Linear ride models: quarter car, half car (pitch and roll planes) and 7-DOF full car.

All four are one construction (lecture slides 109–128). The sprung body has generalised
coordinates p (heave z_c, and roll φ and/or pitch θ) with mass matrix M_s; the corner heights
of the body are z_s = Gᵀ p with the geometry matrix G; each corner i has a spring k_i, damper
c_i, actuator force u_i between body and wheel, an unsprung mass m_ui and a tyre spring k_ti:

    f   = −K_s (z_s − z_u) − B_s (ż_s − ż_u) + S u      (forces on the body, up positive)
    M_s p̈  = G f + E a_y
    M_u z̈_u = −f + K_t (z_r − z_u)

K_s = diag(k_i) plus the anti-roll-bar coupling k_arb / t² [[1, −1], [−1, 1]] on each axle,
B_s = diag(c_i), K_t = diag(k_ti); S maps the control inputs to corner forces. With
q = (p, z_u):

    M_eq q̈ + B_eq q̇ + K_eq q = L_eq z_r + E_eq a_y + U_eq u
    M_eq = blkdiag(M_s, M_u),  K_eq = [[G K_s Gᵀ, −G K_s], [−K_s Gᵀ, K_s + K_t]],
    B_eq likewise with B_s,   L_eq = [0; K_t],  U_eq = [G S; −S],

and the state is x = (q, q̇): ẋ = [[0, I], [−M_eq⁻¹K_eq, −M_eq⁻¹B_eq]] x + ... (slide 128).

Sign conventions (ISO 8855, z up): heave and displacements up positive, measured from static
equilibrium; roll φ positive with the left side up (z_left = z_c + t/2 φ); pitch θ positive
nose down (z_front = z_c − l_f θ, z_rear = z_c + l_r θ); ``suspension_travel`` = z_s − z_u
(extension positive); ``tire_deflection`` = z_u − z_r; ``dynamic_tire_force`` = k_t (z_r − z_u),
the change of the wheel load from static (positive: more load).

Tyre damping is not modelled here: with road displacement as the input, a damped tyre force
c_t (ż_r − ż_u) needs the road velocity, so a corner with ``tire_damping`` > 0 is rejected.

References
----------
Lecture note #2, slides 109–132. Rajamani, *Vehicle Dynamics and Control*, 2nd ed., 2012,
ch. 9. Gillespie, *Fundamentals of Vehicle Dynamics*, 1992, ch. 5.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Literal

import control
import numpy as np

from linear_models.signals import named_state_space
from vdc.conventions import WHEELS, corner_signal_names
from vdc.errors import ParameterError
from vdc.params import FullCarParams, HalfCarParams, QuarterCarParams, SuspensionCorner
from vdc.validation import choice_argument, instance_argument

__all__ = [
    "HALF_CAR_ROLL_ACTUATORS",
    "ROLL_AXLES",
    "full_car",
    "half_car_pitch",
    "half_car_roll",
    "quarter_car",
]

HALF_CAR_ROLL_ACTUATORS = ("active", "anti_roll_bar")
"""``active``: a force actuator in each corner; ``anti_roll_bar``: one roll moment."""
ROLL_AXLES = ("front", "rear")


@dataclass(frozen=True)
class _Body:
    """The sprung body: generalised coordinates, their inertia and the corner geometry."""

    coordinates: tuple[str, ...]
    velocities: tuple[str, ...]
    accelerations: tuple[str, ...]
    mass_matrix: np.ndarray
    geometry: np.ndarray
    """G: corner heights z_s = Gᵀ p, body loads G f."""


@dataclass(frozen=True)
class _Inputs:
    """Extra body disturbances E (beyond the road) and the control map S to corner forces."""

    disturbance_names: tuple[str, ...]
    disturbance_matrix: np.ndarray
    control_names: tuple[str, ...]
    control_to_corner_forces: np.ndarray


def _require_undamped_tires(corners: Sequence[object], owner: str) -> None:
    for corner in corners:
        if corner.tire_damping != 0.0:
            raise ParameterError(
                f"{owner}: tire_damping must be 0 for the linear models (road displacement is "
                f"their road input, a damped tyre needs the road velocity); got "
                f"{corner.tire_damping!r}"
            )


def _assemble(
    name: str, body: _Body, corners: Sequence[SuspensionCorner | QuarterCarParams],
    suffixes: Sequence[str], coupling_stiffness: np.ndarray, inputs: _Inputs,
) -> control.StateSpace:
    """Build the state-space model of the construction in the module docstring."""
    n_body, n_corner = len(body.coordinates), len(corners)
    g = body.geometry
    k_s = np.diag([c.spring_stiffness for c in corners]) + coupling_stiffness
    b_s = np.diag([c.damping for c in corners])
    k_t = np.diag([c.tire_stiffness for c in corners])
    s = inputs.control_to_corner_forces
    mass = np.zeros((n_body + n_corner, n_body + n_corner))
    mass[:n_body, :n_body] = body.mass_matrix
    mass[n_body:, n_body:] = np.diag([c.unsprung_mass for c in corners])
    stiffness = np.block([[g @ k_s @ g.T, -g @ k_s], [-k_s @ g.T, k_s + k_t]])
    damping = np.block([[g @ b_s @ g.T, -g @ b_s], [-b_s @ g.T, b_s]])
    road = np.vstack([np.zeros((n_body, n_corner)), k_t])
    body_disturbance = np.vstack([
        inputs.disturbance_matrix, np.zeros((n_corner, len(inputs.disturbance_names))),
    ])
    actuator = np.vstack([g @ s, -s])
    forcing = np.hstack([road, body_disturbance, actuator])

    n = n_body + n_corner
    acceleration_state = -np.linalg.solve(mass, np.hstack([stiffness, damping]))  # q̈ from x
    acceleration_input = np.linalg.solve(mass, forcing)                          # q̈ from w, u
    a = np.vstack([np.hstack([np.zeros((n, n)), np.eye(n)]), acceleration_state])
    b = np.vstack([np.zeros((n, forcing.shape[1])), acceleration_input])

    road_names = corner_signal_names("road_displacement", suffixes)
    input_names = (*road_names, *inputs.disturbance_names, *inputs.control_names)
    body_position = np.hstack([np.eye(n_body), np.zeros((n_body, 2 * n - n_body))])
    wheel_position = np.hstack([
        np.zeros((n_corner, n_body)), np.eye(n_corner), np.zeros((n_corner, n)),
    ])
    road_input = np.hstack([np.eye(n_corner), np.zeros((n_corner, len(input_names) - n_corner))])
    no_input = np.zeros((n_corner, len(input_names)))
    body_rows = acceleration_state[:n_body], acceleration_input[:n_body]
    body_velocity = np.hstack([np.zeros((n_body, n)), np.eye(n_body),
                               np.zeros((n_body, n_corner))])
    wheel_velocity = np.hstack([np.zeros((n_corner, n + n_body)), np.eye(n_corner)])
    c_blocks = [
        body_rows[0],                                   # generalised body accelerations
        g.T @ body_rows[0],                             # body acceleration at each corner
        g.T @ body_position - wheel_position,           # suspension travel z_s − z_u
        wheel_position,                                 # tyre deflection z_u − z_r
        -k_t @ wheel_position,                          # dynamic tyre force k_t (z_r − z_u)
        g.T @ body_velocity - wheel_velocity,           # suspension velocity ż_s − ż_u
        g.T @ body_velocity,                            # body velocity at each corner
        np.eye(2 * n),                                  # the states themselves
    ]
    d_blocks = [body_rows[1], g.T @ body_rows[1], no_input, -road_input, k_t @ road_input,
                no_input, no_input, np.zeros((2 * n, len(input_names)))]
    state_names = (
        *body.coordinates, *corner_signal_names("wheel_displacement", suffixes),
        *body.velocities, *corner_signal_names("wheel_velocity", suffixes),
    )
    output_names = [
        *body.accelerations,
        *corner_signal_names("body_acceleration", suffixes),
        *corner_signal_names("suspension_travel", suffixes),
        *corner_signal_names("tire_deflection", suffixes),
        *corner_signal_names("dynamic_tire_force", suffixes),
        *corner_signal_names("suspension_velocity", suffixes),
        *corner_signal_names("body_velocity", suffixes),
        *state_names,
    ]
    if not body.accelerations:  # a single-coordinate body: its acceleration is the corner's,
        c_blocks, d_blocks = c_blocks[1:], d_blocks[1:]  # its velocity the corner's
        del c_blocks[5], d_blocks[5]
        output_names = output_names[:5] + output_names[6:]
    return named_state_space(
        a, b, np.vstack(c_blocks), np.vstack(d_blocks), states=state_names, inputs=input_names,
        outputs=output_names, name=name, controls=inputs.control_names,
    )


def _no_disturbance(n_body: int) -> tuple[tuple[str, ...], np.ndarray]:
    return (), np.zeros((n_body, 0))


def quarter_car(params: QuarterCarParams) -> control.StateSpace:
    """Two-mass quarter car with an active force between body and wheel (slides 111–115).

    Parameters
    ----------
    params : QuarterCarParams
        m_s, m_u [kg], k_s, k_t [N/m], c_s [N s/m]; ``tire_damping`` must be 0.

    Returns
    -------
    control.StateSpace
        States ``body_displacement`` z_s, ``wheel_displacement`` z_u [m], ``body_velocity``,
        ``wheel_velocity`` [m/s]. Inputs ``road_displacement`` z_r [m] (disturbance) and
        ``actuator_force`` u [N] (control, pushes body up and wheel down). Outputs
        ``body_acceleration`` [m/s²], ``suspension_travel``, ``tire_deflection`` [m] and
        ``dynamic_tire_force`` [N].
    """
    instance_argument("params", params, QuarterCarParams)
    _require_undamped_tires([params], "QuarterCarParams")
    body = _Body(
        coordinates=("body_displacement",), velocities=("body_velocity",), accelerations=(),
        mass_matrix=np.array([[params.sprung_mass]]), geometry=np.array([[1.0]]),
    )
    inputs = _Inputs(*_no_disturbance(1), ("actuator_force",), np.array([[1.0]]))
    return _assemble("quarter_car", body, [params], (), np.zeros((1, 1)), inputs)


def half_car_pitch(params: HalfCarParams) -> control.StateSpace:
    """Half car in the pitch plane: body heave and pitch on a front and a rear corner.

    Parameters
    ----------
    params : HalfCarParams
        Half the sprung mass and pitch inertia of ``params.vehicle``, its l_f and l_r [m], and
        the front and rear corners.

    Returns
    -------
    control.StateSpace
        States ``heave`` z_c [m], ``pitch_angle`` θ [rad] (nose down positive),
        ``wheel_displacement_front/rear`` [m] and their rates. Inputs
        ``road_displacement_front/rear`` [m] (disturbance), ``actuator_force_front/rear`` [N]
        (control). Outputs ``heave_acceleration``, ``pitch_acceleration`` and per corner
        ``body_acceleration``, ``suspension_travel``, ``tire_deflection``,
        ``dynamic_tire_force``.

    Notes
    -----
    The road reaches the rear wheel (l_f + l_r) / v_x after the front; that delay belongs to the
    road input, not to this model.
    """
    instance_argument("params", params, HalfCarParams)
    corners = [params.front, params.rear]
    _require_undamped_tires(corners, "HalfCarParams")
    lf, lr = params.vehicle.lf, params.vehicle.lr
    body = _Body(
        coordinates=("heave", "pitch_angle"), velocities=("heave_velocity", "pitch_rate"),
        accelerations=("heave_acceleration", "pitch_acceleration"),
        mass_matrix=np.diag([params.sprung_mass, params.pitch_inertia]),
        geometry=np.array([[1.0, 1.0], [-lf, lr]]),
    )
    suffixes = ("front", "rear")
    inputs = _Inputs(
        *_no_disturbance(2), (corner_signal_names("actuator_force", suffixes)), np.eye(2),
    )
    return _assemble("half_car_pitch", body, corners, suffixes, np.zeros((2, 2)), inputs)


def _anti_roll_bar_coupling(stiffness: float, track: float) -> np.ndarray:
    """Corner stiffness matrix of an anti-roll bar k_arb [N m/rad] on a track t [m].

    The bar twists by the difference of the two suspension travels over the track, and acts on
    the two corners with ± k_arb (d_left − d_right) / t².
    """
    return stiffness / track**2 * np.array([[1.0, -1.0], [-1.0, 1.0]])


def half_car_roll(
    params: FullCarParams, actuator: Literal["active", "anti_roll_bar"] = "active",
    axle: Literal["front", "rear"] = "front",
) -> control.StateSpace:
    """Half car in the roll plane: one axle's share of the body on its left and right corners.

    Parameters
    ----------
    params : FullCarParams
        The axle's corners, track t, passive anti-roll bar and the vehicle's sprung mass, roll
        inertia and roll arm h.
    actuator : {"active", "anti_roll_bar"}
        ``active`` (slide 130): ``actuator_force_left/right`` [N], one per corner.
        ``anti_roll_bar`` (slides 131–132): one ``roll_moment`` M [N m] on the body, applied as
        the couple ±M/t at the two corners (and reacted on the wheels).
    axle : {"front", "rear"}
        The axle modelled. It carries the share l_r/L (front) or l_f/L (rear) of the sprung
        mass m_s and of the roll inertia I_x.

    Returns
    -------
    control.StateSpace
        States ``heave``, ``roll_angle`` φ (left side up positive), ``wheel_displacement_left/
        right`` and their rates. Inputs ``road_displacement_left/right`` [m] and
        ``lateral_acceleration`` a_y [m/s²] (disturbances; a_y rolls the body with the moment
        m h a_y), then the control inputs. Outputs ``heave_acceleration``,
        ``roll_acceleration`` and the corner outputs.

    Notes
    -----
    As on slide 130 the gravity moment m g h φ of the rolled body is not included (the 1-D roll
    and yaw-roll models include it). With the anti-roll-bar actuator the heave motion is
    uncontrollable (the couple has no net vertical force); it is stable.
    """
    instance_argument("params", params, FullCarParams)
    choice_argument("actuator", actuator, HALF_CAR_ROLL_ACTUATORS)
    choice_argument("axle", axle, ROLL_AXLES)
    vehicle = params.vehicle
    if axle == "front":
        corner, track, bar = params.front, vehicle.track_front, params.anti_roll_bar_front
        share = vehicle.lr / vehicle.wheelbase
    else:
        corner, track, bar = params.rear, vehicle.track_rear, params.anti_roll_bar_rear
        share = vehicle.lf / vehicle.wheelbase
    _require_undamped_tires([corner], "FullCarParams")
    mass = share * vehicle.sprung_mass
    body = _Body(
        coordinates=("heave", "roll_angle"), velocities=("heave_velocity", "roll_rate"),
        accelerations=("heave_acceleration", "roll_acceleration"),
        mass_matrix=np.diag([mass, share * vehicle.roll_inertia]),
        geometry=np.array([[1.0, 1.0], [track / 2, -track / 2]]),
    )
    suffixes = ("left", "right")
    lateral = np.array([[0.0], [mass * vehicle.roll_arm]])
    if actuator == "active":
        controls = (corner_signal_names("actuator_force", suffixes)), np.eye(2)
    else:
        controls = ("roll_moment",), np.array([[1.0 / track], [-1.0 / track]])
    inputs = _Inputs(("lateral_acceleration",), lateral, *controls)
    return _assemble(
        f"half_car_roll_{actuator}", body, [corner, corner], suffixes,
        _anti_roll_bar_coupling(bar, track), inputs,
    )


def full_car(params: FullCarParams) -> control.StateSpace:
    """Seven-DOF full car: body heave, roll and pitch on four corners (slides 121–128).

    Parameters
    ----------
    params : FullCarParams
        Sprung mass m_s, roll and pitch inertias I_x, I_y, l_f, l_r and the track widths from
        ``params.vehicle``; front and rear corners; passive anti-roll bars [N m/rad].

    Returns
    -------
    control.StateSpace
        States ``heave`` [m], ``roll_angle`` and ``pitch_angle`` [rad],
        ``wheel_displacement_<corner>`` [m] and their rates (corners ``fl, fr, rl, rr``).
        Inputs ``road_displacement_<corner>`` [m] (disturbance), ``actuator_force_<corner>``
        [N] (control). Outputs ``heave_acceleration``, ``roll_acceleration``,
        ``pitch_acceleration`` and per corner ``body_acceleration``, ``suspension_travel``,
        ``tire_deflection``, ``dynamic_tire_force``.

    Notes
    -----
    The geometry matrix (slide 124, with ISO signs) has the columns fl, fr, rl, rr:

        G = [[1, 1, 1, 1], [t_f/2, −t_f/2, t_r/2, −t_r/2], [−l_f, −l_f, l_r, l_r]].
    """
    instance_argument("params", params, FullCarParams)
    corners = [params.front, params.front, params.rear, params.rear]
    _require_undamped_tires(corners, "FullCarParams")
    v = params.vehicle
    half_front, half_rear = v.track_front / 2, v.track_rear / 2
    body = _Body(
        coordinates=("heave", "roll_angle", "pitch_angle"),
        velocities=("heave_velocity", "roll_rate", "pitch_rate"),
        accelerations=("heave_acceleration", "roll_acceleration", "pitch_acceleration"),
        mass_matrix=np.diag([v.sprung_mass, v.roll_inertia, v.pitch_inertia]),
        geometry=np.array([
            [1.0, 1.0, 1.0, 1.0],
            [half_front, -half_front, half_rear, -half_rear],
            [-v.lf, -v.lf, v.lr, v.lr],
        ]),
    )
    suffixes = WHEELS
    axle_zeros = np.zeros((2, 2))
    coupling = np.block([
        [_anti_roll_bar_coupling(params.anti_roll_bar_front, v.track_front), axle_zeros],
        [axle_zeros, _anti_roll_bar_coupling(params.anti_roll_bar_rear, v.track_rear)],
    ])
    inputs = _Inputs(
        *_no_disturbance(3), (corner_signal_names("actuator_force", suffixes)), np.eye(4),
    )
    return _assemble("full_car", body, corners, suffixes, coupling, inputs)
