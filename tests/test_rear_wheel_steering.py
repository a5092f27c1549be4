"""Active rear-wheel steering: the zero-side-slip feed-forward against the bicycle's steady
state, the feedback's design, and the ISO 7401 step steer on the Magic Formula car."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from quoted_numbers import check_quoted

from controllers.chassis import RearWheelSteering, rear_steer_design_model, zero_side_slip_ratio
from linear_models import bicycle
from vdc import simulate
from vdc.errors import ConfigError, ParameterError
from vdc.maneuvers import step_steer
from vdc.plants import PlanarVehicle

CAR = PlanarVehicle(rear_steer=True)
DESIGN = CAR.bicycle_parameters()
STEP = step_steer(25.0, speed_kph=80.0, vehicle=CAR.vehicle)
"""ISO 7401 step steer at 80 km/h: 3.8 m/s² steady on the passive car."""
STEADY_FROM = 3.0
"""[s] the step steer's yaw rate has settled after this (the steer ends at 0.56 s)."""


def _steady_state(vehicle, vx: float, front: float, rear: float) -> tuple[float, float]:
    """(β, r) at rest of the linear bicycle with both steer angles held: −A⁻¹ B u."""
    model = bicycle(vehicle, vx, form="side_slip", rear_steer=True)
    inputs = dict.fromkeys(model.input_labels, 0.0) | {"steer_front": front, "steer_rear": rear}
    u = np.array([inputs[name] for name in model.input_labels])
    beta, yaw_rate = -np.linalg.solve(np.asarray(model.A), np.asarray(model.B) @ u)
    return float(beta), float(yaw_rate)


@pytest.mark.parametrize("vx", [3.0, 10.0, 22.2, 40.0])
def test_the_feedforward_ratio_zeroes_the_bicycles_steady_side_slip(vx):
    ratio = zero_side_slip_ratio(DESIGN, vx)
    beta, yaw_rate = _steady_state(DESIGN, vx, 1.0, ratio)
    assert abs(beta) < 1e-12
    passive_beta, passive_yaw_rate = _steady_state(DESIGN, vx, 1.0, 0.0)
    assert abs(passive_beta) > 1e-3
    # the yaw rate depends on δ_f − δ_r alone: cancelling β costs the factor 1 − k
    assert yaw_rate == pytest.approx((1 - ratio) * passive_yaw_rate, rel=1e-12)
    # the overlay δ_f = δ_d / (1 − k), δ_r = k δ_f: zero β at the passive yaw rate
    beta, yaw_rate = _steady_state(DESIGN, vx, 1 / (1 - ratio), ratio / (1 - ratio))
    assert abs(beta) < 1e-12 and yaw_rate == pytest.approx(passive_yaw_rate, rel=1e-12)


def test_the_rear_steers_against_the_front_below_the_crossover_speed_and_with_it_above():
    m, lf, lr, wheelbase = DESIGN.mass, DESIGN.lf, DESIGN.lr, DESIGN.wheelbase
    crossover = math.sqrt(lr * wheelbase * DESIGN.cornering_stiffness_rear / (lf * m))
    assert zero_side_slip_ratio(DESIGN, 0.0) == pytest.approx(-lr / lf)  # the kinematic limit
    assert zero_side_slip_ratio(DESIGN, 0.9 * crossover) < 0 < zero_side_slip_ratio(
        DESIGN, 1.1 * crossover)
    assert abs(zero_side_slip_ratio(DESIGN, crossover)) < 1e-12
    assert 0.32 < zero_side_slip_ratio(DESIGN, 80 / 3.6) < 0.33  # the sedan at 80 km/h


@pytest.mark.parametrize("overlay", [False, True])
def test_the_feedback_stabilises_the_design_model_at_every_grid_speed(overlay):
    controller = RearWheelSteering(vehicle=DESIGN, front_overlay=overlay)
    schedule = controller._feedback.design
    for speed, design in zip(schedule.speeds, schedule.designs, strict=True):
        model = rear_steer_design_model(DESIGN, speed, overlay)
        closed = np.asarray(model.A) - np.asarray(model.B) @ design.gain
        assert np.linalg.eigvals(closed).real.max() < 0, speed
    expected = ("vy", "yaw_rate", "side_slip_error_integral",
                *(("yaw_rate_error_integral",) if overlay else ()))
    assert schedule.state_names == expected


def _runs():
    passive = simulate(CAR, {}, STEP, plant_dt=1e-3)
    rear = simulate(CAR, {"rws": RearWheelSteering(vehicle=DESIGN)}, STEP, plant_dt=1e-3)
    both = simulate(CAR, {"rws": RearWheelSteering(vehicle=DESIGN, front_overlay=True)}, STEP,
                    plant_dt=1e-3)
    return passive, rear, both


@pytest.fixture(scope="module")
def step_runs():
    return _runs()


def _peak_side_slip(run) -> float:
    return float(np.abs(run["side_slip"]).max())


def _steady_yaw_rate(run) -> float:
    return float(np.mean(run["yaw_rate"][run.time >= STEADY_FROM]))


def test_with_the_front_overlay_the_step_steer_side_slip_is_a_quarter_at_the_passive_yaw_gain(
        step_runs):
    passive, _, both = step_runs
    assert _peak_side_slip(both) <= 0.25 * _peak_side_slip(passive)
    assert abs(_steady_yaw_rate(both) / _steady_yaw_rate(passive) - 1) <= 0.10
    check_quoted("rws.passive_peak_side_slip_deg", math.degrees(_peak_side_slip(passive)))
    check_quoted("rws.overlay_peak_side_slip_deg", math.degrees(_peak_side_slip(both)))
    check_quoted("rws.overlay_yaw_rate_ratio", _steady_yaw_rate(both) / _steady_yaw_rate(passive))


def test_rear_steer_alone_cancels_the_side_slip_at_the_cost_the_kinematics_set(step_runs):
    """No rear steer alone keeps the yaw gain within 10 % and cuts β to a quarter: the yaw rate
    follows δ_f − δ_r, so a zero-β rear steer lowers it by the factor 1 − k(v)."""
    passive, rear, _ = step_runs
    assert _peak_side_slip(rear) <= 0.25 * _peak_side_slip(passive)
    ratio = zero_side_slip_ratio(DESIGN, 80 / 3.6)
    assert _steady_yaw_rate(rear) / _steady_yaw_rate(passive) == pytest.approx(1 - ratio,
                                                                             abs=0.05)
    check_quoted("rws.rear_peak_side_slip_deg", math.degrees(_peak_side_slip(rear)))
    check_quoted("rws.rear_yaw_rate_ratio", _steady_yaw_rate(rear) / _steady_yaw_rate(passive))


def test_the_commands_respect_their_angle_and_rate_limits(step_runs):
    controller = RearWheelSteering(vehicle=DESIGN, front_overlay=True,
                                   max_rear_steer=math.radians(0.3),
                                   max_rear_steer_rate=math.radians(2.0),
                                   max_front_overlay=math.radians(0.2))
    run = simulate(CAR, {"rws": controller}, STEP, plant_dt=1e-3)
    rear = run["steer_rear"]
    assert np.abs(rear).max() <= math.radians(0.3) + 1e-12
    assert np.abs(rear).max() > math.radians(0.29)  # the limit is reached
    steps = np.abs(np.diff(rear))
    assert steps.max() <= math.radians(2.0) * controller.dt + 1e-12
    sampled = np.arange(0, run.time.size, round(controller.dt / 1e-3))  # held from there
    driver = STEP.signals["steer_front"](run.time[sampled])
    overlay = np.abs(run["steer_front"][sampled] - driver)
    assert overlay.max() <= math.radians(0.2) + 1e-12
    assert overlay.max() > math.radians(0.19)


@pytest.mark.parametrize("speed_kph, sign", [(20.0, -1.0), (120.0, 1.0)])
def test_the_rear_steer_is_counter_phase_at_low_speed_and_in_phase_at_high_speed(speed_kph,
                                                                                 sign):
    test = step_steer(20.0, speed_kph=speed_kph, vehicle=CAR.vehicle)
    run = simulate(CAR, {"rws": RearWheelSteering(vehicle=DESIGN)}, test, plant_dt=1e-3)
    steady = run.time >= STEADY_FROM
    assert np.all(sign * run["steer_rear"][steady] > 0)
    assert np.abs(run["side_slip"][steady]).max() < 0.1 * np.abs(
        simulate(CAR, {}, test, plant_dt=1e-3)["side_slip"][steady]).max()


def test_the_feedback_removes_the_side_slip_a_wrong_cornering_stiffness_leaves():
    wrong = dataclasses.replace(DESIGN, cornering_stiffness_front=0.8
                                * DESIGN.cornering_stiffness_front)
    alone = simulate(CAR, {"rws": RearWheelSteering(vehicle=wrong, feedback=False)}, STEP,
                     plant_dt=1e-3)
    closed = simulate(CAR, {"rws": RearWheelSteering(vehicle=wrong)}, STEP, plant_dt=1e-3)
    steady = alone.time >= STEADY_FROM
    left = np.abs(alone["side_slip"][steady]).mean()
    assert left > math.radians(0.1)
    assert np.abs(closed["side_slip"][steady]).mean() < 0.1 * left


@pytest.mark.parametrize("overlay", [False, True])
def test_fused_and_numeric_runs_agree(overlay):
    make = lambda: {"rws": RearWheelSteering(vehicle=DESIGN, front_overlay=overlay)}  # noqa: E731
    fused = simulate(CAR, make(), STEP, plant_dt=1e-3, fused=True)
    numeric = simulate(CAR, make(), STEP, plant_dt=1e-3, fused=False)
    for name in ("steer_rear", "steer_front", "side_slip", "yaw_rate",
                 "rear_steer_yaw_rate_reference", "rear_steer_feedforward"):
        scale = 1 + np.abs(numeric[name]).max()
        assert np.abs(fused[name] - numeric[name]).max() <= 1e-9 * scale, name


def test_bad_settings_are_refused_with_what_was_expected():
    with pytest.raises(ConfigError, match="understeering"):
        RearWheelSteering(vehicle=dataclasses.replace(
            DESIGN, cornering_stiffness_rear=0.5 * DESIGN.cornering_stiffness_front))
    with pytest.raises(ConfigError, match="side_slip_error_integral"):
        RearWheelSteering(vehicle=DESIGN, state_weights={"side_slip_integral": 1.0})
    with pytest.raises(ConfigError, match="yaw_rate_error_integral"):
        RearWheelSteering(vehicle=DESIGN, state_weights={"yaw_rate_error_integral": 1.0})
    with pytest.raises(ParameterError, match="state_weights"):
        RearWheelSteering(vehicle=DESIGN, state_weights={"vy": -1.0})
    with pytest.raises(ParameterError, match="max_rear_steer"):
        RearWheelSteering(vehicle=DESIGN, max_rear_steer=0.0)
    with pytest.raises(ParameterError, match="dt"):
        RearWheelSteering(vehicle=DESIGN, dt=-0.01)
    with pytest.raises(ConfigError, match="max_front_overlay would not be used without "
                                          "front_overlay"):
        RearWheelSteering(vehicle=DESIGN, max_front_overlay=0.02)
    with pytest.raises(ConfigError, match="steer_weight would not be used without feedback"):
        RearWheelSteering(vehicle=DESIGN, feedback=False, steer_weight=10.0)


def test_a_run_without_the_drivers_steer_is_refused():
    with pytest.raises(ConfigError, match="'steer_front' from the driver"):
        simulate(CAR, {"rws": RearWheelSteering(vehicle=DESIGN)}, {"mu_fl": 1.0}, t_final=0.1)


def test_a_plant_without_rear_steer_is_refused_by_name():
    with pytest.raises(ConfigError, match="steer_rear"):
        simulate(PlanarVehicle(), {"rws": RearWheelSteering(vehicle=DESIGN)}, STEP,
                 t_final=0.1)


def test_the_suites_passive_references_are_the_passive_cars(step_runs):
    from vdc.scenarios.builtin_suite import (
        PASSIVE_STEP_STEER_SIDE_SLIP,
        PASSIVE_STEP_STEER_YAW_RATE,
    )

    passive = step_runs[0]
    assert _peak_side_slip(passive) == pytest.approx(PASSIVE_STEP_STEER_SIDE_SLIP, rel=1e-3)
    assert passive["yaw_rate"][-1] == pytest.approx(PASSIVE_STEP_STEER_YAW_RATE, rel=1e-3)
