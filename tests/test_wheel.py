"""Wheel spin dynamics, brake regularisation and quasi-static wheel loads."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from vdc.conventions import GRAVITY, longitudinal_slip
from vdc.params import VehicleParams
from vdc.plants.wheel import (
    brake_torque_on_wheel,
    rolling_resistance_torque,
    wheel_loads,
    wheel_spin_acceleration,
)
from vdc.tires import MagicFormula

VEHICLE = VehicleParams()
STEP = 1e-3  # [s] plant step of the simulation core


def _rk4(derivative, state, step):
    k1 = derivative(state)
    k2 = derivative(state + step / 2 * k1)
    k3 = derivative(state + step / 2 * k2)
    k4 = derivative(state + step * k3)
    return state + step / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def test_spin_balance_of_a_free_rolling_driven_wheel():
    """I ω̇ = T_d − R F_x − T_b − f_r F_z R at ω ≫ ω_s."""
    acceleration = wheel_spin_acceleration(
        100.0, 500.0, 200.0, 600.0, 4000.0, wheel_radius=0.3, wheel_inertia=1.5,
        rolling_resistance=0.01,
    )
    assert acceleration == pytest.approx((500.0 - 0.3 * 600.0 - 200.0 - 0.01 * 4000 * 0.3) / 1.5)


def test_brake_and_rolling_resistance_oppose_rotation_and_vanish_at_rest():
    for speed in (-50.0, 50.0):
        assert np.sign(brake_torque_on_wheel(1000.0, speed)) == np.sign(speed)
        assert np.sign(rolling_resistance_torque(4000.0, speed, 0.01, 0.3)) == np.sign(speed)
    assert brake_torque_on_wheel(1000.0, 0.0) == 0.0
    assert brake_torque_on_wheel(-5.0, 10.0) == 0.0, "a negative brake command is no torque"
    assert rolling_resistance_torque(-100.0, 10.0, 0.01, 0.3) == 0.0, "lifted wheel"


def test_braked_wheel_in_the_air_comes_to_rest_without_chatter():
    speed = np.array([60.0])
    history = []
    for _ in range(2000):
        speed = _rk4(
            lambda w: wheel_spin_acceleration(w, 0.0, 1500.0, 0.0, 0.0,
                                              wheel_radius=0.31, wheel_inertia=1.2),
            speed, STEP,
        )
        history.append(speed[0])
    history = np.array(history)
    assert np.all(np.isfinite(history))
    assert np.all(history >= 0.0), "never spins backwards"
    assert np.all(np.diff(history) <= 0.0), "monotone: no chatter about ω = 0"
    assert history[-1] < 1e-3


def test_locked_braking_wheel_stays_locked_without_nan_or_reverse_spin():
    """Quarter vehicle on the Magic Formula tyre, brake torque far above μ F_z R."""
    tire, load = MagicFormula(), 4000.0
    mass = load / GRAVITY

    def derivative(state):
        speed, wheel = state
        kappa = longitudinal_slip(wheel, VEHICLE.wheel_radius, speed)
        force = tire.forces(kappa, 0.0, load, mu=0.9).Fx
        return np.array([
            force / mass,
            wheel_spin_acceleration(wheel, 0.0, 3000.0, force, load,
                                    wheel_radius=VEHICLE.wheel_radius,
                                    wheel_inertia=VEHICLE.wheel_inertia),
        ])

    state = np.array([27.8, 27.8 / VEHICLE.wheel_radius])
    wheel_speeds = []
    while state[0] > 1.0:
        state = _rk4(derivative, state, STEP)
        wheel_speeds.append(state[1])
    wheel_speeds = np.array(wheel_speeds)
    assert np.all(np.isfinite(wheel_speeds)) and np.all(wheel_speeds >= 0.0)
    locked = wheel_speeds[200:] * VEHICLE.wheel_radius
    assert np.all(locked < 0.05 * 27.8), "slides at κ ≈ −1 once locked"


def test_wheel_loads_add_up_and_move_the_right_way():
    loads = wheel_loads(VEHICLE, 3.0, 4.0)
    assert sum(loads) == pytest.approx(VEHICLE.weight)
    static = VEHICLE.static_wheel_loads
    assert loads.rl + loads.rr - static[2] - static[3] == pytest.approx(
        VEHICLE.mass * 3.0 * VEHICLE.cg_height / VEHICLE.wheelbase
    ), "braking/accelerating transfer m a_x h / L"
    assert loads.fr > loads.fl and loads.rr > loads.rl, "left turn loads the right wheels"


def test_lateral_transfer_follows_the_roll_stiffness_distribution():
    ay = 3.0
    loads = wheel_loads(VEHICLE, 0.0, ay)
    share = VEHICLE.roll_stiffness_front / (VEHICLE.roll_stiffness_front
                                            + VEHICLE.roll_stiffness_rear)
    arm = VEHICLE.cg_height - VEHICLE.roll_center_height
    front = VEHICLE.mass * ay / VEHICLE.track_front * (
        arm * share + VEHICLE.roll_center_height * VEHICLE.lr / VEHICLE.wheelbase)
    assert (loads.fr - loads.fl) / 2 == pytest.approx(front)


def test_wheel_loads_clip_at_lift_off_and_keep_the_total():
    loads = wheel_loads(VEHICLE, 0.0, 2.5 * GRAVITY)
    assert loads.fl == 0.0 and loads.rl == 0.0
    assert sum(loads) == pytest.approx(VEHICLE.weight)
    pitched = wheel_loads(VEHICLE, -5 * GRAVITY, 0.0)
    assert pitched.rl == 0.0 and pitched.fl + pitched.fr == pytest.approx(VEHICLE.weight)


def test_wheel_loads_evaluate_symbolically():
    a = ca.SX.sym("a", 2)
    function = ca.Function("loads", [a], [ca.vertcat(*wheel_loads(VEHICLE, a[0], a[1]))])
    point = [1.5, -6.0]
    np.testing.assert_allclose(np.array(function(point)).ravel(),
                               np.array(wheel_loads(VEHICLE, *point)), rtol=1e-14)
