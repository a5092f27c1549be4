"""The nonlinear plants in standard manoeuvres: physics bounds, signs and convergence."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from vdc import cornering, simulate
from vdc.maneuvers import maneuver
from vdc.maneuvers.driver import PreviewDriver, SpeedDriver
from vdc.metrics import (
    circle_understeer_gradient,
    ideal_stopping_distance,
    stopping_distance,
)
from vdc.plants import LongitudinalVehicle, PlanarVehicle, SingleWheel
from vdc.simulation import Standstill
from vdc.tires import LinearTire, MagicFormula
from vdc.tires.magic_formula import LateralCoefficients

KPH = 1 / 3.6
STOPPING_TOLERANCE = 0.01   # acceptance: within 1 % of v²/(2 μ g)
UNDERSTEER_TOLERANCE = 0.03  # acceptance: within 3 % of vdc.cornering
INTEGRATOR_TOLERANCE = 1e-4  # acceptance: RK4 at 1 ms vs 0.1 ms
MU = 0.9


def _no_resistance(vehicle):
    return dataclasses.replace(vehicle, rolling_resistance=0.0, drag_coefficient=0.0)


@pytest.mark.parametrize("bench", ["planar", "single_wheel", "longitudinal"])
def test_locked_wheels_stop_at_the_friction_limit_without_chatter(bench):
    car = _no_resistance(PlanarVehicle().vehicle)
    tire = LinearTire(saturate=True)  # constant friction: |F| = μ F_z once sliding
    plants = {
        "planar": (PlanarVehicle(vehicle=car, tire=tire, cornering_stiffness="tires"),
                   ("fl", "fr", "rl", "rr")),
        "single_wheel": (SingleWheel(vehicle=car, tire=tire), ("",)),
    }
    if bench == "longitudinal":
        plant = LongitudinalVehicle(vehicle=car, tire=tire)
        test = maneuver("straight_braking", speed_kph=100, mu=MU, rise_time=1e-3, wheels=())
        test = dataclasses.replace(test, signals={  # the road's μ reaches mu_front, mu_rear
            "brake_torque_front": 5000.0, "brake_torque_rear": 5000.0},
            info={**test.info, "brake_start": 0.0})
        start = 0.0
    else:
        plant, wheels = plants[bench]
        test = maneuver("straight_braking", speed_kph=100, mu=MU, brake_torque=2500.0,
                        rise_time=1e-3, wheels=wheels)
        start = test.info["brake_start"]
    result = simulate(plant, None, test, stop=[Standstill()])
    assert result.stop_reason.startswith("standstill")
    assert np.all(np.isfinite(result.states))
    assert result.info.get("brake_start", 0.0) == start
    distance = stopping_distance(result, signal="vx")
    assert distance == pytest.approx(ideal_stopping_distance(100 * KPH, MU),
                                     rel=STOPPING_TOLERANCE)
    for name in result.state_names:
        if name.startswith("wheel_speed"):
            assert result[name].min() >= 0.0, f"{name} reversed: chatter"


def test_positive_steer_gives_positive_yaw_rate_and_lateral_acceleration():
    plant = PlanarVehicle()
    result = simulate(plant, None, maneuver("step_steer", amplitude_deg=30.0), t_final=3.0)
    assert result["yaw_rate"][-1] > 0 and result["lateral_acceleration"][-1] > 0
    assert result["y_position"][-1] > 0  # it turned left


def test_double_lane_change_steers_right_on_the_way_back():
    plant = PlanarVehicle()
    test = maneuver("double_lane_change", speed_kph=60)
    result = simulate(plant, {"driver": PreviewDriver(test.path), "speed": SpeedDriver()}, test)
    x, steer = result["x_position"], result["steer_front"]
    leaving = (x > 15.0) & (x < 30.0)   # the left-hand curve into the side lane
    returning = (x > 60.0) & (x < 85.0)  # the right-hand curve back
    assert steer[leaving].max() > 0
    assert steer[returning].min() < 0


def test_split_mu_braking_yaws_toward_the_high_friction_side():
    plant = PlanarVehicle()
    left_high = simulate(plant, None, maneuver("split_mu_braking", mu_left=0.9, mu_right=0.2),
                         t_final=1.5)
    right_high = simulate(plant, None, maneuver("split_mu_braking", mu_left=0.2, mu_right=0.9),
                          t_final=1.5)
    assert left_high["yaw_angle"][-1] > 0.01   # to the left, toward μ = 0.9
    assert right_high["yaw_angle"][-1] < -0.01


def test_rk4_at_one_millisecond_matches_a_tenth_of_a_millisecond_in_sine_with_dwell():
    plant = PlanarVehicle()
    test = maneuver("sine_with_dwell", amplitude_deg=100.0, speed_kph=80.0)
    coarse = simulate(plant, None, test, plant_dt=1e-3)
    fine = simulate(plant, None, test, plant_dt=1e-4)
    # the test's duration is no whole millisecond: each run ends on the first step after it
    common = min(coarse.time.size, fine.time[::10].size)
    np.testing.assert_allclose(coarse.time[:common], fine.time[::10][:common], atol=1e-12)
    for name in ("vx", "vy", "yaw_rate", "yaw_angle", "y_position", "wheel_speed_fl"):
        reference = fine[name][::10][:common]
        error = np.max(np.abs(coarse[name][:common] - reference)) / np.max(np.abs(reference))
        assert error < INTEGRATOR_TOLERANCE, name


def test_constant_radius_test_gives_the_linear_understeer_gradient():
    # Nonlinear Magic Formula tyres; the rear tyre 1.5 × stiffer gives K = 1.7 deg/g, a
    # typical passenger car (the default pair is nearly neutral, 0.5 deg/g, where the load
    # transfer's share of K is large).
    rear = MagicFormula(lateral=LateralCoefficients(a3=1.5 * LateralCoefficients().a3))
    plant = PlanarVehicle(tire_rear=rear, cornering_stiffness="tires")
    test = maneuver("constant_radius", radius=100.0, start_speed_kph=20.0, end_speed_kph=63.0,
                    duration=60.0)
    result = simulate(plant, {"driver": PreviewDriver(test.path), "speed": SpeedDriver()}, test)
    assert result["lateral_acceleration"].max() > 0.3 * 9.80665  # the range was covered
    gradient = circle_understeer_gradient(result, test, wheelbase=plant.vehicle.wheelbase,
                                          after=5.0)
    expected = cornering.understeer_gradient(plant.bicycle_parameters())
    assert gradient.linear_range == pytest.approx(expected, rel=UNDERSTEER_TOLERANCE)
    assert gradient.mean > gradient.linear_range  # load transfer adds understeer with a_y


def test_the_oversteer_car_spins_in_sine_with_dwell_while_the_understeer_car_recovers():
    stable = PlanarVehicle(tire_rear=MagicFormula(
        lateral=LateralCoefficients(a3=1.5 * LateralCoefficients().a3)),
        cornering_stiffness="tires")
    result = simulate(stable, None, maneuver("sine_with_dwell", amplitude_deg=120.0))
    assert abs(result["yaw_rate"][-1]) < 0.05
    loose = PlanarVehicle(tire_rear=MagicFormula(
        lateral=LateralCoefficients(a3=0.7 * LateralCoefficients().a3)),
        cornering_stiffness="tires")
    result = simulate(loose, None, maneuver("sine_with_dwell", amplitude_deg=120.0))
    assert abs(result["yaw_angle"][-1]) > np.pi / 2
