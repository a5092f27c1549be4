"""Slip definitions, corner kinematics and slip angles (ISO 8855)."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest

from vdc.conventions import (
    GRAVITY,
    V_MIN,
    WHEELS,
    braking_slip,
    corner_velocities,
    longitudinal_slip,
    slip_angles,
    traction_slip,
)
from vdc.params import VehicleParams

VEHICLE = VehicleParams()


def test_wheel_order_and_gravity():
    assert WHEELS == ("fl", "fr", "rl", "rr")
    assert GRAVITY == 9.80665


def test_slip_definitions_and_their_relations():
    radius, speed = 0.3, 20.0
    braking_wheel = 0.9 * speed / radius
    assert longitudinal_slip(braking_wheel, radius, speed) == pytest.approx(-0.1)
    assert braking_slip(braking_wheel, radius, speed) == pytest.approx(0.1)
    assert longitudinal_slip(0.0, radius, speed) == pytest.approx(-1.0), "locked wheel"
    driving_wheel = 1.25 * speed / radius
    assert longitudinal_slip(driving_wheel, radius, speed) == pytest.approx(0.25)
    assert traction_slip(driving_wheel, radius, speed) == pytest.approx(0.2), "(Rω−V)/(Rω)"
    assert traction_slip(10.0, radius, 0.0) == pytest.approx(1.0), "spinning at standstill"


def test_slip_is_finite_at_standstill():
    assert longitudinal_slip(0.0, 0.3, 0.0) == 0.0
    assert longitudinal_slip(1.0, 0.3, 0.0) == pytest.approx(0.3 / V_MIN)
    assert traction_slip(0.0, 0.3, 0.0) == 0.0


def test_corner_velocities_of_a_yawing_car():
    vx, vy, r = 20.0, 0.5, 0.3
    corner_vx, corner_vy = corner_velocities(vx, vy, r, VEHICLE)
    assert corner_vx.fl == pytest.approx(vx - r * VEHICLE.track_front / 2)
    assert corner_vx.rr == pytest.approx(vx + r * VEHICLE.track_rear / 2)
    assert corner_vy.fr == pytest.approx(vy + r * VEHICLE.lf)
    assert corner_vy.rl == pytest.approx(vy - r * VEHICLE.lr)


def test_positive_steer_gives_positive_front_slip_angle_and_zero_rear():
    angles = slip_angles(20.0, 0.0, 0.0, math.radians(2.0), VEHICLE)
    assert angles.fl == pytest.approx(math.radians(2.0))
    assert angles.fr == pytest.approx(math.radians(2.0))
    assert angles.rl == 0.0 and angles.rr == 0.0


def test_slip_angles_match_the_bicycle_linear_form():
    """Small-angle: α_f = δ − (v_y + l_f r)/v_x, α_r = −(v_y − l_r r)/v_x (lecture slide 101)."""
    vx, vy, r, delta = 25.0, 0.2, 0.1, 0.02
    angles = slip_angles(vx, vy, r, delta, VEHICLE)
    front = delta - math.atan((vy + VEHICLE.lf * r) / (vx - r * VEHICLE.track_front / 2))
    assert angles.fl == pytest.approx(front, rel=1e-12)
    assert angles.rr == pytest.approx(-math.atan((vy - VEHICLE.lr * r)
                                                 / (vx + r * VEHICLE.track_rear / 2)), rel=1e-12)


def test_slip_angles_are_finite_at_standstill_and_symbolic():
    assert all(np.isfinite(a) for a in slip_angles(0.0, 0.0, 0.0, 0.1, VEHICLE))
    x = ca.SX.sym("x", 4)
    angles = slip_angles(x[0], x[1], x[2], x[3], VEHICLE)
    function = ca.Function("angles", [x], [ca.vertcat(*angles)])
    point = [18.0, 0.4, 0.2, 0.03]
    np.testing.assert_allclose(
        np.array(function(point)).ravel(), np.array(slip_angles(*point, VEHICLE)), rtol=1e-14
    )


def test_corner_signal_names():
    from vdc.conventions import corner_signal_names

    assert corner_signal_names("mu") == ("mu_fl", "mu_fr", "mu_rl", "mu_rr")
    assert corner_signal_names("mu", ("front", "rear")) == ("mu_front", "mu_rear")
    assert corner_signal_names("mu", ("",)) == ("mu",) == corner_signal_names("mu", ())
