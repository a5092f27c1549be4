"""Steady-state cornering: closed forms, their consistency and their input checks."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

from vdc import cornering
from vdc.conventions import GRAVITY
from vdc.errors import ParameterError
from vdc.params import VehicleParams, preset

EXACT = 1e-12  # relative: the same formula rearranged, only round-off differs
SPEEDS = (5.0, 15.0, 25.0, 35.0)  # [m/s]


@pytest.fixture
def understeer() -> VehicleParams:
    return preset("midsize_sedan")


@pytest.fixture
def oversteer() -> VehicleParams:
    return preset("oversteer_sedan")


def test_understeer_gradient_in_deg_per_g_is_the_lecture_axle_load_form(understeer, oversteer):
    for car in (understeer, oversteer):
        front_load, rear_load = car.static_load_front, car.static_load_rear  # W_f, W_r [N]
        lecture = (front_load / car.cornering_stiffness_front
                   - rear_load / car.cornering_stiffness_rear)
        assert cornering.understeer_gradient_deg_per_g(car) == pytest.approx(
            math.degrees(lecture), rel=EXACT
        )


def test_understeer_gradient_sign_classifies_the_vehicle(understeer, oversteer):
    assert cornering.understeer_gradient(understeer) > 0
    assert cornering.understeer_gradient(oversteer) < 0
    balanced = dataclasses.replace(  # centred mass, equal axles: K = 0 exactly
        understeer, lf=1.4, lr=1.4, cornering_stiffness_rear=understeer.cornering_stiffness_front,
    )
    assert cornering.understeer_gradient(balanced) == 0.0
    assert cornering.characteristic_speed(balanced) == math.inf
    assert cornering.critical_speed(balanced) == math.inf


def test_characteristic_speed_needs_twice_the_ackermann_angle(understeer):
    radius = 100.0
    speed = cornering.characteristic_speed(understeer)
    steer = cornering.steer_angle_for_radius(understeer, radius, speed)
    assert steer == pytest.approx(2 * cornering.ackermann_angle(understeer, radius), rel=EXACT)


def test_characteristic_speed_maximises_the_yaw_rate_gain(understeer):
    speed = cornering.characteristic_speed(understeer)
    peak = cornering.yaw_rate_gain(understeer, speed)
    for factor in (0.9, 0.99, 1.01, 1.1):
        assert cornering.yaw_rate_gain(understeer, factor * speed) < peak
    assert peak == pytest.approx(speed / (2 * understeer.wheelbase), rel=EXACT)


def test_critical_speed_is_where_the_steer_for_any_circle_vanishes(oversteer):
    speed = cornering.critical_speed(oversteer)
    assert cornering.steer_angle_for_radius(oversteer, 80.0, speed) == pytest.approx(
        0.0, abs=1e-15
    )
    assert cornering.critical_speed(preset("midsize_sedan")) == math.inf
    assert cornering.characteristic_speed(oversteer) == math.inf


def test_gains_are_the_steady_state_of_the_turning_equation(understeer, oversteer):
    for car in (understeer, oversteer):
        for speed in SPEEDS:
            if speed >= cornering.critical_speed(car):
                continue
            curvature = cornering.curvature_gain(car, speed)  # 1/R per rad of steer
            radius = 1.0 / curvature  # the circle a 1 rad steer gives
            assert cornering.steer_angle_for_radius(car, radius, speed) == pytest.approx(
                1.0, rel=EXACT
            )
            assert cornering.yaw_rate_gain(car, speed) == pytest.approx(
                speed * curvature, rel=EXACT
            )
            assert cornering.lateral_acceleration_gain(car, speed) == pytest.approx(
                speed**2 * curvature, rel=EXACT
            )


def test_side_slip_gain_is_kinematic_at_low_speed_and_changes_sign(understeer):
    assert cornering.side_slip_gain(understeer, 0.0) == pytest.approx(
        understeer.lr / understeer.wheelbase, rel=EXACT
    )
    sign_change = math.sqrt(
        understeer.lr * understeer.wheelbase * understeer.cornering_stiffness_rear
        / (understeer.lf * understeer.mass)
    )
    assert cornering.side_slip_gain(understeer, 0.99 * sign_change) > 0
    assert cornering.side_slip_gain(understeer, 1.01 * sign_change) < 0


def test_test_curves_slope_is_the_understeer_gradient(understeer):
    accelerations = np.linspace(0.0, 0.4 * GRAVITY, 9)
    gradient = cornering.understeer_gradient(understeer)
    radius_curve = cornering.constant_radius_curve(understeer, 40.0, accelerations)
    np.testing.assert_allclose(np.diff(radius_curve) / np.diff(accelerations), gradient, rtol=1e-9)
    assert radius_curve[0] == pytest.approx(understeer.wheelbase / 40.0, rel=EXACT)
    speed = 20.0
    speed_curve = cornering.constant_speed_curve(understeer, speed, accelerations)
    slope = np.diff(speed_curve) / np.diff(accelerations)
    np.testing.assert_allclose(slope - understeer.wheelbase / speed**2, gradient, rtol=1e-9)
    # The two tests agree where they meet: at a_y = v²/R on the same circle.
    meeting = speed**2 / 40.0
    assert cornering.constant_radius_curve(understeer, 40.0, [meeting])[0] == pytest.approx(
        cornering.constant_speed_curve(understeer, speed, [meeting])[0], rel=EXACT
    )


@pytest.mark.parametrize(
    "call, argument",
    [
        (lambda car: cornering.yaw_rate_gain(car, -1.0), "vx"),
        (lambda car: cornering.lateral_acceleration_gain(car, math.nan), "vx"),
        (lambda car: cornering.side_slip_gain(car, "fast"), "vx"),
        (lambda car: cornering.ackermann_angle(car, 0.0), "radius"),
        (lambda car: cornering.steer_angle_for_radius(car, -5.0, 10.0), "radius"),
        (lambda car: cornering.steer_angle_for_radius(car, 50.0, -10.0), "vx"),
        (lambda car: cornering.constant_speed_curve(car, 0.0, [1.0]), "vx"),
        (lambda car: cornering.constant_radius_curve(car, 40.0, [1.0, -2.0]),
         "lateral_acceleration"),
    ],
)
def test_bad_arguments_raise_naming_the_argument(understeer, call, argument):
    with pytest.raises(ParameterError, match=argument):
        call(understeer)


def test_no_steady_state_above_the_critical_speed(oversteer):
    above = 1.01 * cornering.critical_speed(oversteer)
    with pytest.raises(ParameterError, match="critical speed"):
        cornering.yaw_rate_gain(oversteer, above)


def test_a_non_vehicle_is_a_type_error():
    with pytest.raises(TypeError, match="vehicle must be a VehicleParams"):
        cornering.understeer_gradient({"mass": 1500})
