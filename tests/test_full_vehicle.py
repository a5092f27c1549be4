"""The 14-DOF car (vdc.plants.FullVehicle) against closed forms, the energy balance and the
planar and ride plants in their limits."""

from __future__ import annotations

import dataclasses
import json
import math

import casadi as ca
import numpy as np
import pytest
import scipy.optimize
from hypothesis import given, settings
from hypothesis import strategies as st

import vdc
from vdc.conventions import GRAVITY, WHEELS
from vdc.errors import ConfigError, ParameterError
from vdc.maneuvers.roads import iso8608_profile, wheel_road_inputs
from vdc.params.presets import preset
from vdc.plants import FullCar, FullVehicle, PlanarVehicle
from vdc.plants.full_vehicle import COORDINATES, SPEEDS
from vdc.plants.ride import SuspensionNonlinearity
from vdc.plants.trim import cornering_trim
from vdc.plants.wheel import BRAKE_SPEED_SCALE

CAR = preset("passenger_full_car")
PLANT = FullVehicle(params=CAR)
VERTICAL = ("heave", "roll_angle", "pitch_angle", *(f"suspension_travel_{w}" for w in WHEELS))


# ----------------------------------------------------------------- statics
def test_the_zero_state_is_the_static_equilibrium_on_the_static_axle_split():
    x, u = PLANT.initial_state(0.0), PLANT.input_vector()
    assert np.max(np.abs(PLANT.derivative(0.0, x, u))) < 1e-9
    outputs = PLANT.outputs_by_name(x, u)
    v = CAR.vehicle
    weight = v.mass * GRAVITY
    front, rear = weight * v.lr / v.wheelbase / 2, weight * v.lf / v.wheelbase / 2
    for wheel, expected in zip(WHEELS, (front, front, rear, rear), strict=True):
        assert outputs[f"normal_load_{wheel}"] == pytest.approx(expected,
                                                                abs=1e-9 * v.mass * GRAVITY)
        assert outputs[f"dynamic_tire_force_{wheel}"] == pytest.approx(0.0, abs=1e-6)
    unsprung = (CAR.front.unsprung_mass,) * 2 + (CAR.rear.unsprung_mass,) * 2
    for spring, load, mass in zip(PLANT.static_spring_forces, (front, front, rear, rear),
                                  unsprung, strict=True):
        assert spring == pytest.approx(load - mass * GRAVITY, rel=1e-12)


def _static(plant, inputs):
    """The static equilibrium of the vertical states under ``inputs`` (the car at rest)."""
    rows = [plant.state_names.index(n) for n in VERTICAL]
    speeds = [plant.state_names.index(n) for n in
              ("heave_velocity", "roll_rate", "pitch_rate",
               *(f"suspension_velocity_{w}" for w in WHEELS))]
    u = plant.input_vector(inputs)

    def residual(z):
        x = plant.initial_state(0.0)
        x[rows] = z
        return plant.derivative(0.0, x, u)[speeds]

    solution = scipy.optimize.root(residual, np.zeros(len(rows)), method="hybr",
                                   options={"xtol": 1e-13})
    assert np.max(np.abs(residual(solution.x))) < 1e-9
    x = plant.initial_state(0.0)
    x[rows] = solution.x
    return dict(zip(plant.state_names, x, strict=True)), plant.outputs_by_name(x, u)


def test_the_springs_deflect_by_their_closed_form_and_the_tyres_by_theirs():
    """An actuator force F at every corner extends each spring by F / k_s and lifts the body
    by as much, the tyre loads as they were (a force inside the suspension; to second order in
    the swing arms' angle, 1.1e-3 at 6 mm); a road raised by h under all four wheels lifts the
    car by h and nothing else changes."""
    force = 100.0
    state, outputs = _static(PLANT, {f"actuator_force_{w}": force for w in WHEELS})
    for wheel, corner in zip(WHEELS, (CAR.front, CAR.front, CAR.rear, CAR.rear), strict=True):
        assert state[f"suspension_travel_{wheel}"] == pytest.approx(
            force / corner.spring_stiffness, rel=2e-3)
    assert state["heave"] == pytest.approx(force / CAR.front.spring_stiffness, rel=2e-3)
    for wheel, load in zip(WHEELS, CAR.vehicle.static_wheel_loads, strict=True):
        assert outputs[f"normal_load_{wheel}"] == pytest.approx(load, rel=1e-6)
    raised = 0.02
    state, outputs = _static(PLANT, {f"road_displacement_{w}": raised for w in WHEELS})
    assert state["heave"] == pytest.approx(raised, rel=1e-9)
    assert outputs["wheel_displacement_fl"] == pytest.approx(raised, rel=1e-9)
    assert max(abs(state[n]) for n in VERTICAL if n != "heave") < 1e-12


# ----------------------------------------------------------------- energy
ENERGY_PLANT = FullVehicle(params=CAR, nonlinearity=SuspensionNonlinearity(
    rebound_ratio=2.0, spring_progression=400.0))
"""The car with an asymmetric damper and progressive springs."""


def _energy_balance():
    """CasADi function (x, u) → (dE/dt along the plant's motion, the power of the
    non-conservative forces and the inputs), E the mechanical energy of the bodies and
    springs, written here from the positions and the parameters."""
    plant, params = ENERGY_PLANT, CAR
    v, layout, nl = params.vehicle, plant._layout, plant.nonlinearity
    x = ca.SX.sym("x", len(plant.state_names))
    u = ca.SX.sym("u", len(plant.input_names))
    s = dict(zip(plant.state_names, ca.vertsplit(x), strict=True))
    i_ = dict(zip(plant.input_names, ca.vertsplit(u), strict=True))
    values = plant._kane(ca.vertcat(*(s[n] for n in COORDINATES)),
                         ca.vertcat(*(s[n] for n in SPEEDS)))
    omega, rest = values[2], values[4:]
    n = len(WHEELS)
    velocities = rest[1 + 2 * n:2 + 5 * n]
    points = rest[2 + 5 * n:3 + 8 * n]
    corners = (params.front, params.front, params.rear, params.rear)
    rates = [c.spring_stiffness + (load * v.roll_center_height + m_u * GRAVITY
                                   * (v.wheel_radius - v.roll_center_height)) / y**2
             for c, load, m_u, y in zip(corners, v.static_wheel_loads, layout.unsprung,
                                        layout.y, strict=True)]  # the arms' geometric stiffness
    energy = 0.5 * ca.mtimes([omega.T, ca.diag(ca.vertcat(*layout.inertia)), omega])
    for mass, velocity, point in zip((v.sprung_mass, *layout.unsprung), velocities[:1 + n],
                                     points[:1 + n], strict=True):
        energy += 0.5 * mass * ca.dot(velocity, velocity) + mass * GRAVITY * point[2]
    for i, wheel in enumerate(WHEELS):
        travel = s[f"suspension_travel_{wheel}"]
        preload = layout.static_loads[i] - layout.unsprung[i] * GRAVITY
        energy += (0.5 * v.wheel_inertia * s[f"wheel_speed_{wheel}"] ** 2 - preload * travel
                   + 0.5 * rates[i] * travel**2
                   + 0.25 * corners[i].spring_stiffness * nl.spring_progression * travel**4
                   + 0.5 * nl.bump_stop_stiffness * (
                       ca.fmax(travel - nl.bump_stop_clearance, 0) ** 2
                       + ca.fmax(-travel - nl.bump_stop_clearance, 0) ** 2))
        deflection = (i_[f"road_displacement_{wheel}"] - points[1 + n + i][2]
                      + layout.static_loads[i] / corners[i].tire_stiffness)
        energy += 0.5 * corners[i].tire_stiffness * ca.fmax(deflection, 0) ** 2
    for left, right, bar, track in (("fl", "fr", params.anti_roll_bar_front, v.track_front),
                                    ("rl", "rr", params.anti_roll_bar_rear, v.track_rear)):
        twist = s[f"suspension_travel_{left}"] - s[f"suspension_travel_{right}"]
        energy += 0.5 * bar / track**2 * twist**2
    x_dot, y = plant.dynamics(x, u)
    out = dict(zip(plant.output_names, ca.vertsplit(y), strict=True))
    psi = s["yaw_angle"]

    def in_vehicle(vector):
        return (ca.cos(psi) * vector[0] + ca.sin(psi) * vector[1],
                -ca.sin(psi) * vector[0] + ca.cos(psi) * vector[1])

    power = 0
    for i, wheel in enumerate(WHEELS):
        vx, vy = in_vehicle(velocities[1 + n + i])
        delta = i_["steer_front"] if wheel in ("fl", "fr") else 0.0
        fx, fy = out[f"tire_force_x_{wheel}"], out[f"tire_force_y_{wheel}"]
        power += (fx * ca.cos(delta) - fy * ca.sin(delta)) * vx
        power += (fx * ca.sin(delta) + fy * ca.cos(delta)) * vy
        spin = s[f"wheel_speed_{wheel}"]
        carrier = (i_[f"drive_torque_{wheel}"]
                   - (i_[f"brake_torque_{wheel}"] + v.rolling_resistance
                      * out[f"normal_load_{wheel}"] * v.wheel_radius)
                   * ca.tanh(spin / BRAKE_SPEED_SCALE))
        spin_rate = x_dot[plant.state_names.index(f"wheel_speed_{wheel}")]
        power += spin * (carrier - v.wheel_radius * fx) - v.wheel_inertia * spin_rate * omega[1]
        rate = s[f"suspension_velocity_{wheel}"]
        damping = ca.if_else(rate > 0, nl.rebound_ratio * corners[i].damping,
                             corners[i].damping)
        power += -damping * rate**2 + i_[f"actuator_force_{wheel}"] * rate
    for left, right, track, moment in (("fl", "fr", v.track_front, i_["roll_moment_front"]),
                                       ("rl", "rr", v.track_rear, i_["roll_moment_rear"])):
        power += moment * (s[f"suspension_velocity_{left}"]
                           - s[f"suspension_velocity_{right}"]) / track
    power += i_["yaw_moment"] * s["yaw_rate"]
    power -= v.aero_drag_factor * s["vx"] * ca.fabs(s["vx"]) * in_vehicle(velocities[0])[0]
    rate_of_energy = ca.mtimes(ca.jacobian(energy, x), x_dot)
    return ca.Function("energy_balance", [x, u], [rate_of_energy, power])


ENERGY = _energy_balance()
SPREAD = {"heave": 0.03, "roll_angle": 0.05, "pitch_angle": 0.03, "vy": 1.0, "yaw_rate": 0.3,
          "heave_velocity": 0.2, "roll_rate": 0.3, "pitch_rate": 0.2, "yaw_angle": 3.0,
          "x_position": 50.0, "y_position": 50.0}


@settings(max_examples=25, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), speed=st.floats(0.5, 40.0))
def test_the_mechanical_energy_changes_by_the_power_of_the_forces_that_do_work(seed, speed):
    """dE/dt = the tyres' power at the contact patches and on the spins, minus the dampers',
    plus the actuators', the bars' moments, the yaw moment, the drag and the spins' reaction
    on the body (the wheels' energy taken at their spin relative to it) (1e-8), at random
    states (travels into the bump stops, wheels slipping, lifted tyres) and inputs."""
    rng = np.random.default_rng(seed)
    x = ENERGY_PLANT.initial_state(speed)
    for i, name in enumerate(ENERGY_PLANT.state_names):
        if name.startswith("suspension"):
            x[i] += rng.normal(0, 0.06)
        elif name.startswith("wheel_speed"):
            x[i] *= 1 + rng.normal(0, 0.2)
        else:
            x[i] += rng.normal(0, SPREAD.get(name, 0.0))
    inputs = {"steer_front": rng.normal(0, 0.1), "yaw_moment": rng.normal(0, 500.0),
              "roll_moment_front": rng.normal(0, 1000.0), "roll_moment_rear": rng.normal(0, 1000.0)}
    for wheel in WHEELS:
        inputs.update({f"drive_torque_{wheel}": rng.normal(0, 300.0),
                       f"brake_torque_{wheel}": abs(rng.normal(0, 500.0)),
                       f"mu_{wheel}": rng.uniform(0.2, 1.1),
                       f"road_displacement_{wheel}": rng.normal(0, 0.03),
                       f"actuator_force_{wheel}": rng.normal(0, 1000.0)})
    rate, power = (float(value) for value in ENERGY(x, ENERGY_PLANT.input_vector(inputs)))
    assert rate == pytest.approx(power, rel=1e-8, abs=1e-8 * abs(power) + 1e-6)


# ----------------------------------------------------------------- cornering
def _lateral_transfer_closed_form(params, lateral_acceleration, axle_forces):
    """Per-axle lateral load transfer ΔF [N] of a steady turn, by hand (Milliken & Milliken
    1995 eq. 18.4 with the tyres' vertical compliance): the unknowns φ (body roll), φ_f,
    φ_r (roll of the body relative to each axle), ΔF_f, ΔF_r solve

        Σ (K_a + g_a) φ_a = m_s a_y h' + m_s g h' φ    (the body about its roll axis)
        ΔF_a t_a = K_a φ_a + h_rc F_y,a + m_u,a a_y (R − h_rc) + g_a φ
        φ − φ_a = 2 ΔF_a / (k_t t_a)                   (the axle rolling on its tyres)

    K_a = k_s t²/2 + k_arb (springs and bar), h' the sprung centre of gravity over the roll
    centre, F_y,a the axle's lateral force, m_u,a its unsprung mass at the wheel radius R, and
    g_a = h_rc W_a + (R − h_rc) m_u,a g the arms' lean (W_a the axle load): the static loads'
    moments about the pivots turn with the arms, which the springs' rate on the arms makes up
    for at the wheel (FullVehicle.spring_rates), so the body sees K_a + g_a."""
    v = params.vehicle
    unsprung = {"f": 2 * params.front.unsprung_mass, "r": 2 * params.rear.unsprung_mass}
    sprung_height = (v.mass * v.cg_height - (unsprung["f"] + unsprung["r"]) * v.wheel_radius
                     ) / v.sprung_mass
    arm, h_rc, radius = sprung_height - v.roll_center_height, v.roll_center_height, v.wheel_radius
    stiffness = {"f": params.front.spring_stiffness * v.track_front**2 / 2
                 + params.anti_roll_bar_front,
                 "r": params.rear.spring_stiffness * v.track_rear**2 / 2
                 + params.anti_roll_bar_rear}
    track = {"f": v.track_front, "r": v.track_rear}
    tire = {"f": params.front.tire_stiffness, "r": params.rear.tire_stiffness}
    load = {"f": v.static_load_front, "r": v.static_load_rear}
    lean = {a: h_rc * load[a] + (radius - h_rc) * unsprung[a] * GRAVITY for a in "fr"}
    ay = lateral_acceleration
    matrix = np.array([
        [lean["f"], stiffness["f"], 0, -track["f"], 0],
        [lean["r"], 0, stiffness["r"], 0, -track["r"]],
        [1, -1, 0, -2 / (tire["f"] * track["f"]), 0],
        [1, 0, -1, 0, -2 / (tire["r"] * track["r"])],
        [-v.sprung_mass * GRAVITY * arm, stiffness["f"] + lean["f"], stiffness["r"] + lean["r"],
         0, 0]])
    rhs = np.array([-(h_rc * axle_forces[0] + unsprung["f"] * ay * (radius - h_rc)),
                    -(h_rc * axle_forces[1] + unsprung["r"] * ay * (radius - h_rc)), 0, 0,
                    v.sprung_mass * ay * arm])
    return np.linalg.solve(matrix, rhs)[3:]


@pytest.mark.parametrize(("lateral_g", "tolerance"), [(0.05, 1e-3), (0.4, 0.01)])
def test_steady_cornering_transfers_the_load_of_the_closed_form(lateral_g, tolerance):
    """Constant radius at 20 m/s (no drag, so no pitch from the drive): each axle's lateral
    load transfer is the closed form with the roll centre, the springs' and bars' roll
    stiffness split and the tyres' compliance: to first order at 0.05 g (1e-3), within 1 % at
    0.4 g (what is left is second order: the body jacked up by its unequal lateral forces)."""
    vehicle = dataclasses.replace(CAR.vehicle, drag_coefficient=0.0, rolling_resistance=0.0)
    params = dataclasses.replace(CAR, vehicle=vehicle).with_roll_from_suspension()
    plant = FullVehicle(params=params)
    speed = 20.0
    point = cornering_trim(plant, speed, speed**2 / (lateral_g * GRAVITY))
    x = np.array(list(point.state.values()))
    out = plant.outputs_by_name(x, np.array(list(point.input.values())))
    steer = point.input["steer_front"]
    axle_forces = (sum(out[f"tire_force_x_{w}"] * math.sin(steer)
                       + out[f"tire_force_y_{w}"] * math.cos(steer) for w in ("fl", "fr")),
                   sum(out[f"tire_force_y_{w}"] for w in ("rl", "rr")))
    expected = _lateral_transfer_closed_form(params, out["lateral_acceleration"], axle_forces)
    found = ((out["normal_load_fr"] - out["normal_load_fl"]) / 2,
             (out["normal_load_rr"] - out["normal_load_rl"]) / 2)
    for axle, (a, b) in enumerate(zip(found, expected, strict=True)):
        assert a == pytest.approx(b, rel=tolerance), ("front", "rear")[axle]


def _stiff(corner, factor=1e3):
    spring = corner.spring_stiffness * factor
    return dataclasses.replace(corner, spring_stiffness=spring,
                               tire_stiffness=corner.tire_stiffness * factor,
                               damping=2 * math.sqrt(spring * corner.unsprung_mass))


def test_with_a_stiff_suspension_the_step_steer_is_the_planar_cars():
    """Springs, bars and tyres 1000 times stiffer, dampers critical: no heave, pitch or roll
    to speak of, and the step steer at 80 km/h (about 3 m/s²) gives PlanarVehicle's (roll on,
    the same roll stiffness) peaks of yaw rate and side slip within 1 %."""
    params = dataclasses.replace(CAR, front=_stiff(CAR.front), rear=_stiff(CAR.rear),
                                 anti_roll_bar_front=CAR.anti_roll_bar_front * 1e3,
                                 anti_roll_bar_rear=CAR.anti_roll_bar_rear * 1e3)
    params = params.with_roll_from_suspension()
    full = FullVehicle(params=params)
    planar = PlanarVehicle(vehicle=full.vehicle, roll=True)
    steer = {"steer_front": lambda t: 0.02 * np.clip((t - 0.1) / 0.1, 0.0, 1.0)}
    peaks = {}
    for name, plant in (("full", full), ("planar", planar)):
        frame = vdc.simulate(plant, inputs=steer, t_final=2.5,
                             x0=plant.initial_state(80 / 3.6)).to_pandas()
        peaks[name] = {k: np.max(np.abs(frame[k])) for k in ("yaw_rate", "side_slip")}
    for signal in ("yaw_rate", "side_slip"):
        assert peaks["full"][signal] == pytest.approx(peaks["planar"][signal], rel=0.01), signal


def _ride_limit():
    """(the 14-DOF car with its roll centre, sprung centre of gravity and (nearly) its wheel
    centres at the ground, no drag; FullCar of the same car, its body at the sprung centre
    of gravity)."""
    v = CAR.vehicle
    radius, sprung_height = 0.1, 0.001
    unsprung = 2 * (CAR.front.unsprung_mass + CAR.rear.unsprung_mass)
    vehicle = dataclasses.replace(
        v, drag_coefficient=0.0, rolling_resistance=0.0, roll_center_height=0.0,
        wheel_radius=radius, cg_height=(v.sprung_mass * sprung_height + unsprung * radius)
        / v.mass)
    params = dataclasses.replace(CAR, vehicle=vehicle).with_roll_from_suspension()
    full = FullVehicle(params=params)
    offset = full._layout.sprung_x
    ride = FullCar(params=dataclasses.replace(params, vehicle=dataclasses.replace(
        vehicle, lf=vehicle.lf - offset, lr=vehicle.lr + offset)))
    return full, ride


# ----------------------------------------------------------------- ride
def test_on_a_straight_road_in_the_ride_models_limit_the_body_moves_as_the_full_cars():
    """With the roll centre, the sprung centre of gravity and (nearly) the wheel centres at the
    ground, nothing couples the body's heave, roll and pitch to the planar motion: over 5 s
    of a class C road at 72 km/h (no steer, no drag) they equal FullCar's within 1 % RMS, the
    FullCar's body placed at the sprung centre of gravity."""
    full, ride = _ride_limit()
    speed = 20.0
    roads = wheel_road_inputs(iso8608_profile("C", length=200.0, seed=1), speed,
                              full.vehicle.wheelbase, iso8608_profile("C", length=200.0, seed=2))
    full_run = vdc.simulate(full, inputs=roads, t_final=5.0, x0=full.initial_state(speed))
    ride_run = vdc.simulate(ride, inputs=roads, t_final=5.0)
    for signal in ("heave", "roll_angle", "pitch_angle"):
        a, b = full_run[signal], ride_run[signal]
        assert np.sqrt(np.mean((a - b) ** 2)) < 0.01 * np.sqrt(np.mean(b**2)), signal


# ----------------------------------------------------------------- options and refusals
def test_transient_tyres_of_zero_length_are_the_steady_car():
    steady = PLANT
    zero = FullVehicle(params=CAR, transient_tires=True, relaxation_length_longitudinal=0.0,
                       relaxation_length_lateral=0.0)
    lagged = FullVehicle(params=CAR, transient_tires=True, relaxation_length_longitudinal=0.3,
                         relaxation_length_lateral=0.5)
    assert zero.state_names == steady.state_names
    assert "lagged_slip_angle_rr" in lagged.state_names
    x = steady.initial_state(20.0)
    x[steady.state_names.index("vy")] = 0.4
    u = steady.input_vector({"steer_front": 0.03})
    assert np.array_equal(zero.derivative(0, x, u), steady.derivative(0, x, u))


def test_a_car_whose_masses_do_not_add_up_is_refused():
    vehicle = dataclasses.replace(CAR.vehicle, mass=1600.0)
    with pytest.raises(ParameterError, match="masses do not add up.*1600"):
        FullVehicle(params=dataclasses.replace(CAR, vehicle=vehicle))


def test_a_roll_stiffness_other_than_the_suspensions_is_refused_naming_the_value():
    with pytest.raises(ParameterError, match=r"roll_stiffness_front = 45000 but the suspension "
                                             r"gives 35421.2.*set roll_stiffness_front"):
        FullVehicle(params=dataclasses.replace(CAR, vehicle=preset("midsize_sedan")))


def test_a_roll_centre_above_the_sprung_centre_of_gravity_is_refused():
    vehicle = dataclasses.replace(CAR.vehicle, roll_center_height=0.54, wheel_radius=0.8)
    with pytest.raises(ParameterError, match="must be above the roll centre"):
        FullVehicle(params=dataclasses.replace(CAR, vehicle=vehicle))


def test_tyre_damping_is_refused():
    params = dataclasses.replace(CAR, front=dataclasses.replace(CAR.front, tire_damping=100.0))
    with pytest.raises(ParameterError, match="tire_damping must be 0"):
        FullVehicle(params=params)


def test_a_relaxation_length_without_transient_tyres_is_refused():
    with pytest.raises(ConfigError, match="relaxation_length_lateral would not be used"):
        FullVehicle(relaxation_length_lateral=0.4)


# ----------------------------------------------------------------- the suite's braking pair
def test_abs_on_a_class_c_road_stops_longer_than_on_a_smooth_one():
    """The suite's pair on the 14-DOF car: the same stop, μ = 0.9, on a smooth road and on
    ISO 8608 class C, read under the wheels where they are (the front left's road is the track
    at the car's distance all the way to the stop). The rough road swings the front wheel's
    load more than one and a half times as much and the ABS, which reads the swings as locking
    wheels, stops longer by what the guide quotes; neither locks a wheel."""
    from quoted_numbers import check_quoted
    from road_tracks import within_reach

    from vdc.scenarios import builtin, run
    from vdc.scenarios.assembly import road_profiles

    smooth = run("abs_full_vehicle").metrics
    rough_result = run("abs_full_vehicle_class_c")
    rough = rough_result.metrics
    (stop,) = rough_result.runs.values()  # the road under the front left is where the car is
    left, _ = road_profiles(builtin("abs_full_vehicle_class_c").spec)
    assert within_reach(left, stop["x_position"], stop["road_displacement_fl"])
    assert rough["front_load_variation"].value > 1.5 * smooth["front_load_variation"].value
    ratio = rough["stopping_distance_m"].value / smooth["stopping_distance_m"].value
    assert ratio > 1.05
    check_quoted("full_vehicle.class_c_over_smooth", ratio)
    assert smooth["longest_lock_s"].value == rough["longest_lock_s"].value == 0.0


def test_the_active_anti_roll_bar_halves_the_fishhook_roll_of_the_14_dof_car():
    """NHTSA fishhook at 80 km/h on the 14-DOF sedan: passive it rolls the suite's constant
    (and lifts a wheel); the active bars, acting through the bars' moments, cut the peak roll
    by more than half and nothing lifts."""
    import copy

    from vdc.scenarios import run
    from vdc.scenarios.builtin_suite import (
        BUILTIN_TABLES,
        PASSIVE_FULL_VEHICLE_FISHHOOK_ROLL_DEG,
    )
    from vdc.scenarios.collection import Scenario
    from vdc.scenarios.spec import parse_spec

    passive_table = copy.deepcopy(BUILTIN_TABLES["fishhook_passive"])
    passive_table.update(vehicle={"preset": "passenger_full_car"},
                         plant={"model": "full_vehicle"})
    passive = Scenario(parse_spec(passive_table, "test")).run().metrics
    active = run("fishhook_full_vehicle_active_bar").metrics
    from quoted_numbers import check_quoted

    roll = passive["peak_roll_angle_deg"].value
    assert roll == pytest.approx(PASSIVE_FULL_VEHICLE_FISHHOOK_ROLL_DEG, abs=1e-3)
    check_quoted("full_vehicle.passive_fishhook_roll", roll, "deg")
    assert passive["wheel_lift_s"].value > 0
    assert active["peak_roll_angle_deg"].value <= 0.5 * roll
    assert active["wheel_lift_s"].value == 0.0


# ----------------------------------------------------------------- linear models in the limits
def _matched(found, expected):
    """The largest relative distance from each expected eigenvalue to its nearest found one."""
    return max(min(abs(f - e) for f in found) / abs(e) for e in expected)


def test_linearised_in_the_ride_limit_its_ride_modes_are_the_full_cars():
    """The exact Jacobian at straight running, 20 m/s, of the car with the roll centre, the
    sprung centre of gravity and the wheel centres at the ground: the eigenvalues of its
    vertical block (heave, roll, pitch, travels) are FullCar's within 1 % (body modes to 0.2 %;
    the wheel-hop modes carry the arms' small swing at 0.1 m wheel radius)."""
    full, ride = _ride_limit()
    vertical = [full.state_names.index(n) for n in (
        *VERTICAL, "heave_velocity", "roll_rate", "pitch_rate",
        *(f"suspension_velocity_{w}" for w in WHEELS))]
    a = np.asarray(full.linearize(speed=20.0).A)[np.ix_(vertical, vertical)]
    expected = np.linalg.eigvals(np.asarray(ride.linearize().A))
    assert _matched(np.linalg.eigvals(a), expected) < 0.01


def test_linearised_stiff_its_handling_modes_are_the_planar_cars_and_the_yaw_roll_models():
    """The exact Jacobian at straight running, 22 m/s, with springs, bars and tyres 1000 times
    stiffer: the handling pair of the whole 24-state model is PlanarVehicle's within 0.5 %,
    and the yaw-roll builder's (linear_models.yaw_roll, of the same stiff roll) within 1.5 %,
    which is the planar car's own distance from the linear single-track model (its wheel
    spins and track), measured here too."""
    from linear_models.yaw_roll import yaw_roll

    params = dataclasses.replace(CAR, front=_stiff(CAR.front), rear=_stiff(CAR.rear),
                                 anti_roll_bar_front=CAR.anti_roll_bar_front * 1e3,
                                 anti_roll_bar_rear=CAR.anti_roll_bar_rear * 1e3)
    full = FullVehicle(params=params.with_roll_from_suspension())
    speed = 22.0
    found = np.linalg.eigvals(np.asarray(full.linearize(speed=speed).A))
    planar = np.linalg.eigvals(np.asarray(
        PlanarVehicle(vehicle=full.vehicle).linearize(speed=speed).A))
    handling = [e for e in planar if abs(e.imag) > 0.5 and abs(e) < 50]
    assert len(handling) == 2
    assert _matched(found, handling) < 0.005
    model = np.linalg.eigvals(np.asarray(yaw_roll(full.vehicle, speed).A))
    slow = sorted(model, key=abs)[:2]
    assert _matched(found, slow) < 0.015
    assert _matched(planar, slow) > 0.5 * _matched(found, slow)  # the planar car's own gap


def test_the_h2_suspension_on_the_14_dof_car_cuts_wk_as_on_the_full_car():
    """The full-car H2 design acting on the 14-DOF car held at 72 km/h over class C: the
    passive car's W_k is the suite's constant, the H2 cuts it by more than 20 % with the tyre
    load inside a third of the static, and it lands within 10 % of what the same design does
    on FullCar over the same road (ride_full_car_h2): one controller, two plants."""
    import copy

    from vdc.scenarios import run
    from vdc.scenarios.builtin_suite import BUILTIN_TABLES, PASSIVE_FULL_VEHICLE_WK
    from vdc.scenarios.collection import Scenario
    from vdc.scenarios.spec import parse_spec

    passive_table = copy.deepcopy(BUILTIN_TABLES["ride_full_vehicle_h2"])
    del passive_table["controllers"]["h2"]
    passive = Scenario(parse_spec(passive_table, "test")).run().metrics
    active = run("ride_full_vehicle_h2").metrics
    full_car = run("ride_full_car_h2").metrics
    wk = passive["wk_weighted_rms_m_s2"].value
    assert wk == pytest.approx(PASSIVE_FULL_VEHICLE_WK, abs=1e-3)
    assert passive["final_speed_m_s"].value == pytest.approx(20.0, abs=0.1)  # held
    assert active["wk_weighted_rms_m_s2"].value <= 0.8 * wk
    assert active["dynamic_tire_load_ratio"].value <= 1 / 3
    assert active["wk_weighted_rms_m_s2"].value == pytest.approx(
        full_car["wk_weighted_rms_m_s2"].value, rel=0.10)


def test_the_rough_road_sine_with_dwell_series_uses_the_level_road_base_amplitude():
    """FMVSS 126 characterises the car on the level test surface: the rough-road series' A is
    the slowly increasing steer's on the same 14-DOF car without the road (the rough road's
    own a_y crosses 0.3 g early and would give a smaller A)."""
    import copy

    from vdc.maneuvers.fmvss126 import base_amplitude
    from vdc.scenarios import BASELINE_FILE
    from vdc.scenarios.builtin_suite import BUILTIN_TABLES
    from vdc.scenarios.collection import Scenario
    from vdc.scenarios.spec import parse_spec

    name = "esc_lqr_sine_with_dwell_full_vehicle_class_c"
    level_table = copy.deepcopy(BUILTIN_TABLES[name])
    del level_table["road"]
    level = Scenario(parse_spec(level_table, "test")).assemble()
    recorded = json.loads(BASELINE_FILE.read_text(encoding="utf-8"))["scenarios"][name]
    level_amplitude = base_amplitude(level.plant, level.parameters)
    assert recorded["metrics"]["base_amplitude_deg"]["value"] == pytest.approx(
        level_amplitude, rel=1e-9)
    rough = Scenario(parse_spec(BUILTIN_TABLES[name], "test")).assemble()
    assert base_amplitude(rough.plant, rough.parameters) < 0.9 * level_amplitude


def test_a_scenarios_damper_carries_the_roll_damping_and_a_roll_value_it_sets_stays():
    """A scenario that changes the 14-DOF car's front dampers (a sweep over them) runs it
    with the roll damping c t² / 2 of the new dampers; one that sets the vehicle's roll
    damping itself keeps it, and the car that then disagrees with its dampers is refused."""
    import copy

    from vdc.scenarios.builtin_suite import BUILTIN_TABLES
    from vdc.scenarios.collection import Scenario
    from vdc.scenarios.spec import parse_spec

    table = copy.deepcopy(BUILTIN_TABLES["abs_full_vehicle"])
    table["vehicle"]["front"] = {"damping": 1300.0}
    plant = Scenario(parse_spec(table, "test")).assemble().vehicle_plant
    track = CAR.vehicle.track_front
    assert plant.vehicle.roll_damping_front == pytest.approx(1300.0 * track**2 / 2, rel=1e-12)
    assert plant.vehicle.roll_damping_rear == CAR.vehicle.roll_damping_rear
    table["vehicle"]["vehicle"] = {"roll_damping_front": 2500.0}
    with pytest.raises(ConfigError, match="roll_damping_front = 2500 but the suspension"):
        Scenario(parse_spec(table, "test")).assemble()
