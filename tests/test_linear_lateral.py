"""Bicycle, yaw-roll and 1-D roll models: closed forms, cross-checks, signs, stability, errors."""

from __future__ import annotations

import dataclasses

import control
import numpy as np
import pytest
from linear_checks import frequency_response, uncontrollable_eigenvalues

import linear_models as lm
from linear_models.yaw_roll import descriptor_matrices
from vdc import cornering
from vdc.conventions import GRAVITY
from vdc.errors import ParameterError
from vdc.params import VehicleParams, preset

DC_GAIN_TOLERANCE = 1e-10  # relative; the acceptance bound for DC gain == closed form
FORM_TOLERANCE = 1e-12     # relative; the two bicycle forms are exact similarity transforms
SPEEDS = (8.0, 16.0, 27.0, 36.0)  # [m/s], all below the oversteer car's critical speed
FREQUENCIES = np.geomspace(0.01, 20.0, 25)  # [Hz]


@pytest.fixture
def car() -> VehicleParams:
    return preset("midsize_sedan")


@pytest.fixture
def oversteer() -> VehicleParams:
    return preset("oversteer_sedan")


def _dc(model: control.StateSpace, output: str, input_: str) -> float:
    return float(np.real(frequency_response(model, output, input_, np.array([0.0]))[0]))


@pytest.mark.parametrize("form", lm.BICYCLE_FORMS)
@pytest.mark.parametrize("speed", SPEEDS)
def test_bicycle_dc_gains_equal_the_closed_forms(car, oversteer, form, speed):
    for vehicle in (car, oversteer):
        model = lm.bicycle(vehicle, speed, form=form)
        pairs = {
            "yaw_rate": cornering.yaw_rate_gain(vehicle, speed),
            "lateral_acceleration": cornering.lateral_acceleration_gain(vehicle, speed),
            "side_slip": cornering.side_slip_gain(vehicle, speed),
        }
        for output, closed_form in pairs.items():
            assert _dc(model, output, "steer_front") == pytest.approx(
                closed_form, rel=DC_GAIN_TOLERANCE
            ), output


@pytest.mark.parametrize("speed", SPEEDS)
def test_side_slip_and_vy_forms_agree(car, speed):
    velocity_form = lm.bicycle(car, speed, form="vy")
    slip_form = lm.bicycle(car, speed, form="side_slip")
    # State map: (β, r) = T (v_y, r), T = diag(1/v_x, 1).
    transform = np.diag([1.0 / speed, 1.0])
    expected_a = transform @ velocity_form.A @ np.linalg.inv(transform)
    np.testing.assert_allclose(slip_form.A, expected_a, rtol=FORM_TOLERANCE, atol=0)
    np.testing.assert_allclose(slip_form.B, transform @ velocity_form.B, rtol=FORM_TOLERANCE)
    for output in velocity_form.output_labels:
        for input_ in velocity_form.input_labels:
            np.testing.assert_allclose(
                frequency_response(slip_form, output, input_, FREQUENCIES),
                frequency_response(velocity_form, output, input_, FREQUENCIES),
                rtol=1e-11, atol=0,
            )


def test_positive_steer_turns_left(car):
    model = lm.bicycle(car, 20.0)
    for output in ("yaw_rate", "lateral_acceleration"):
        channel = model[output, "steer_front"]
        series = np.ravel(control.step_response(channel, T=np.linspace(0, 3, 301)).outputs)
        assert series[-1] > 0 and series.min() >= -1e-12, output
    yaw_moment = _dc(model, "yaw_rate", "yaw_moment")
    assert yaw_moment > 0


def test_oversteer_bicycle_is_stable_just_below_and_unstable_just_above_critical(oversteer):
    critical = cornering.critical_speed(oversteer)
    below = lm.bicycle(oversteer, 0.99 * critical)
    above = lm.bicycle(oversteer, 1.01 * critical)
    assert np.max(np.linalg.eigvals(below.A).real) < 0
    unstable = np.linalg.eigvals(above.A)
    assert np.max(unstable.real) > 0
    assert np.all(np.abs(unstable[unstable.real > 0].imag) == 0)  # a real (divergent) pole
    # det A changes sign exactly at the critical speed: det A ∝ (L + K v_x²).
    assert np.linalg.det(lm.bicycle(oversteer, critical).A) == pytest.approx(0.0, abs=1e-9)


def test_understeer_bicycle_is_stable_at_every_speed(car):
    for speed in (1.0, 10.0, 50.0, 100.0):
        assert np.max(np.linalg.eigvals(lm.bicycle(car, speed).A).real) < 0


def test_bicycle_slip_angles_and_forces_are_consistent(car):
    speed = 20.0
    model = lm.bicycle(car, speed)
    x = np.array([0.3, 0.12])  # v_y [m/s], r [rad/s]
    u = np.array([0.02, 150.0])  # δ_f [rad], M_z [N m]
    y = dict(zip(model.output_labels, model.C @ x + model.D @ u, strict=True))
    front = car.cornering_stiffness_front * y["slip_angle_front"]
    rear = car.cornering_stiffness_rear * y["slip_angle_rear"]
    assert y["lateral_acceleration"] == pytest.approx((front + rear) / car.mass, rel=1e-12)
    state_derivative = model.A @ x + model.B @ u
    assert state_derivative[1] == pytest.approx(
        (car.lf * front - car.lr * rear + u[1]) / car.yaw_inertia, rel=1e-12
    )
    assert y["side_slip"] == pytest.approx(x[0] / speed, rel=1e-15)


@pytest.mark.parametrize("speed", SPEEDS)
def test_yaw_roll_steady_state_matches_bicycle_and_roll_gradient(car, speed):
    model = lm.yaw_roll(car, speed)
    assert _dc(model, "yaw_rate", "steer_front") == pytest.approx(
        cornering.yaw_rate_gain(car, speed), rel=DC_GAIN_TOLERANCE
    )
    lateral = _dc(model, "lateral_acceleration", "steer_front")
    assert lateral == pytest.approx(
        cornering.lateral_acceleration_gain(car, speed), rel=DC_GAIN_TOLERANCE
    )
    gravity_moment = car.sprung_mass * GRAVITY * car.roll_arm
    roll_gradient = car.sprung_mass * car.roll_arm / (
        car.roll_stiffness_front + car.roll_stiffness_rear - gravity_moment
    )
    assert _dc(model, "roll_angle", "steer_front") == pytest.approx(
        roll_gradient * lateral, rel=DC_GAIN_TOLERANCE
    )


def test_yaw_roll_solves_its_descriptor_form(car):
    e, a, b1, b2 = descriptor_matrices(car, 22.0)
    model = lm.yaw_roll(car, 22.0)
    rng = np.random.default_rng(7)
    for _ in range(5):
        x, u = rng.normal(size=4), rng.normal(size=3) * [0.05, 500.0, 500.0]
        x_dot = model.A @ x + model.B @ u
        np.testing.assert_allclose(e @ x_dot, a @ x + b1 @ u[:1] + b2 @ u[1:], rtol=1e-10,
                                   atol=1e-9)


def test_yaw_roll_without_sprung_mass_coupling_is_the_bicycle(car):
    light = dataclasses.replace(car, sprung_mass=1e-6)  # m_s h → 0: roll no longer feeds yaw
    speed = 25.0
    coupled, bicycle = lm.yaw_roll(light, speed), lm.bicycle(light, speed, form="side_slip")
    for output in ("yaw_rate", "side_slip", "lateral_acceleration"):
        np.testing.assert_allclose(
            frequency_response(coupled, output, "steer_front", FREQUENCIES),
            frequency_response(bicycle, output, "steer_front", FREQUENCIES),
            rtol=1e-6,
        )


def test_left_turn_rolls_the_body_left_side_up(car):
    model = lm.yaw_roll(car, 25.0)
    assert _dc(model, "roll_angle", "steer_front") > 0
    assert _dc(model, "roll_angle", "roll_moment") > 0


def test_roll_1d_closed_forms(car):
    model = lm.roll_1d(car)
    net_stiffness = (car.roll_stiffness_front + car.roll_stiffness_rear
                     - car.sprung_mass * GRAVITY * car.roll_arm)
    assert _dc(model, "roll_angle", "lateral_acceleration") == pytest.approx(
        car.sprung_mass * car.roll_arm / net_stiffness, rel=DC_GAIN_TOLERANCE
    )
    assert _dc(model, "roll_angle", "roll_moment") == pytest.approx(
        1.0 / net_stiffness, rel=DC_GAIN_TOLERANCE
    )
    natural = np.sqrt(net_stiffness / car.roll_inertia)
    np.testing.assert_allclose(np.abs(np.linalg.eigvals(model.A)), natural, rtol=1e-12)


@pytest.mark.parametrize(
    "build",
    [
        lambda car: lm.bicycle(car, 20.0),
        lambda car: lm.bicycle(car, 20.0, form="side_slip"),
        lambda car: lm.yaw_roll(car, 20.0),
        lambda car: lm.roll_1d(car),
    ],
    ids=["bicycle", "bicycle_side_slip", "yaw_roll", "roll_1d"],
)
def test_lateral_models_are_controllable_from_their_control_inputs(car, build):
    model = build(car)
    controls = lm.control_inputs(model)
    assert controls and set(controls).isdisjoint(lm.disturbance_inputs(model))
    assert uncontrollable_eigenvalues(model, controls).size == 0


@pytest.mark.parametrize(
    "call, argument",
    [
        (lambda car: lm.bicycle(car, 0.0), "vx"),
        (lambda car: lm.bicycle(car, -5.0), "vx"),
        (lambda car: lm.yaw_roll(car, 0.0), "vx"),
        (lambda car: lm.yaw_roll(car, float("inf")), "vx"),
        (lambda car: lm.bicycle(car, 20.0, form="sideslip"), "form"),
    ],
)
def test_bad_arguments_name_the_argument(car, call, argument):
    with pytest.raises(ParameterError, match=argument):
        call(car)


def test_misspelt_form_suggests_the_valid_one(car):
    with pytest.raises(ParameterError, match="Did you mean 'side_slip'"):
        lm.bicycle(car, 20.0, form="sideslip")


def test_a_body_that_cannot_stand_upright_is_rejected(car):
    soft = dataclasses.replace(car, roll_stiffness_front=1000.0, roll_stiffness_rear=1000.0)
    for build in (lm.roll_1d, lambda v: lm.yaw_roll(v, 20.0)):
        with pytest.raises(ParameterError, match="roll_stiffness"):
            build(soft)


def test_a_non_vehicle_is_a_type_error():
    with pytest.raises(TypeError, match="vehicle"):
        lm.bicycle(preset("passenger_quarter_car"), 20.0)
