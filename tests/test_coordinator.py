"""The chassis coordinator: vectoring first, rear steer next, the brakes only for the rest;
the FMVSS 126 series with less braking than brake-only ESC, with any actuator failed, and
every allocation inside its limits and rate bounds."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from quoted_numbers import check_quoted

from controllers.chassis import ChassisCoordinator
from controllers.yaw.esc import ESC
from vdc.errors import ConfigError, ParameterError
from vdc.maneuvers.fmvss126 import sine_with_dwell_series
from vdc.plants import HydraulicBrake, PlanarVehicle, series
from vdc.scenarios.builtin_suite import ESC_SERIES_BRAKE_EFFORT, WEAK_MOTORS

CAR = PlanarVehicle(rear_steer=True)
DESIGN = CAR.bicycle_parameters()
PLANT = series(HydraulicBrake(), CAR)
BASE_AMPLITUDE = 20.633115149354108
"""[deg] the sedan's FMVSS 126 base amplitude A (scenario esc_lqr_sine_with_dwell)."""
STRAIGHT = {"vx": 22.0, "vy": 0.0, "yaw_rate": 0.0, "side_slip": 0.0,
            **{f"normal_load_{w}": 4500.0 for w in ("fl", "fr", "rl", "rr")},
            **{f"tire_force_y_{w}": 0.0 for w in ("fl", "fr", "rl", "rr")},
            **{f"wheel_speed_{w}": 70.0 for w in ("fl", "fr", "rl", "rr")}}


def _series(**settings):
    made = []

    def make():
        made.append(ChassisCoordinator(vehicle=DESIGN, **settings))
        return {"coordinator": made[-1]}

    result = sine_with_dwell_series(PLANT, CAR.vehicle, make, base=BASE_AMPLITUDE)
    return result, [record for coordinator in made for record in coordinator.records]


def _passes(result) -> None:
    assert result.passed, result.to_pandas()
    assert result.amplitudes[-1] == pytest.approx(270.0)


def _within_every_bound(records) -> None:
    assert records
    assert all(record.status == "solved" for record in records)
    assert all(record.within_bounds() for record in records)


@pytest.mark.slow
def test_the_series_passes_with_less_braking_than_brake_only_esc():
    esc = sine_with_dwell_series(PLANT, CAR.vehicle, lambda: {"esc": ESC(DESIGN, upper="lqr")},
                                 base=BASE_AMPLITUDE)
    result, records = _series(max_motor_torque=WEAK_MOTORS)
    _passes(result)
    _within_every_bound(records)
    braking, brake_only = sum(result.brake_efforts), sum(esc.brake_efforts)
    assert 0 < braking < 0.5 * brake_only
    assert brake_only == pytest.approx(ESC_SERIES_BRAKE_EFFORT, rel=1e-3)  # the suite's bound
    check_quoted("coordinator.brake_effort_bar_s", braking)
    check_quoted("coordinator.esc_brake_effort_bar_s", brake_only)


@pytest.mark.slow
@pytest.mark.parametrize("failed", [
    {"max_motor_torque": 0.0},
    {"max_rear_steer": 0.0},
    {"max_brake_torque": 0.0},
    {"max_motor_torque": 0.0, "max_rear_steer": 0.0},
], ids=["motors", "rear steer", "brakes", "motors and rear steer"])
def test_with_an_actuator_failed_the_others_take_its_share(failed):
    result, records = _series(**failed)
    _passes(result)
    _within_every_bound(records)
    shares = {name: max(abs(record.solution[i]) for record in records)
              for i, name in enumerate(records[0].names)}
    if failed.get("max_motor_torque") == 0.0:
        assert shares["drive_torque_fl"] == shares["drive_torque_fr"] == 0.0
    if failed.get("max_rear_steer") == 0.0:
        assert shares["steer_rear"] == 0.0
    braked = max(record.brake_forces.max() for record in records)
    if failed.get("max_brake_torque") == 0.0:
        assert braked == 0.0 and sum(result.brake_efforts) == 0.0
    else:
        assert braked > 0.0  # the brakes took what the failed actuator left


def _sample(coordinator: ChassisCoordinator, moment: float, signals=STRAIGHT):
    """One allocation of ``moment`` (the LQR bypassed), on a straight run by default."""
    coordinator.law.moment = lambda measured: moment
    values = coordinator.step(0.0, signals, {})
    return values, coordinator.records[-1]


def test_the_vectoring_comes_first_the_rear_steer_next_and_the_brakes_last():
    small = _sample(ChassisCoordinator(vehicle=DESIGN), 1000.0)[0]
    assert small["coordinator_moment_vectoring"] > 5 * abs(small["coordinator_moment_rear_steer"])
    assert small["coordinator_moment_brakes"] == 0.0
    total = (small["coordinator_moment_vectoring"] + small["coordinator_moment_rear_steer"])
    assert total == pytest.approx(1000.0, rel=2e-3)
    assert small["drive_torque_fl"] + small["drive_torque_fr"] == pytest.approx(0.0, abs=1.0)
    no_motors = _sample(ChassisCoordinator(vehicle=DESIGN, max_motor_torque=0.0), 1000.0)[0]
    one_step = DESIGN.lr * DESIGN.cornering_stiffness_rear * np.radians(30.0) * 0.01
    assert abs(no_motors["coordinator_moment_rear_steer"]) == pytest.approx(one_step, rel=1e-4)
    assert no_motors["coordinator_moment_rear_steer"] + no_motors[
        "coordinator_moment_brakes"] == pytest.approx(1000.0, rel=2e-3)  # the rest braked
    # rate bounds: in one 10 ms sample a motor moves 500 N m and the rear steer 0.3°
    large, record = _sample(ChassisCoordinator(vehicle=DESIGN), 5000.0)
    assert record.upper[0] == pytest.approx(50e3 * 0.01 / DESIGN.wheel_radius)
    assert large["coordinator_moment_brakes"] == pytest.approx(
        5000.0 - large["coordinator_moment_vectoring"] - large["coordinator_moment_rear_steer"],
        rel=1e-3)
    assert large["brake_pressure_command_fl"] > 0  # a left wheel yaws the car left


def test_the_rear_steer_is_bounded_by_the_rear_axles_grip():
    cornering = {**STRAIGHT, "tire_force_y_rl": 4200.0, "tire_force_y_rr": 4500.0}
    spare = (2 * 4500.0 - 8700.0) / DESIGN.cornering_stiffness_rear  # 300 N left, leftwards
    assert spare < np.radians(30.0) * 0.01  # tighter than one sample's steer rate
    coordinator = ChassisCoordinator(vehicle=DESIGN, max_motor_torque=0.0)
    values, record = _sample(coordinator, -20_000.0, cornering)  # more rear force leftwards
    assert record.upper[2] == pytest.approx(spare)
    assert values["steer_rear"] == pytest.approx(spare)
    assert values["coordinator_moment_brakes"] < -1000.0  # the brakes take some of the rest


def test_bad_settings_are_refused_with_what_was_expected():
    with pytest.raises(ConfigError, match="axle must be one of"):
        ChassisCoordinator(vehicle=DESIGN, axle="centre")
    with pytest.raises(ParameterError, match="max_motor_torque"):
        ChassisCoordinator(vehicle=DESIGN, max_motor_torque=-1.0)
    with pytest.raises(ParameterError, match="rear_steer_cost"):
        ChassisCoordinator(vehicle=DESIGN, rear_steer_cost=0.0)
    with pytest.raises(ConfigError, match="understeering"):
        ChassisCoordinator(vehicle=dataclasses.replace(
            DESIGN, cornering_stiffness_rear=0.5 * DESIGN.cornering_stiffness_front))
    with pytest.raises(ConfigError, match="four wheels"):
        ChassisCoordinator(vehicle=DESIGN, brake=HydraulicBrake(wheels=("fl", "fr")))
    with pytest.raises(ConfigError, match="max_rear_steer, rear_steer_cost would not be used "
                                          "without rear_steer"):
        ChassisCoordinator(vehicle=DESIGN, rear_steer=False, max_rear_steer=0.05,
                           rear_steer_cost=3.0)


def test_the_drivers_braking_goes_to_the_motors_first_and_the_rest_to_the_friction_brakes():
    braking = {**STRAIGHT, "wheel_speed_fl": 70.0, "wheel_speed_fr": 70.0}
    coordinator = ChassisCoordinator(vehicle=DESIGN, max_motor_torque_rate=1e9)
    coordinator.law.moment = lambda measured: 0.0
    gain = coordinator.brake.torque_gain
    pedal = {f"brake_pressure_command_{w}": 40e5 for w in ("fl", "fr", "rl", "rr")}
    values = coordinator.step(0.0, braking, pedal)  # 1000 N m asked of each front wheel
    assert values["drive_torque_fl"] == pytest.approx(-1000.0, rel=1e-3)  # the motors brake
    assert values["brake_pressure_command_fl"] == pytest.approx(0.0, abs=2e-3 * 40e5)
    assert values["brake_pressure_command_rl"] == pytest.approx(40e5)  # no motor at the rear
    hard = {name: 2.5 * value for name, value in pedal.items()}  # 2500 N m a wheel
    values = coordinator.step(0.01, braking, hard)
    motors = -(values["drive_torque_fl"] + values["drive_torque_fr"])
    friction = gain * (values["brake_pressure_command_fl"] + values["brake_pressure_command_fr"])
    assert motors == pytest.approx(2 * 1142.9, rel=1e-3)  # 80 kW at 70 rad/s
    assert motors + friction == pytest.approx(5000.0, rel=1e-3)  # the demand, all of it
    slow = {**braking, "vx": 1.0, "wheel_speed_fl": 3.0, "wheel_speed_fr": 3.0}
    values = ChassisCoordinator(vehicle=DESIGN, max_motor_torque_rate=1e9).step(0.0, slow, pedal)
    assert values["drive_torque_fl"] == pytest.approx(0.0, abs=1.0)  # faded out
    assert gain * values["brake_pressure_command_fl"] == pytest.approx(1000.0, rel=1e-3)
