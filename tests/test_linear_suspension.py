"""Quarter, half and full-car ride models: eigenvalues, statics, reductions, signs and errors."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from linear_checks import frequency_response, uncontrollable_eigenvalues

import linear_models as lm
from vdc.conventions import WHEELS
from vdc.errors import ParameterError
from vdc.params import FullCarParams, HalfCarParams, QuarterCarParams, SuspensionCorner, preset

APPROXIMATION = 0.05  # the acceptance bound for the uncoupled body / wheel-hop frequencies
SAME_MATRIX = 1e-10   # relative; the same equations assembled by two independent routes
FREQUENCIES = np.geomspace(0.1, 30.0, 40)  # [Hz], the ride band and beyond wheel hop
CORNER_OUTPUTS = ("body_acceleration", "suspension_travel", "tire_deflection",
                  "dynamic_tire_force")


@pytest.fixture
def quarter() -> QuarterCarParams:
    return preset("passenger_quarter_car")


@pytest.fixture
def full() -> FullCarParams:
    return preset("passenger_full_car")


def _lecture_quarter_car_matrix(p: QuarterCarParams) -> np.ndarray:
    """A of slide 115, typed in from the slide: states (z_s, z_u, ż_s, ż_u)."""
    ks, bs, kt, ms, mu = p.spring_stiffness, p.damping, p.tire_stiffness, p.sprung_mass, \
        p.unsprung_mass
    return np.array([
        [0, 0, 1, 0],
        [0, 0, 0, 1],
        [-ks / ms, ks / ms, -bs / ms, bs / ms],
        [ks / mu, -(ks + kt) / mu, bs / mu, -bs / mu],
    ])


def _sorted(values: np.ndarray) -> np.ndarray:
    return values[np.lexsort((values.imag, np.abs(values)))]


def test_quarter_car_eigenvalues_match_an_independent_numpy_computation(quarter):
    model = lm.quarter_car(quarter)
    independent = _lecture_quarter_car_matrix(quarter)
    np.testing.assert_allclose(model.A, independent, rtol=SAME_MATRIX, atol=0)
    np.testing.assert_allclose(
        _sorted(np.linalg.eigvals(model.A)), _sorted(np.linalg.eigvals(independent)),
        rtol=SAME_MATRIX,
    )


def test_quarter_car_modes_match_the_uncoupled_approximations(quarter):
    eigenvalues = np.linalg.eigvals(lm.quarter_car(quarter).A)
    natural_hz = np.sort(np.abs(eigenvalues)) / (2 * np.pi)
    body, wheel = natural_hz[0], natural_hz[-1]
    assert body == pytest.approx(quarter.body_frequency, rel=APPROXIMATION)
    assert wheel == pytest.approx(quarter.wheel_hop_frequency, rel=APPROXIMATION)
    body_eigenvalue = eigenvalues[np.argmin(np.abs(eigenvalues))]
    damping_ratio = -body_eigenvalue.real / abs(body_eigenvalue)
    assert damping_ratio == pytest.approx(quarter.body_damping_ratio, rel=0.15)


def test_quarter_car_statics(quarter):
    model = lm.quarter_car(quarter)
    zero = np.array([0.0])

    def dc(output, input_):
        return frequency_response(model, output, input_, zero)[0].real

    # A raised road lifts everything by the same amount: no travel, no tyre load change.
    for output in ("suspension_travel", "tire_deflection", "dynamic_tire_force"):
        assert dc(output, "road_displacement") == pytest.approx(0.0, abs=1e-9)
    # An actuator force between the masses only stretches the spring: travel u/k_s.
    assert dc("suspension_travel", "actuator_force") == pytest.approx(
        1.0 / quarter.spring_stiffness, rel=1e-10
    )
    assert dc("dynamic_tire_force", "actuator_force") == pytest.approx(0.0, abs=1e-9)


def test_a_road_bump_pushes_the_wheel_up_and_loads_the_tyre(quarter):
    model = lm.quarter_car(quarter)
    wheel_acceleration = model.B[list(model.state_labels).index("wheel_velocity"),
                                 list(model.input_labels).index("road_displacement")]
    assert wheel_acceleration > 0
    row = list(model.output_labels).index("dynamic_tire_force")
    column = list(model.input_labels).index("road_displacement")
    assert model.D[row, column] == pytest.approx(quarter.tire_stiffness)
    # the actuator pushes the body up
    body_row = list(model.output_labels).index("body_acceleration")
    actuator = list(model.input_labels).index("actuator_force")
    assert model.D[body_row, actuator] == pytest.approx(1.0 / quarter.sprung_mass)


def _assert_same_channels(model, suffix, reference, reference_suffix="", input_sum=()):
    """The corner's road → output responses (summing the ``input_sum`` road inputs) match."""
    for output in CORNER_OUTPUTS:
        name = f"{output}_{suffix}"
        response = sum(frequency_response(model, name, f"road_displacement_{s}", FREQUENCIES)
                       for s in input_sum or (suffix,))
        expected_output = f"{output}_{reference_suffix}" if reference_suffix else output
        expected_input = ("road_displacement_" + reference_suffix if reference_suffix
                          else "road_displacement")
        expected = frequency_response(reference, expected_output, expected_input, FREQUENCIES)
        np.testing.assert_allclose(response, expected, rtol=1e-9, atol=1e-12, err_msg=name)


def _quarter_of(corner: SuspensionCorner, sprung_mass: float) -> QuarterCarParams:
    return QuarterCarParams(
        sprung_mass=sprung_mass, unsprung_mass=corner.unsprung_mass,
        spring_stiffness=corner.spring_stiffness, damping=corner.damping,
        tire_stiffness=corner.tire_stiffness,
    )


def test_half_car_pitch_reduces_to_quarter_cars_without_pitch_coupling(full):
    vehicle = full.vehicle
    # Dynamic index 1: I_y = m lf lr splits the body into two point masses over the axles.
    decoupled = dataclasses.replace(
        vehicle, pitch_inertia=vehicle.sprung_mass * vehicle.lf * vehicle.lr,
    )
    params = HalfCarParams(vehicle=decoupled, front=full.front, rear=full.rear)
    model = lm.half_car_pitch(params)
    front_mass = params.sprung_mass * vehicle.lr / vehicle.wheelbase
    rear_mass = params.sprung_mass * vehicle.lf / vehicle.wheelbase
    _assert_same_channels(model, "front", lm.quarter_car(_quarter_of(full.front, front_mass)))
    _assert_same_channels(model, "rear", lm.quarter_car(_quarter_of(full.rear, rear_mass)))
    crosstalk = frequency_response(model, "body_acceleration_front", "road_displacement_rear",
                                   FREQUENCIES)
    assert np.max(np.abs(crosstalk)) < 1e-9


def test_half_car_roll_reduces_to_quarter_cars_without_roll_coupling(full):
    vehicle = full.vehicle
    share = vehicle.lr / vehicle.wheelbase
    axle_mass = share * vehicle.sprung_mass
    decoupled = dataclasses.replace(
        full, anti_roll_bar_front=0.0,
        vehicle=dataclasses.replace(
            vehicle, roll_inertia=vehicle.sprung_mass * vehicle.track_front**2 / 4,
        ),
    )
    model = lm.half_car_roll(decoupled, actuator="active")
    reference = lm.quarter_car(_quarter_of(full.front, axle_mass / 2))
    _assert_same_channels(model, "left", reference)
    _assert_same_channels(model, "right", reference)


def test_full_car_reduces_to_quarter_car_and_half_car(full):
    vehicle = full.vehicle
    decoupled = dataclasses.replace(
        full, anti_roll_bar_front=0.0, anti_roll_bar_rear=0.0,
        vehicle=dataclasses.replace(
            vehicle, pitch_inertia=vehicle.sprung_mass * vehicle.lf * vehicle.lr,
        ),
    )
    model = lm.full_car(decoupled)
    # Both front wheels on the same road: no roll, and with I_y = m lf lr no pitch coupling.
    corner_mass = vehicle.sprung_mass * vehicle.lr / vehicle.wheelbase / 2
    _assert_same_channels(model, "fl", lm.quarter_car(_quarter_of(full.front, corner_mass)),
                          input_sum=("fl", "fr"))
    # Left and right on the same road (any inertias, bars idle): the pitch-plane half car.
    coupled = lm.full_car(full)
    half = lm.half_car_pitch(HalfCarParams(vehicle=vehicle, front=full.front, rear=full.rear))
    _assert_same_channels(coupled, "fl", half, "front", input_sum=("fl", "fr"))
    _assert_same_channels(coupled, "rr", half, "rear", input_sum=("rl", "rr"))


def test_full_car_geometry_follows_iso_signs(full):
    model = lm.full_car(full)
    outputs, inputs = list(model.output_labels), list(model.input_labels)

    def instant(output, input_):
        return model.D[outputs.index(output), inputs.index(input_)]

    assert instant("roll_acceleration", "actuator_force_fl") > 0   # left side up: φ > 0
    assert instant("roll_acceleration", "actuator_force_fr") < 0
    assert instant("pitch_acceleration", "actuator_force_fl") < 0  # front up: nose-up, θ < 0
    assert instant("pitch_acceleration", "actuator_force_rl") > 0
    assert instant("heave_acceleration", "actuator_force_rr") > 0


def test_anti_roll_bar_adds_roll_stiffness_only(full):
    without = lm.full_car(dataclasses.replace(full, anti_roll_bar_front=0.0,
                                              anti_roll_bar_rear=0.0))
    with_bars = lm.full_car(full)
    zero = np.array([0.0])
    # Static roll moment from opposite actuator forces on the front axle: the bar resists it.
    def roll_travel(model):
        left = frequency_response(model, "suspension_travel_fl", "actuator_force_fl", zero)
        right = frequency_response(model, "suspension_travel_fl", "actuator_force_fr", zero)
        return (left - right)[0].real

    assert roll_travel(with_bars) < roll_travel(without)
    # Heave (all four forces alike) does not twist a bar.
    def heave_travel(model):
        return sum(frequency_response(model, "suspension_travel_fl", f"actuator_force_{w}", zero)
                   for w in WHEELS)[0].real

    assert heave_travel(with_bars) == pytest.approx(heave_travel(without), rel=1e-10)


@pytest.mark.parametrize(
    "build",
    [
        lambda q, f: lm.quarter_car(q),
        lambda q, f: lm.half_car_pitch(HalfCarParams(vehicle=f.vehicle, front=f.front,
                                                     rear=f.rear)),
        lambda q, f: lm.half_car_roll(f, actuator="active"),
        lambda q, f: lm.half_car_roll(f, actuator="active", axle="rear"),
        lambda q, f: lm.full_car(f),
    ],
    ids=["quarter", "half_pitch", "half_roll_front", "half_roll_rear", "full"],
)
def test_ride_models_are_controllable_from_their_actuators(quarter, full, build):
    model = build(quarter, full)
    assert uncontrollable_eigenvalues(model, lm.control_inputs(model)).size == 0
    assert np.max(np.linalg.eigvals(model.A).real) < 0  # passive suspension: stable


def test_anti_roll_bar_actuator_cannot_move_heave_which_is_stable(full):
    model = lm.half_car_roll(full, actuator="anti_roll_bar")
    assert lm.control_inputs(model) == ("roll_moment",)
    stuck = uncontrollable_eigenvalues(model, ["roll_moment"])
    # The couple ±M/t has no net vertical force: the heave modes (both sides alike) stay,
    # and they are the quarter car of half the axle's sprung mass.
    share = full.vehicle.lr / full.vehicle.wheelbase
    heave = np.linalg.eigvals(lm.quarter_car(_quarter_of(
        full.front, share * full.vehicle.sprung_mass / 2)).A)
    np.testing.assert_allclose(_sorted(stuck), _sorted(heave), rtol=1e-8)
    assert np.all(stuck.real < 0)


def test_wrong_actuator_name_is_rejected_with_a_suggestion(full):
    with pytest.raises(ParameterError, match="actuator.*Did you mean 'anti_roll_bar'"):
        lm.half_car_roll(full, actuator="antiroll_bar")
    with pytest.raises(ParameterError, match="axle"):
        lm.half_car_roll(full, axle="middle")


def test_tyre_damping_is_rejected_with_the_reason(quarter, full):
    with pytest.raises(ParameterError, match="tire_damping"):
        lm.quarter_car(dataclasses.replace(quarter, tire_damping=100.0))
    damped = dataclasses.replace(full, rear=dataclasses.replace(full.rear, tire_damping=50.0))
    with pytest.raises(ParameterError, match="tire_damping"):
        lm.full_car(damped)


def test_wrong_parameter_type_names_the_argument(full):
    with pytest.raises(TypeError, match="params must be a QuarterCarParams"):
        lm.quarter_car(full)
    with pytest.raises(TypeError, match="params must be a FullCarParams"):
        lm.half_car_roll(full.front)
