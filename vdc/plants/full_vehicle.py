"""Full vehicle, 14 degrees of freedom: the suspension carries the tyre loads.

The planar car (v_x, v_y, r and its pose), the sprung body's heave z, roll φ and pitch θ,
each wheel's suspension travel s_i (the unsprung masses) and its spin ω_i, the ride and
handling plants in one (the layout of the 14-DOF reference models: MATLAB's Vehicle Dynamics
Blockset, CarSim's standard car). Written as
positions of the bodies and points (the kinematics) and the forces on them; the equations of
motion are generated from them by Kane's method,

    Σ_bodies [m V_kᵀ a + Ω_kᵀ (I α + ω × I ω)] = Σ_forces F · V_k,   k = 1 … 10

(T. R. Kane, D. A. Levinson, *Dynamics: Theory and Applications*, 1985), with the
partial velocities V_k = ∂v/∂u_k and Ω_k = ∂ω/∂u_k taken by CasADi from the positions, so
the equations hold the exact kinematics and conserve the mechanical energy where the forces
do no work (tests/test_full_vehicle.py checks the energy balance).

**Kinematics.** The vehicle frame V moves with the planar pose (X, Y, ψ); its origin O is under
the vehicle's centre of gravity (:class:`~vdc.params.VehicleParams` ``lf``, ``lr``: the whole
car's). The body rotates by R = R_y(θ) R_x(φ) about B, a point of the roll axis at height
h_rc + z above O (``roll_center_height``). Each wheel swings about the roll axis, by the
angle −s_i / y_i for a travel s_i (a swing arm pivoted at the roll centre): the contact
patch's path relative to the body is a circle about the roll centre, its velocity relative to
the body across the line to it, so the roll centre is where the lines of an axle's two
contact patches meet (Milliken & Milliken 1995, ch. 17) at every roll angle: a wheel
moving up relative to the body (bump) moves outwards by 2 h_rc / t of its travel. So a
lateral tyre force loads the tyres through the links at once (the geometric transfer
F_y h_rc / t of an axle), the body's roll moment about the roll axis goes through the springs
and bars (the elastic transfer), and the whole car's overturning moment is the tyres' load
difference. The wheel's camber (the body's roll and its swing) is not fed to the tyre.

**Masses.** The unsprung masses (:class:`~vdc.params.SuspensionCorner` ``unsprung_mass``)
are points at the wheel centres, at the wheel radius R; the sprung mass m_s is placed so that
the whole car's centre of gravity is at O and at ``cg_height``: x_s = −Σ m_u x_i / m_s,
h_s = (m h_cg − Σ m_u R) / m_s. Its inertia about the roll axis is ``roll_inertia``, about
its centre ``pitch_inertia``, and the yaw inertia of the whole car ``yaw_inertia``. The
masses must add up: ``mass`` = ``sprung_mass`` + Σ m_u.

**Forces.** Suspension per corner: a spring with its static preload, of a rate on the arm
that makes the wheel rate k_s (:attr:`FullVehicle.spring_rates`), progressive by k_s p s³
(:class:`SuspensionNonlinearity` ``spring_progression``), damper c_s
(``rebound_ratio`` × c_s in rebound), bump and rebound stops (:class:`SuspensionNonlinearity`),
the actuator force ``actuator_force_<w>``; anti-roll bars k_arb / t² (s_l − s_r) per axle and
their active moments ``roll_moment_front/rear``. Tyres: the vertical force
k_t max(δ, 0) from the deflection δ of the contact point against the road under it
(``road_displacement_<w>``: lift-off when δ ≤ 0), the tyre model's F_x, F_y at that load and
the slips of the contact point's velocity (:func:`vdc.conventions.longitudinal_slip`,
slip angles as :class:`~vdc.plants.PlanarVehicle`), optionally transient
(:mod:`vdc.plants.tire_lag`), with the wheel spins' equation of the planar car; the drive,
brake and rolling-resistance torques act between a wheel and its carrier, which takes the
reaction to the spin's acceleration. The aerodynamic drag acts at the sprung centre of
gravity. Gravity acts on every mass. Zero states are the static equilibrium on a level road.

**The road under the wheels.** Without a ``road`` the road heights are the inputs
``road_displacement_<w>``. With ``road`` = (left, right) :class:`~vdc.maneuvers.roads.RoadProfile`
tracks, each contact point reads its track at the distance it has travelled over the ground,
s_w = X_w − x_fl (its ground x less the front axle's at rest: the front wheels start at 0, the
rear at −L, as :func:`~vdc.maneuvers.roads.wheel_road_inputs`), by linear interpolation (0
off the profile, as ``RoadProfile``), and ``road_displacement_<w>`` are outputs. So the
road a braking or turning car meets is the one under its wheels where they are: a schedule in
time at the start speed would run the road past a slowing car at that speed.
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from vdc import backend as bk
from vdc.conventions import (
    CONTROL_INPUT,
    GRAVITY,
    MEASURED_DISTURBANCE,
    PARAMETER,
    V_MIN,
    WHEELS,
    Corners,
    corner_positions,
    corner_signal_names,
    longitudinal_slip,
)
from vdc.errors import ParameterError
from vdc.params import FullCarParams
from vdc.params.presets import preset
from vdc.plants.base import Plant
from vdc.plants.four_wheels import (
    PLANAR_OUTPUTS,
    axle_relaxation_lengths,
    axle_rest_slopes,
    driver_inputs,
    lag_state_names,
    road_friction_by_wheel,
    tire_validity_limits,
    wheel_tire_forces,
)
from vdc.plants.ride import CORNER_OUTPUTS, SuspensionNonlinearity
from vdc.plants.tire_lag import (
    lag_rate,
    refuse_lengths_without_lag,
)
from vdc.plants.wheel import standstill_spin_rate, tire_spin_rate_bound, wheel_spin_acceleration
from vdc.tires import TireModel
from vdc.tires.axle_tires import axle_tires, plant_tires
from vdc.tires.base import mounted
from vdc.validation import instance_argument, positive_argument
from vdc.validity import ValidityLimit

__all__ = ["FullVehicle"]

COORDINATES = ("x_position", "y_position", "yaw_angle", "heave", "roll_angle", "pitch_angle",
               *corner_signal_names("suspension_travel"))
"""The generalised coordinates q: the pose, the body's heave, roll and pitch, the travels."""
SPEEDS = ("vx", "vy", "yaw_rate", "heave_velocity", "roll_rate", "pitch_rate",
          *corner_signal_names("suspension_velocity"))
"""The generalised speeds u: planar velocities in the vehicle frame, then the q̇ of the rest."""
ROAD_EDGE = 1e-6
"""[m] Where the road's interpolation steps to 0 just off a profile's ends (as ``np.interp``
with 0 outside); the level beyond is held for :data:`ROAD_BEYOND`."""
ROAD_BEYOND = 1e6
"""[m] How far past a profile's ends the road's interpolation grid reaches (level, 0)."""
ROLLOVER_LIFT = 0.02
"""[m] How high both wheels of one side may be off the road (output ``side_lift``): the car then
turns about its outer contact patches by about 0.7°, which the planar frame cannot follow. A
rough road's bump lifting both inner wheels of a cornering car for a few milliseconds, by a
fraction of a millimetre, is inside it."""
MASS_AGREEMENT = 1e-6
"""Relative gap allowed between ``mass`` and ``sprung_mass`` plus the unsprung masses."""


def _rotation_x(angle):
    c, s = ca.cos(angle), ca.sin(angle)
    return ca.vertcat(ca.horzcat(1, 0, 0), ca.horzcat(0, c, -s), ca.horzcat(0, s, c))


def _rotation_y(angle):
    c, s = ca.cos(angle), ca.sin(angle)
    return ca.vertcat(ca.horzcat(c, 0, s), ca.horzcat(0, 1, 0), ca.horzcat(-s, 0, c))


def _rotation_z(angle):
    c, s = ca.cos(angle), ca.sin(angle)
    return ca.vertcat(ca.horzcat(c, -s, 0), ca.horzcat(s, c, 0), ca.horzcat(0, 0, 1))


@dataclass(frozen=True)
class _Layout:
    """The car's masses and geometry (module text), all in SI units."""

    x: Corners            # wheel positions ahead of O [m]
    y: Corners            # to the left of O [m]
    unsprung: Corners     # m_u [kg]
    sprung_x: float       # x_s [m]
    sprung_height: float  # h_s [m]
    inertia: tuple[float, float, float]  # body I_xx, I_yy, I_zz about its centre [kg m²]
    static_loads: Corners  # F_z0 [N]


@dataclass(frozen=True, kw_only=True)
class FullVehicle(Plant):
    """The 14-DOF car (module text): PlanarVehicle's signals and FullCar's, by the same names.

    Parameters
    ----------
    params : FullCarParams
        The car (default the ``passenger_full_car`` preset): its
        :class:`~vdc.params.VehicleParams` (masses, inertias, geometry, the axle cornering
        stiffnesses the tyres are fitted to, the roll centre) and its suspension
        corners and anti-roll bars. The vehicle's ``roll_stiffness_*`` and ``roll_damping_*``
        must be those of the springs, bars and dampers (the planar plant's stand-in for them):
        one car, one roll stiffness.
    tire, tire_rear : TireModel, optional
        As :class:`~vdc.plants.PlanarVehicle`.
    cornering_stiffness : {"auto", "vehicle", "tires"}
        As :class:`~vdc.plants.PlanarVehicle`.
    nonlinearity : SuspensionNonlinearity
        Rebound damping and the bump and rebound stops.
    rear_steer : bool
        Add the input ``steer_rear`` [rad].
    transient_tires : bool
        As :class:`~vdc.plants.PlanarVehicle` (:mod:`vdc.plants.tire_lag`).
    relaxation_length_longitudinal, relaxation_length_lateral : float, optional
        As :class:`~vdc.plants.PlanarVehicle`.
    road : tuple of RoadProfile, optional
        The (left, right) tracks the contact points run on (module text); without it the
        road heights are the inputs ``road_displacement_<w>``.
    v_min : float
        Low-speed regularisation of the slips [m/s].

    Notes
    -----
    **Signals.** States: the pose, ``vx``, ``vy``, ``yaw_rate``, ``heave`` z_B [m] (of the roll
    axis), ``roll_angle``, ``pitch_angle`` [rad], ``suspension_travel_<w>`` s [m] (extension
    positive, from static), their rates (``heave_velocity``, ``roll_rate``, ``pitch_rate``,
    ``suspension_velocity_<w>``), ``wheel_speed_<w>`` (+ the tyre lags). Inputs: PlanarVehicle's
    with roll (``steer_front``, ``drive_torque_<w>``, ``brake_torque_<w>``, ``mu_<w>``,
    ``yaw_moment``, ``roll_moment_front/rear``) and FullCar's (``road_displacement_<w>``,
    ``actuator_force_<w>``). Outputs: PlanarVehicle's with roll and FullCar's (``heave`` there
    is the sprung centre of gravity's, ``wheel_displacement_<w>`` the wheel centre's).
    """

    params: FullCarParams = field(default_factory=lambda: preset("passenger_full_car"))
    tire: TireModel | None = None
    tire_rear: TireModel | None = None
    cornering_stiffness: str = "auto"
    nonlinearity: SuspensionNonlinearity = field(default_factory=SuspensionNonlinearity)
    rear_steer: bool = False
    transient_tires: bool = False
    relaxation_length_longitudinal: float | None = None
    relaxation_length_lateral: float | None = None
    road: tuple | None = None
    v_min: float = V_MIN

    def __post_init__(self) -> None:
        instance_argument("params", self.params, FullCarParams)
        if self.road is not None:
            object.__setattr__(self, "road", _checked_road(self.road))
        instance_argument("nonlinearity", self.nonlinearity, SuspensionNonlinearity)
        positive_argument("v_min", self.v_min, "m/s")
        for corner in (self.params.front, self.params.rear):
            if corner.tire_damping != 0.0:
                raise ParameterError("FullVehicle: tire_damping must be 0 (not modelled); got "
                                     f"{corner.tire_damping!r}")
        tire, vehicle = plant_tires(self.params.vehicle, self.tire, self.tire_rear,
                                    self.cornering_stiffness)
        object.__setattr__(self, "tire", tire)
        object.__setattr__(self, "params", dataclasses.replace(self.params, vehicle=vehicle))
        _ = self.axle_tires
        _ = self._layout  # the masses and the roll stiffness checked here
        refuse_lengths_without_lag(self)
        _ = self.relaxation_lengths

    # ------------------------------------------------------------------ the car
    @property
    def vehicle(self):
        """The :class:`~vdc.params.VehicleParams` (with the fitted cornering stiffnesses)."""
        return self.params.vehicle

    def bicycle_parameters(self):
        """The vehicle as :meth:`PlanarVehicle.bicycle_parameters
        <vdc.plants.PlanarVehicle.bicycle_parameters>`: its axle cornering stiffnesses are the
        tyres' as the plant runs them at the static loads, what an ESC or an LQR is designed
        on."""
        return self.vehicle

    @functools.cached_property
    def axle_tires(self) -> tuple[TireModel, TireModel]:
        """(front, rear) tyres as the plant runs them (:func:`vdc.tires.axle_tires.axle_tires`)."""
        rear = self.tire if self.tire_rear is None else self.tire_rear
        return axle_tires(self.vehicle, self.tire, rear)

    def _corners(self) -> Corners:
        p = self.params
        return Corners(p.front, p.front, p.rear, p.rear)

    @functools.cached_property
    def _layout(self) -> _Layout:
        v = self.vehicle
        corners = self._corners()
        unsprung = Corners(*(c.unsprung_mass for c in corners))
        total = v.sprung_mass + sum(unsprung)
        if abs(total - v.mass) > MASS_AGREEMENT * v.mass:
            raise ParameterError(
                f"FullVehicle: the masses do not add up: sprung_mass {v.sprung_mass:g} kg + the "
                f"unsprung masses {sum(unsprung):g} kg = {total:g} kg, but mass = {v.mass:g} kg")
        disagreements = self.params.roll_disagreements()
        if disagreements:
            name, (planar, own) = next(iter(disagreements.items()))
            raise ParameterError(
                f"FullVehicle: VehicleParams.{name} = {planar:g} but the suspension gives "
                f"{own:g} (springs, bars and dampers at the track): one car has one; set "
                f"{name} = {own:g} (FullCarParams.with_roll_from_suspension())")
        x, y = corner_positions(v)
        sprung_x = -sum(m * xi for m, xi in zip(unsprung, x, strict=True)) / v.sprung_mass
        sprung_height = (v.mass * v.cg_height - sum(unsprung) * v.wheel_radius) / v.sprung_mass
        arm = sprung_height - v.roll_center_height
        if arm <= 0:
            raise ParameterError(
                f"FullVehicle: the sprung centre of gravity ({sprung_height:.4g} m) must be above "
                f"the roll centre ({v.roll_center_height:g} m)")
        roll = v.roll_inertia - v.sprung_mass * arm**2
        yaw = (v.yaw_inertia - v.sprung_mass * sprung_x**2
               - sum(m * (xi**2 + yi**2) for m, xi, yi in zip(unsprung, x, y, strict=True)))
        for name, value, what in (("roll_inertia", roll, "m_s h'² about the roll axis"),
                                  ("yaw_inertia", yaw, "the unsprung masses' share")):
            if value <= 0:
                raise ParameterError(f"FullVehicle: VehicleParams.{name} leaves the body no "
                                     f"inertia of its own after {what} ({value:.4g} kg m²)")
        return _Layout(x, y, unsprung, sprung_x, sprung_height,
                       (roll, v.pitch_inertia, yaw), Corners(*v.static_wheel_loads))

    # ------------------------------------------------------------------ signal names
    @functools.cached_property
    def relaxation_lengths(self) -> Corners:
        """Per wheel the :class:`~vdc.plants.tire_lag.RelaxationLengths` its tyre lags by."""
        return axle_relaxation_lengths(self, self.axle_tires, self.vehicle)

    @functools.cached_property
    def static_tire_loads(self) -> np.ndarray:
        """Each tyre's load at rest, F_z0 [N] (fl, fr, rl, rr): the static axle split."""
        return np.array(self._layout.static_loads)

    @functools.cached_property
    def spring_rates(self) -> Corners:
        """The rate of each spring on its arm [N/m]: the wheel rate k_s (as a kinematics and
        compliance rig measures it, force at the contact patch over its travel) plus what the
        arm's geometry takes away: the static load's and the unsprung weight's moments about the
        pivot turn with the arm, k = k_s + (F_z0 h_rc + m_u g (R − h_rc)) / y_i², 5 % of k_s on
        the sedan. So the wheel rate of the car is k_s, as the ride plants have it."""
        v, layout = self.vehicle, self._layout
        return Corners(*(
            corner.spring_stiffness + (load * v.roll_center_height + mass * GRAVITY
                                       * (v.wheel_radius - v.roll_center_height)) / y**2
            for corner, load, mass, y in zip(self._corners(), layout.static_loads,
                                             layout.unsprung, layout.y, strict=True)))

    @functools.cached_property
    def static_spring_forces(self) -> Corners:
        """Each spring's force at rest [N]: its wheel's static load less the unsprung weight,
        F_z0 − m_u g (its compression from free length is this over k_s)."""
        layout = self._layout
        return Corners(*(load - mass * GRAVITY for load, mass in
                         zip(layout.static_loads, layout.unsprung, strict=True)))

    @functools.cached_property
    def _static_deflection(self) -> Corners:
        """Each tyre's deflection at rest, F_z0 / k_t [m]: the wheel centre is at the wheel
        radius R above the contact point, on which the tyre's forces act, and the tyre's
        deflection is this plus the road's height above that point."""
        return Corners(*(load / c.tire_stiffness for load, c in
                         zip(self._layout.static_loads, self._corners(), strict=True)))

    @functools.cached_property
    def _rest_slopes(self) -> Corners:
        return axle_rest_slopes(self.axle_tires, self.vehicle)

    @functools.cached_property
    def state_names(self) -> tuple[str, ...]:
        return (*COORDINATES, *SPEEDS, *corner_signal_names("wheel_speed"),
                *lag_state_names(self.relaxation_lengths))

    @functools.cached_property
    def input_names(self) -> tuple[str, ...]:
        roads = () if self.road is not None else corner_signal_names("road_displacement")
        return (driver_inputs(self.rear_steer) + ("roll_moment_front", "roll_moment_rear")
                + roads + corner_signal_names("actuator_force"))

    @functools.cached_property
    def output_names(self) -> tuple[str, ...]:
        names = PLANAR_OUTPUTS + ("side_lift", "roll_angle", "roll_rate", "heave",
                                  "pitch_angle", "heave_velocity", "pitch_rate",
                                  "heave_acceleration", "roll_acceleration",
                                  "pitch_acceleration")
        for base in (*CORNER_OUTPUTS, "wheel_displacement", "wheel_velocity"):
            names += corner_signal_names(base)
        if self.road is not None:
            names += corner_signal_names("road_displacement")
        return names

    def default_input(self) -> dict[str, float]:
        values = dict.fromkeys(self.input_names, 0.0)
        values.update(dict.fromkeys(corner_signal_names("mu"), 1.0))
        return values

    def declared_road_friction(self) -> dict[str, tuple[str, ...]]:
        """``mu_<wheel>``: the road under each wheel."""
        return road_friction_by_wheel()

    def declared_input_roles(self) -> dict[str, str]:
        """The driver's steer and the road act, μ is a parameter; the rest is commanded."""
        roles = dict.fromkeys(self.input_names, CONTROL_INPUT)
        roles["steer_front"] = MEASURED_DISTURBANCE
        roles.update(dict.fromkeys(corner_signal_names("mu"), PARAMETER))
        if self.road is None:
            roles.update(dict.fromkeys(corner_signal_names("road_displacement"),
                                       MEASURED_DISTURBANCE))
        return roles

    def initial_state(self, speed: float = 0.0) -> np.ndarray:
        """Straight running at ``speed`` [m/s] in the static equilibrium, wheels rolling free."""
        state = dict.fromkeys(self.state_names, 0.0)
        state["vx"] = float(speed)
        for name in corner_signal_names("wheel_speed"):
            state[name] = float(speed) / self.vehicle.wheel_radius
        return np.array([state[name] for name in self.state_names])

    def validity_limits(self) -> tuple[ValidityLimit, ...]:
        """Both wheels of one side more than :data:`ROLLOVER_LIFT` off the road is a rollover
        the model does not follow; the slips within the range of a small-slip tyre model."""
        return (ValidityLimit("side_lift", upper=ROLLOVER_LIFT,
                              reason="both wheels of one side are off the road: the vehicle "
                                     "is rolling over"), *tire_validity_limits(self.axle_tires))

    def stiff_modes(self, x, u):
        """Each wheel's spin mode at rest and the tyre lags (as PlanarVehicle)."""
        return self._wheel_rates(x, u, explicit=False)

    def explicit_step_bounds(self, x, u):
        """Each steady tyre's slope at zero slip (:func:`vdc.plants.wheel.tire_spin_rate_bound`)."""
        return self._wheel_rates(x, u, explicit=True)

    def _wheel_rates(self, x, u, explicit: bool) -> dict:
        v = self.vehicle
        kinematics = self._kinematics(x, u)
        rates = {}
        for i, wheel in enumerate(WHEELS):
            load, heading = kinematics["normal_load"][i], kinematics["heading_speed"][i]
            lengths = self.relaxation_lengths[i]
            if explicit:
                if not lengths.longitudinal:
                    rates[f"wheel_speed_{wheel}"] = tire_spin_rate_bound(
                        self._rest_slopes[i][0], self._layout.static_loads[i], load, heading,
                        wheel_radius=v.wheel_radius, wheel_inertia=v.wheel_inertia,
                        v_min=self.v_min)
                continue
            rates[f"wheel_speed_{wheel}"] = standstill_spin_rate(
                getattr(u, f"brake_torque_{wheel}"), load, wheel_radius=v.wheel_radius,
                wheel_inertia=v.wheel_inertia, rolling_resistance=v.rolling_resistance)
            for name, length in ((f"lagged_slip_{wheel}", lengths.longitudinal),
                                 (f"lagged_slip_angle_{wheel}", lengths.lateral)):
                if length:
                    rates[name] = lag_rate(heading, length, self.v_min)
        return rates

    # ------------------------------------------------------------------ kinematics
    def _positions(self, q: dict):
        """Inertial positions of the sprung centre, the wheel centres and the contact points,
        and the body's rotation, as functions of the coordinates ``q`` (by name)."""
        v, layout = self.vehicle, self._layout
        yaw = _rotation_z(q["yaw_angle"])
        body = ca.mtimes(_rotation_y(q["pitch_angle"]), _rotation_x(q["roll_angle"]))
        origin = ca.vertcat(q["x_position"], q["y_position"], 0)
        axis_point = ca.vertcat(0, 0, v.roll_center_height + q["heave"])

        def inertial(point_in_body):
            return origin + ca.mtimes(yaw, axis_point + ca.mtimes(body, point_in_body))

        sprung = inertial(ca.vertcat(layout.sprung_x, 0,
                                     layout.sprung_height - v.roll_center_height))
        wheels, contacts, attachments = [], [], []
        for i, wheel in enumerate(WHEELS):
            swing = _rotation_x(-q[f"suspension_travel_{wheel}"] / layout.y[i])
            centre = ca.vertcat(layout.x[i], layout.y[i], v.wheel_radius - v.roll_center_height)
            contact = ca.vertcat(layout.x[i], layout.y[i], -v.roll_center_height)
            wheels.append(inertial(ca.mtimes(swing, centre)))
            contacts.append(inertial(ca.mtimes(swing, contact)))
            attachments.append(inertial(ca.vertcat(layout.x[i], layout.y[i], 0)))
        return sprung, wheels, contacts, attachments, ca.mtimes(yaw, body)

    def _symbolic_model(self):
        """The equations of motion by Kane's method: (q, u) symbols, the mass matrix, the
        velocity terms, and the velocities and partial velocities of every point."""
        q_sym = ca.SX.sym("q", len(COORDINATES))
        u_sym = ca.SX.sym("u", len(SPEEDS))
        q = dict(zip(COORDINATES, ca.vertsplit(q_sym), strict=True))
        u = dict(zip(SPEEDS, ca.vertsplit(u_sym), strict=True))
        psi = q["yaw_angle"]
        q_dot = ca.vertcat(u["vx"] * ca.cos(psi) - u["vy"] * ca.sin(psi),
                           u["vx"] * ca.sin(psi) + u["vy"] * ca.cos(psi),
                           *ca.vertsplit(u_sym)[2:])
        sprung, wheels, contacts, attachments, rotation = self._positions(q)
        return q_sym, u_sym, q_dot, sprung, wheels, contacts, attachments, rotation

    @functools.cached_property
    def _kane(self) -> ca.Function:
        """CasADi function (q, u, forces at the points) → (M, the velocity terms, ...)."""
        q, u, q_dot, sprung, wheels, contacts, attachments, rotation = self._symbolic_model()
        layout = self._layout

        def velocity(point):
            return ca.mtimes(ca.jacobian(point, q), q_dot)

        def partial(point):
            return ca.jacobian(velocity(point), u)

        def bias(point):  # the acceleration at u̇ = 0
            return ca.mtimes(ca.jacobian(velocity(point), q), q_dot)

        # angular velocity in body axes: ω× = Rᵀ Ṙ
        rotation_dot = ca.reshape(ca.mtimes(ca.jacobian(ca.vec(rotation), q), q_dot), 3, 3)
        skew = ca.mtimes(rotation.T, rotation_dot)
        omega = ca.vertcat(skew[2, 1], skew[0, 2], skew[1, 0])
        omega_partial = ca.jacobian(omega, u)
        omega_bias = ca.mtimes(ca.jacobian(omega, q), q_dot)
        inertia = ca.diag(ca.vertcat(*layout.inertia))

        masses = [(self.vehicle.sprung_mass, sprung),
                  *zip(layout.unsprung, wheels, strict=True)]
        matrix = ca.mtimes([omega_partial.T, inertia, omega_partial])
        terms = ca.mtimes(omega_partial.T, ca.mtimes(inertia, omega_bias)
                          + ca.cross(omega, ca.mtimes(inertia, omega)))
        for mass, point in masses:
            v_partial = partial(point)
            matrix += mass * ca.mtimes(v_partial.T, v_partial)
            terms += mass * ca.mtimes(v_partial.T, bias(point))
        outputs = [matrix, terms, omega, omega_partial,
                   *(partial(p) for p in (sprung, *wheels, *contacts)),
                   *(velocity(p) for p in (sprung, *wheels, *contacts, *attachments)),
                   *(p for p in (sprung, *wheels, *contacts, *attachments)),
                   *(bias(p) for p in (sprung, *wheels, *attachments)),
                   *(partial(p) for p in attachments)]
        return ca.Function("kane", [q, u], outputs)

    def _kinematics(self, x, u) -> dict:
        """Positions, velocities and the tyre loads and slips at the state (symbols)."""
        q = ca.vertcat(*(getattr(x, n) for n in COORDINATES))
        speeds = ca.vertcat(*(getattr(x, n) for n in SPEEDS))
        values = self._kane(q, speeds)
        matrix, terms, _, omega_partial = values[:4]
        rest = list(values[4:])
        n = len(WHEELS)

        def take(count):
            taken = rest[:count]
            del rest[:count]
            return taken

        partials = take(1 + 2 * n)
        velocities = take(1 + 3 * n)
        points = take(1 + 3 * n)
        biases = take(1 + 2 * n)
        attachment_partials = take(n)
        psi = x.yaw_angle
        to_vehicle = ca.horzcat(ca.vertcat(ca.cos(psi), -ca.sin(psi)),
                                ca.vertcat(ca.sin(psi), ca.cos(psi)))  # inertial xy → V
        steer_rear = u.steer_rear if self.rear_steer else 0.0
        steer = Corners(u.steer_front, u.steer_front, steer_rear, steer_rear)
        contact_v = [ca.mtimes(to_vehicle, velocities[1 + n + i][:2]) for i in range(n)]
        heading = Corners(*(cv[0] * ca.cos(d) + cv[1] * ca.sin(d)
                            for cv, d in zip(contact_v, steer, strict=True)))
        road = Corners(*(self._road_height(u, w, points[1 + n + i][0])
                         for i, w in enumerate(WHEELS)))
        deflection = Corners(*(road[i] - points[1 + n + i][2] + self._static_deflection[i]
                               for i in range(n)))
        loads = Corners(*(bk.maximum(c.tire_stiffness * d, 0.0)
                          for c, d in zip(self._corners(), deflection, strict=True)))
        return {"matrix": matrix, "terms": terms, "omega_partial": omega_partial,
                "partials": partials,
                "velocities": velocities, "points": points, "biases": biases,
                "attachment_partials": attachment_partials, "contact_velocity": contact_v,
                "heading_speed": heading, "steer": steer, "deflection": deflection,
                "normal_load": loads, "road": road}

    @functools.cached_property
    def _road_tracks(self) -> tuple[ca.Function, ca.Function]:
        """(left, right) road height [m] against the distance along the track [m]: linear
        interpolation of each profile, 0 off its ends (:data:`ROAD_EDGE`)."""
        tracks = []
        for side, profile in zip(("left", "right"), self.road, strict=True):
            start, end = profile.distance[0], profile.distance[-1]
            grid = np.concatenate([[start - ROAD_BEYOND, start - ROAD_EDGE], profile.distance,
                                   [end + ROAD_EDGE, end + ROAD_BEYOND]])
            heights = np.concatenate([[0.0, 0.0], profile.height, [0.0, 0.0]])
            tracks.append(ca.interpolant(f"road_{side}", "linear", [grid], heights,
                                         {"lookup_mode": ["binary"]}))
        return tuple(tracks)

    def _road_height(self, u, wheel: str, ground_x):
        """The road's height under ``wheel``'s contact point at ground x ``ground_x`` [m]."""
        if self.road is None:
            return getattr(u, f"road_displacement_{wheel}")
        left, right = self._road_tracks
        track = left if wheel in ("fl", "rl") else right
        return track(ground_x - self._layout.x.fl)

    # ------------------------------------------------------------------ physics
    def equations(self, x, u):
        k = self._kinematics(x, u)
        v, layout, nl = self.vehicle, self._layout, self.nonlinearity
        n = len(WHEELS)
        psi = x.yaw_angle
        from_vehicle = ca.horzcat(ca.vertcat(ca.cos(psi), ca.sin(psi), 0),
                                  ca.vertcat(-ca.sin(psi), ca.cos(psi), 0),
                                  ca.vertcat(0, 0, 1))  # V → inertial
        front, rear = self.axle_tires
        tires = Corners(mounted(front, "left"), mounted(front, "right"),
                        mounted(rear, "left"), mounted(rear, "right"))
        generalized = ca.SX.zeros(len(SPEEDS))
        out, x_dot = {}, {}

        # tyres at the contact points
        for i, wheel in enumerate(WHEELS):
            cv = k["contact_velocity"][i]
            delta = k["steer"][i]
            cos_d, sin_d = ca.cos(delta), ca.sin(delta)
            heading = k["heading_speed"][i]
            omega = getattr(x, f"wheel_speed_{wheel}")
            kappa = longitudinal_slip(omega, v.wheel_radius, heading, self.v_min)
            alpha = delta - bk.arctan(cv[1] / bk.safe_positive(bk.abs_(cv[0]), self.v_min))
            load = k["normal_load"][i]
            forces, lags = wheel_tire_forces(
                tires[i], wheel, x, (kappa, alpha),
                (load, getattr(u, f"mu_{wheel}"), ca.sqrt(cv[0] ** 2 + cv[1] ** 2)), heading,
                self.relaxation_lengths[i], self._rest_slopes[i], self.v_min)
            x_dot.update(lags)
            force_vehicle = ca.vertcat(forces.Fx * cos_d - forces.Fy * sin_d,
                                       forces.Fx * sin_d + forces.Fy * cos_d, load)
            generalized += ca.mtimes(k["partials"][1 + n + i].T,
                                     ca.mtimes(from_vehicle, force_vehicle))
            spin = wheel_spin_acceleration(
                omega, getattr(u, f"drive_torque_{wheel}"), getattr(u, f"brake_torque_{wheel}"),
                forces.Fx, load, wheel_radius=v.wheel_radius, wheel_inertia=v.wheel_inertia,
                rolling_resistance=v.rolling_resistance)
            x_dot[f"wheel_speed_{wheel}"] = spin
            # The tyre's force acts at the contact point on the wheel's carrier (through the
            # bearing, with its moment about the wheel centre, which the drive, brake and
            # rolling-resistance torques balance between the wheel and the carrier and body);
            # what is left on them is the reaction to the wheel's spin acceleration, −I ω̇
            # about the body's y axis.
            generalized += ca.mtimes(k["omega_partial"].T,
                                     ca.vertcat(0, -v.wheel_inertia * spin, 0))
            out.update({
                f"longitudinal_slip_{wheel}": kappa, f"braking_slip_{wheel}": -kappa,
                f"slip_angle_{wheel}": alpha, f"tire_force_x_{wheel}": forces.Fx,
                f"tire_force_y_{wheel}": forces.Fy, f"normal_load_{wheel}": load,
                f"wheel_speed_{wheel}": omega,
            })

        # gravity on every mass, drag at the sprung centre
        masses = (v.sprung_mass, *layout.unsprung)
        for mass, partial in zip(masses, k["partials"][:1 + n], strict=True):
            generalized += ca.mtimes(partial.T, ca.vertcat(0, 0, -mass * GRAVITY))
        drag = ca.vertcat(-v.aero_drag_factor * x.vx * bk.abs_(x.vx), 0, 0)
        generalized += ca.mtimes(k["partials"][0].T, ca.mtimes(from_vehicle, drag))
        speeds = list(SPEEDS)
        generalized[speeds.index("yaw_rate")] += u.yaw_moment

        # suspension: springs with their preload, dampers, stops, bars, actuators
        corners = self._corners()
        for i, wheel in enumerate(WHEELS):
            travel = getattr(x, f"suspension_travel_{wheel}")
            rate = getattr(x, f"suspension_velocity_{wheel}")
            corner = corners[i]
            preload = self.static_spring_forces[i]
            damping = bk.where(rate > 0, nl.rebound_ratio * corner.damping, corner.damping)
            stops = nl.bump_stop_stiffness * (
                bk.maximum(travel - nl.bump_stop_clearance, 0.0)
                - bk.maximum(-travel - nl.bump_stop_clearance, 0.0))
            progression = corner.spring_stiffness * nl.spring_progression * travel**3
            force = (preload - self.spring_rates[i] * travel - progression - damping * rate
                     - stops + getattr(u, f"actuator_force_{wheel}"))
            generalized[speeds.index(f"suspension_velocity_{wheel}")] += force
        for left, right, bar, track, moment in (
                ("fl", "fr", self.params.anti_roll_bar_front, v.track_front,
                 u.roll_moment_front),
                ("rl", "rr", self.params.anti_roll_bar_rear, v.track_rear, u.roll_moment_rear)):
            twist = (getattr(x, f"suspension_travel_{left}")
                     - getattr(x, f"suspension_travel_{right}")) / track
            torque = -bar * twist + moment
            generalized[speeds.index(f"suspension_velocity_{left}")] += torque / track
            generalized[speeds.index(f"suspension_velocity_{right}")] -= torque / track

        accelerations = ca.solve(k["matrix"], generalized - k["terms"])
        acceleration = dict(zip(SPEEDS, ca.vertsplit(accelerations), strict=True))
        for name, speed in zip(COORDINATES, ("vx", "vy", *SPEEDS[2:]), strict=True):
            x_dot[name] = getattr(x, speed)
        cos_psi, sin_psi = ca.cos(psi), ca.sin(psi)
        x_dot["x_position"] = x.vx * cos_psi - x.vy * sin_psi
        x_dot["y_position"] = x.vx * sin_psi + x.vy * cos_psi
        x_dot.update(acceleration)
        self._outputs(x, k, acceleration, out)
        return x_dot, out

    def _outputs(self, x, k, acceleration, out) -> None:
        """The outputs of PlanarVehicle and FullCar from the kinematics (in ``out``)."""
        v, layout, n = self.vehicle, self._layout, len(WHEELS)
        speeds_dot = ca.vertcat(*(acceleration[s] for s in SPEEDS))

        def vertical(index_points, index_bias, partials, i):
            return (ca.mtimes(partials[i], speeds_dot)[2] + k["biases"][index_bias + i][2],
                    k["velocities"][index_points + i][2])

        ax = acceleration["vx"] - x.yaw_rate * x.vy
        ay = acceleration["vy"] + x.yaw_rate * x.vx
        loads = k["normal_load"]
        total = loads.fl + loads.fr + loads.rl + loads.rr
        gaps = Corners(*(bk.maximum(-d, 0.0) for d in k["deflection"]))  # off the road [m]
        sprung_height = k["points"][0][2] - layout.sprung_height
        out.update({
            "vx": x.vx, "vy": x.vy, "yaw_rate": x.yaw_rate,
            "speed": ca.sqrt(x.vx**2 + x.vy**2),
            "side_slip": bk.arctan(x.vy / bk.safe_positive(bk.abs_(x.vx), self.v_min)),
            "lateral_acceleration": ay, "longitudinal_acceleration": ax,
            "x_position": x.x_position, "y_position": x.y_position, "yaw_angle": x.yaw_angle,
            "load_transfer_ratio": (loads.fr + loads.rr - loads.fl - loads.rl)
                                   / bk.safe_positive(total, 1.0),
            "side_lift": bk.maximum(bk.minimum(gaps.fl, gaps.rl), bk.minimum(gaps.fr, gaps.rr)),
            "roll_angle": x.roll_angle, "roll_rate": x.roll_rate,
            "heave": sprung_height, "pitch_angle": x.pitch_angle,
            "heave_velocity": k["velocities"][0][2], "pitch_rate": x.pitch_rate,
            "heave_acceleration": (ca.mtimes(k["partials"][0], speeds_dot)[2]
                                   + k["biases"][0][2]),
            "roll_acceleration": acceleration["roll_rate"],
            "pitch_acceleration": acceleration["pitch_rate"],
        })
        for i, wheel in enumerate(WHEELS):
            body_acceleration = (ca.mtimes(k["attachment_partials"][i], speeds_dot)[2]
                                 + k["biases"][1 + n + i][2])
            out.update({
                f"body_acceleration_{wheel}": body_acceleration,
                f"suspension_travel_{wheel}": getattr(x, f"suspension_travel_{wheel}"),
                f"tire_deflection_{wheel}": self._static_deflection[i] - k["deflection"][i],
                f"dynamic_tire_force_{wheel}": loads[i] - layout.static_loads[i],
                f"suspension_velocity_{wheel}": getattr(x, f"suspension_velocity_{wheel}"),
                f"body_velocity_{wheel}": k["velocities"][1 + 2 * n + i][2],
                f"wheel_displacement_{wheel}": k["points"][1 + i][2] - v.wheel_radius,
                f"wheel_velocity_{wheel}": k["velocities"][1 + i][2],
            })
            if self.road is not None:
                out[f"road_displacement_{wheel}"] = k["road"][i]


def _checked_road(road) -> tuple:
    """``road`` as (left, right) profiles on strictly increasing, finite grids (a profile is
    anything with ``distance`` and ``height`` arrays, such as
    :class:`~vdc.maneuvers.roads.RoadProfile`, which lives a layer above the plants)."""
    if not isinstance(road, (tuple, list)) or len(road) != 2:
        raise ParameterError("FullVehicle: road must be the (left, right) RoadProfile tracks; "
                             f"got {type(road).__name__}")
    for side, profile in zip(("left", "right"), road, strict=True):
        if not (hasattr(profile, "distance") and hasattr(profile, "height")):
            raise ParameterError(f"FullVehicle: road ({side}) must be a RoadProfile (distance "
                                 f"and height [m]); got {type(profile).__name__}")
        distance = np.asarray(profile.distance, dtype=float)
        height = np.asarray(profile.height, dtype=float)
        if distance.ndim != 1 or distance.shape != height.shape or distance.size < 2:
            raise ParameterError(
                f"FullVehicle: road ({side}) needs distance and height of one length, at "
                f"least 2 points; got shapes {distance.shape} and {height.shape}")
        if not (np.all(np.isfinite(distance)) and np.all(np.isfinite(height))):
            raise ParameterError(f"FullVehicle: road ({side}) has a non-finite distance or "
                                 "height")
        if np.any(np.diff(distance) <= 0):
            at = int(np.argmax(np.diff(distance) <= 0))
            raise ParameterError(
                f"FullVehicle: road ({side}) distance must increase strictly; it goes from "
                f"{distance[at]:g} m to {distance[at + 1]:g} m at index {at}")
    return tuple(road)
