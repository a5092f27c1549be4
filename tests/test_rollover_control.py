"""Rollover stability control: the NHTSA fishhook of the tall SUV without wheel lift, the law
sample by sample, and the two-wheel lift metric."""

from __future__ import annotations

import math

import numpy as np
import pytest
from quoted_numbers import check_quoted

from controllers.chassis import RolloverStabilityControl
from controllers.ride.active_anti_roll_bar import ActiveAntiRollBar
from vdc import simulate
from vdc.errors import ConfigError, ParameterError
from vdc.maneuvers.nhtsa_fishhook import nhtsa_fishhook
from vdc.metrics import two_wheel_lift_time, wheel_lift_time
from vdc.params import preset
from vdc.plants import HydraulicBrake, PlanarVehicle, series

SUV = preset("high_cg_suv")
CAR = PlanarVehicle(vehicle=SUV, roll=True)
PLANT = series(HydraulicBrake(), CAR)
WHEELS = ("fl", "fr", "rl", "rr")


def _loads(run) -> np.ndarray:
    return np.column_stack([run[f"normal_load_{w}"] for w in WHEELS])


def _brake_effort(run) -> float:
    """∫ T_b dt [N m s] of the rollover control's brake."""
    return float(np.sum(run["rollover_brake_torque"]) * (run.time[1] - run.time[0]))


@pytest.fixture(scope="module")
def fishhook_runs():
    test = nhtsa_fishhook(CAR, SUV, entry_speed_kph=80.0)
    passive = simulate(PLANT, None, test)
    controlled = simulate(PLANT, {"rsc": RolloverStabilityControl()}, test)
    with_bars = simulate(PLANT, {"rsc": RolloverStabilityControl(),
                                 "bar": ActiveAntiRollBar(vehicle=SUV, front_share=0.6)}, test)
    return test, passive, controlled, with_bars


def test_the_fishhook_lifts_no_wheel_with_rollover_control(fishhook_runs):
    _, passive, controlled, _ = fishhook_runs
    assert wheel_lift_time(passive.time, _loads(passive)) > 0.2  # the passive SUV lifts one
    assert wheel_lift_time(controlled.time, _loads(controlled)) == 0.0
    assert two_wheel_lift_time(controlled.time, _loads(controlled)) == 0.0
    assert np.abs(controlled["load_transfer_ratio"]).max() < 0.8
    assert _brake_effort(controlled) > 0  # it acted, through the outer front brakes only
    for wheel in ("rl", "rr"):
        assert np.abs(controlled[f"brake_pressure_{wheel}"]).max() < 1.0
    check_quoted("rsc.passive_wheel_lift_s", wheel_lift_time(passive.time, _loads(passive)))
    check_quoted("rsc.passive_two_wheel_lift_s", two_wheel_lift_time(passive.time,
                                                                    _loads(passive)))
    check_quoted("rsc.passive_peak_ltr", np.abs(passive["load_transfer_ratio"]).max())
    check_quoted("rsc.peak_ltr", np.abs(controlled["load_transfer_ratio"]).max())
    check_quoted("rsc.brake_effort_kNms", _brake_effort(controlled) / 1000)
    at = int(round(2.5 / (passive.time[1] - passive.time[0])))
    check_quoted("rsc.passive_speed_at_2_5_s_kph", passive["speed"][at] * 3.6)
    check_quoted("rsc.passive_final_speed_kph", passive["speed"][-1] * 3.6)
    check_quoted("rsc.controlled_speed_at_2_5_s_kph", controlled["speed"][at] * 3.6)
    check_quoted("rsc.controlled_final_speed_kph", controlled["speed"][-1] * 3.6)


def test_with_the_active_bars_fitted_nothing_lifts_at_less_roll_and_no_more_braking(
        fishhook_runs):
    """The bars cut the roll; the load transfer, m a_y h over the track in total, they mostly
    move between the axles, so the braking falls only a little."""
    _, _, controlled, with_bars = fishhook_runs
    assert wheel_lift_time(with_bars.time, _loads(with_bars)) == 0.0
    assert np.abs(with_bars["roll_angle"]).max() < 0.6 * np.abs(controlled["roll_angle"]).max()
    assert _brake_effort(with_bars) < _brake_effort(controlled)
    check_quoted("rsc.with_bars_brake_effort_kNms", _brake_effort(with_bars) / 1000)


def test_the_law_brakes_the_outer_front_wheel_and_cuts_the_drive_in_proportion():
    control = RolloverStabilityControl(ltr_on=0.6, ltr_full=0.9, lead_time=0.0,
                                       max_torque=3000.0)
    demand = {"drive_torque_rl": 400.0, "drive_torque_rr": 400.0,
              "brake_pressure_command_fl": 1e5}
    halfway = control.step(0.0, {"load_transfer_ratio": 0.75}, demand)
    gain = control.brake.torque_gain
    assert halfway["rollover_brake_torque"] == pytest.approx(1500.0)
    assert halfway["brake_pressure_command_fr"] == pytest.approx(1500.0 / gain)  # outer: fr
    assert halfway["brake_pressure_command_fl"] == pytest.approx(1e5)  # the driver's
    assert halfway["drive_torque_rr"] == pytest.approx(200.0)
    full = control.step(0.01, {"load_transfer_ratio": -0.95}, demand)
    assert full["brake_pressure_command_fl"] == pytest.approx(1e5 + 3000.0 / gain)
    assert full["brake_pressure_command_fr"] == 0.0
    assert full["drive_torque_rl"] == 0.0
    calm = control.step(0.02, {"load_transfer_ratio": 0.3}, demand)
    assert calm["rollover_intervention"] == 0.0 and calm["drive_torque_rl"] == 400.0


def test_the_prediction_leads_a_rising_ratio_by_its_filtered_rate():
    control = RolloverStabilityControl(lead_time=0.1, rate_filter_time=0.05, dt=0.01)
    first = control.step(0.0, {"load_transfer_ratio": 0.5}, {})
    assert first["load_transfer_ratio_predicted"] == pytest.approx(0.5)  # no rate at the start
    decay = math.exp(-0.01 / 0.05)
    rate = 0.0
    for k, ratio in enumerate((0.52, 0.54, 0.56), start=1):  # rising at 2 /s
        rate = decay * rate + (1 - decay) * 2.0
        sample = control.step(0.01 * k, {"load_transfer_ratio": ratio}, {})
        assert sample["load_transfer_ratio_predicted"] == pytest.approx(ratio + 0.1 * rate)
    assert sample["rollover_intervention"] > 0  # 0.56 + 0.1 × 0.98: past ltr_on = 0.6


def _reversals(torque: np.ndarray) -> int:
    """How often the brake torque turns between rising and falling (steps over 50 N m, per
    10 ms sample): a chattering brake turns at every sample."""
    steps = np.diff(torque[::10])
    steps = steps[np.abs(steps) > 50.0]
    return int(np.sum(np.sign(steps[1:]) != np.sign(steps[:-1])))


def test_the_brake_does_not_chatter_with_or_without_the_active_bars(fishhook_runs):
    test, _, controlled, with_bars = fishhook_runs
    assert _reversals(controlled["rollover_brake_torque"]) <= 10
    assert _reversals(with_bars["rollover_brake_torque"]) <= 10
    unfiltered = simulate(PLANT, {"rsc": RolloverStabilityControl(
        lead_time=0.1, rate_filter_time=1e-4), "bar": ActiveAntiRollBar(
        vehicle=SUV, front_share=0.6)}, test)
    assert _reversals(unfiltered["rollover_brake_torque"]) > 50  # what the filter prevents


def test_fused_and_numeric_runs_agree(fishhook_runs):
    test = fishhook_runs[0]
    fused = simulate(PLANT, {"rsc": RolloverStabilityControl()}, test, fused=True)
    numeric = simulate(PLANT, {"rsc": RolloverStabilityControl()}, test, fused=False)
    for name in ("load_transfer_ratio", "brake_pressure_command_fl",
                 "brake_pressure_command_fr", "rollover_brake_torque", "roll_angle", "vx"):
        scale = 1 + np.abs(numeric[name]).max()
        assert np.abs(fused[name] - numeric[name]).max() <= 1e-9 * scale, name


def test_without_cut_drive_it_leaves_the_drive_torques_to_others():
    control = RolloverStabilityControl(cut_drive=False)
    assert not any(name.startswith("drive_torque") for name in control.output_names)


def test_bad_settings_are_refused_with_what_was_expected():
    with pytest.raises(ParameterError, match="ltr_on < ltr_full"):
        RolloverStabilityControl(ltr_on=0.9, ltr_full=0.8)
    with pytest.raises(ParameterError, match="ltr_on < ltr_full <= 1"):
        RolloverStabilityControl(ltr_full=1.2)
    with pytest.raises(ParameterError, match="lead_time"):
        RolloverStabilityControl(lead_time=-0.1)
    with pytest.raises(ParameterError, match="rate_filter_time"):
        RolloverStabilityControl(rate_filter_time=0.0)
    with pytest.raises(ConfigError, match="rate_filter_time would not be used with "
                                          "lead_time = 0"):
        RolloverStabilityControl(lead_time=0.0, rate_filter_time=0.1)
    with pytest.raises(ParameterError, match="max_torque"):
        RolloverStabilityControl(max_torque=0.0)
    with pytest.raises(ConfigError, match="front wheels"):
        RolloverStabilityControl(brake=HydraulicBrake(wheels=("fl", "fr")))


def test_two_wheel_lift_counts_only_a_whole_side_off_the_ground():
    time = np.arange(10) * 0.1
    loads = np.full((10, 4), 1000.0)
    loads[2:4, 0] = loads[2:4, 2] = 0.0  # fl and rl: the whole left side for 0.2 s
    loads[6:9, 1] = 0.0  # fr alone for 0.3 s
    assert two_wheel_lift_time(time, loads) == pytest.approx(0.2)
    assert wheel_lift_time(time, loads) == pytest.approx(0.5)
    assert math.isclose(two_wheel_lift_time(time, np.full((10, 4), 1.0)), 0.0)
    with pytest.raises(ParameterError, match="fl"):
        two_wheel_lift_time(time, loads[:, :3])
