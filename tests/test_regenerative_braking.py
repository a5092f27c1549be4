"""Regenerative braking: the electric motor block, the energy returned, the blend with the
friction brakes, and the hand-over to ABS on a low-friction stop."""

from __future__ import annotations

import math

import numpy as np
import pytest
from quoted_numbers import check_quoted

from controllers.chassis import RegenerativeBraking
from controllers.slip.abs_rule import RuleBasedABS
from vdc import simulate
from vdc.conventions import WHEELS
from vdc.errors import ConfigError, ParameterError
from vdc.maneuvers import pedal_braking
from vdc.maneuvers.fmvss126 import on_road
from vdc.metrics import longest_lock, regenerated_energy, stopping_distance
from vdc.plants import ElectricMotor, HydraulicBrake, PlanarVehicle, series
from vdc.scenarios import run as run_scenario
from vdc.scenarios.builtin_suite import LOCK_LIMIT, STOPPING_BOUND
from vdc.simulation import Standstill

CAR = PlanarVehicle()
MOTOR = ElectricMotor()
PLANT = series(MOTOR, series(HydraulicBrake(), CAR))
PLANT_DT = 5e-4
KINETIC = 0.5 * CAR.vehicle.mass * (100 / 3.6) ** 2
"""[J] at 100 km/h."""


def _stop(controllers, mu: float, pressure_bar: float):
    test = pedal_braking(speed_kph=100.0, pressure_bar=pressure_bar)
    test = on_road(test, mu)
    return test, simulate(PLANT, controllers, test, plant_dt=PLANT_DT,
                          stop=[Standstill("speed")])


def test_the_motor_follows_its_command_with_its_bandwidth_and_limit():
    motor = ElectricMotor(bandwidth=10.0, max_torque=500.0, wheels=("rl",))
    tau = 1 / (2 * math.pi * 10.0)
    run = simulate(motor, None, {"motor_torque_command_rl": -800.0}, t_final=0.2, plant_dt=1e-4)
    expected = -500.0 * (1 - np.exp(-run.time / tau))  # clipped to the limit, first order
    assert np.abs(run["motor_torque_rl"] - expected).max() < 1e-6 * 500.0
    assert np.array_equal(run["drive_torque_rl"], run["motor_torque_rl"])


def test_the_energy_returned_counts_regeneration_only():
    time = np.arange(0.0, 4.0, 1e-3)
    regenerating = time < 2.0
    torque = np.where(regenerating, -500.0, 300.0)  # then driving
    signals = {"motor_torque_fl": torque, "wheel_speed_fl": np.full(time.size, 50.0),
               "motor_torque_fr": np.zeros(time.size), "wheel_speed_fr": np.full(time.size,
                                                                                  50.0)}

    class Run:
        def __init__(self):
            self.time = time

        def __getitem__(self, name):
            return signals[name]

        def __contains__(self, name):
            return name in signals

    energy = regenerated_energy(Run(), efficiency=0.9)
    assert energy == pytest.approx(0.9 * 500.0 * 50.0 * 2.0, rel=1e-3)
    with pytest.raises(ParameterError, match="efficiency"):
        regenerated_energy(Run(), efficiency=1.5)


@pytest.fixture(scope="module")
def low_friction_stops():
    test, blended = _stop({"brakes": RegenerativeBraking(vehicle=CAR.vehicle)}, 0.3, 150.0)
    _, friction_only = _stop({"abs": RuleBasedABS(CAR.vehicle, dt=0.002)}, 0.3, 150.0)
    return test, blended, friction_only


def test_an_abs_stop_on_low_friction_with_regeneration_stops_short_without_locking():
    result = run_scenario("abs_regen")
    assert result.values["distance_over_ideal"] <= STOPPING_BOUND
    assert result.values["longest_lock_s"] <= LOCK_LIMIT
    assert result.values["regenerated_energy_kj"] > 0
    check_quoted("regen.abs_distance_over_ideal", result.values["distance_over_ideal"])
    check_quoted("regen.abs_energy_kj", result.values["regenerated_energy_kj"])


def test_regeneration_hands_over_to_the_friction_brake_once_abs_acts(low_friction_stops):
    test, blended, friction_only = low_friction_stops
    phase = blended["abs_phase_fl"]
    first = int(np.argmax(phase != 0))
    assert phase[first] != 0  # ABS acted on the front wheel
    after = blended.time > blended.time[first] + 0.05 + 5 / (2 * math.pi * MOTOR.bandwidth)
    assert np.abs(blended["motor_torque_fl"][after]).max() < 10.0  # handed over
    assert np.abs(blended["motor_torque_fl"][:first]).max() > 300.0  # it did regenerate
    for wheel in WHEELS:
        assert longest_lock(blended.time, blended[f"longitudinal_slip_{wheel}"],
                            blended["vx"]) <= LOCK_LIMIT
    distance = stopping_distance(blended, test, signal="speed")
    assert distance == pytest.approx(stopping_distance(friction_only, test, signal="speed"),
                                     rel=0.02)


def test_a_gentle_stop_is_braked_mostly_by_the_motors_within_their_limits():
    _, run = _stop({"brakes": RegenerativeBraking(vehicle=CAR.vehicle)}, 0.9, 25.0)
    share = regenerated_energy(run) / KINETIC
    assert share > 0.3
    check_quoted("regen.gentle_share", share)
    for wheel in MOTOR.wheels:
        torque, spin = run[f"motor_torque_{wheel}"], run[f"wheel_speed_{wheel}"]
        assert np.all(torque <= 1e-9) and np.all(torque >= -MOTOR.max_torque - 1e-9)
        assert np.abs(torque * spin).max() <= 80e3 * 1.02  # the power limit, through the lag
        slow = run["vx"] < 5 / 3.6 - 0.3  # past the fade's end (and the motor's lag)
        assert np.abs(torque[slow]).max() < 1.0
    assert np.all(run["abs_phase_fl"] == 0)  # ABS never acted: no hand-over


def test_fused_and_numeric_runs_agree():
    test = on_road(pedal_braking(speed_kph=60.0, pressure_bar=80.0), 0.4)
    runs = [simulate(PLANT, {"brakes": RegenerativeBraking(vehicle=CAR.vehicle)}, test,
                     plant_dt=PLANT_DT, t_final=2.0, fused=fused) for fused in (True, False)]
    for name in ("motor_torque_command_fl", "brake_pressure_command_fl", "regen_torque_fr",
                 "abs_phase_fl", "wheel_speed_fl", "vx"):
        scale = 1 + np.abs(runs[1][name]).max()
        assert np.abs(runs[0][name] - runs[1][name]).max() <= 1e-9 * scale, name


def test_bad_settings_are_refused_with_what_was_expected():
    with pytest.raises(ParameterError, match="fade_end_speed"):
        RegenerativeBraking(vehicle=CAR.vehicle, fade_start_speed=1.0, fade_end_speed=2.0)
    with pytest.raises(ParameterError, match="handover_time"):
        RegenerativeBraking(vehicle=CAR.vehicle, handover_time=0.0)
    with pytest.raises(ConfigError, match="four wheels"):
        RegenerativeBraking(vehicle=CAR.vehicle, brake=HydraulicBrake(wheels=("fl", "fr")))
    with pytest.raises(ParameterError, match="motor_wheels"):
        RegenerativeBraking(vehicle=CAR.vehicle, motor_wheels=("fl", "fl"))
    with pytest.raises(ConfigError, match="motor_torque_command_rl"):  # no motor at the rear
        simulate(PLANT, {"brakes": RegenerativeBraking(vehicle=CAR.vehicle,
                                                       motor_wheels=("rl", "rr"))},
                 pedal_braking(), t_final=0.01, plant_dt=PLANT_DT)
    with pytest.raises(ParameterError, match="wheels"):
        ElectricMotor(wheels=("fl", "xx"))
    with pytest.raises(ParameterError, match="bandwidth"):
        ElectricMotor(bandwidth=0.0)
