"""The active anti-roll bar on PlanarVehicle(roll=True): the NHTSA fishhook on a tall vehicle,
the understeer balance by the front/rear split, and the rollover metrics."""

from __future__ import annotations

import numpy as np
import pytest
from quoted_numbers import check_quoted

from controllers.ride.active_anti_roll_bar import ActiveAntiRollBar, roll_feedback_design
from vdc import simulate
from vdc.conventions import GRAVITY
from vdc.errors import ChoiceError, ParameterError
from vdc.maneuvers import maneuver
from vdc.maneuvers.fmvss126 import base_amplitude
from vdc.maneuvers.nhtsa_fishhook import FISHHOOK_SCALE, nhtsa_fishhook
from vdc.metrics import (
    peak_load_transfer_ratio,
    rollover_index,
    static_stability_factor,
    understeer_gradient_at,
    wheel_lift_time,
)
from vdc.params import preset
from vdc.plants import PlanarVehicle
from vdc.simulation.results import SimResult

SUV = preset("high_cg_suv")
WHEELS = ("fl", "fr", "rl", "rr")


@pytest.fixture(scope="module")
def plant():
    return PlanarVehicle(vehicle=SUV, roll=True)


@pytest.fixture(scope="module")
def fishhook_runs(plant):
    test = nhtsa_fishhook(plant, SUV, entry_speed_kph=80.0)
    bar = ActiveAntiRollBar(vehicle=SUV, front_share=0.6)
    return test, simulate(plant, None, test), simulate(plant, {"bar": bar}, test)


def _lift(run) -> float:
    return wheel_lift_time(run.time, np.column_stack([run[f"normal_load_{w}"] for w in WHEELS]))


def test_fishhook_amplitude_and_timing_follow_the_procedure(plant, fishhook_runs):
    test, passive, _ = fishhook_runs
    base = base_amplitude(plant, SUV)
    assert test.info["base_amplitude_deg"] == pytest.approx(base, rel=1e-12)
    assert test.info["amplitude_deg"] == pytest.approx(FISHHOOK_SCALE * base, rel=1e-12)
    handwheel = np.degrees(passive["steer_front"]) * SUV.steering_ratio
    amplitude = FISHHOOK_SCALE * base
    assert handwheel.max() == pytest.approx(amplitude, rel=1e-9)
    assert handwheel.min() == pytest.approx(-amplitude, rel=1e-9)
    rate = np.diff(handwheel) / np.diff(passive.time)
    assert np.abs(rate).max() == pytest.approx(720.0, rel=1e-6)  # 720 °/s, no faster
    at_peak = passive.time[np.isclose(handwheel, amplitude, rtol=1e-9)]
    assert at_peak[-1] - at_peak[0] == pytest.approx(0.25, abs=2e-3)  # the 250 ms dwell
    at_counter = passive.time[np.isclose(handwheel, -amplitude, rtol=1e-9)]
    assert at_counter[-1] - at_counter[0] == pytest.approx(3.0, abs=2e-3)  # the 3 s hold
    check_quoted("fishhook.base_amplitude_deg", base)
    check_quoted("fishhook.amplitude_deg", amplitude)


def test_active_bar_halves_the_roll_and_keeps_every_wheel_down(fishhook_runs):
    _, passive, active = fishhook_runs
    assert _lift(passive) > 0.05  # the tall vehicle lifts a wheel without the bar
    assert _lift(active) == 0.0
    assert np.abs(active["roll_angle"]).max() <= 0.5 * np.abs(passive["roll_angle"]).max()
    assert peak_load_transfer_ratio(active) < peak_load_transfer_ratio(passive)


QUOTED_UNDERSTEER = {None: "bar_split.passive_deg_per_g", 0.3: "bar_split.front_30_deg_per_g",
                     0.6: "bar_split.front_60_deg_per_g", 0.8: "bar_split.front_80_deg_per_g"}
"""Front share of the bars' moment (None: passive) → the key under which
docs/active_suspension.md quotes the understeer gradient at 4 m/s² [deg/g]."""


def test_front_rear_split_shifts_the_understeer_balance(plant):
    test = maneuver("ramp_steer", rate_deg_s=13.5, duration=12.0, vehicle=SUV, speed_kph=80.0)
    gradient = {}
    for share in QUOTED_UNDERSTEER:
        controllers = None if share is None else {"bar": ActiveAntiRollBar(vehicle=SUV,
                                                                          front_share=share)}
        run = simulate(plant, controllers, test)
        gradient[share] = understeer_gradient_at(run, wheelbase=SUV.wheelbase,
                                                 lateral_acceleration=4.0)
    # more of the bars' moment at the front: more front load transfer, more understeer
    assert gradient[0.3] < gradient[None] < gradient[0.8]
    assert gradient[0.3] < gradient[0.6] < gradient[0.8]
    for share, key in QUOTED_UNDERSTEER.items():
        check_quoted(key, np.degrees(gradient[share]) * GRAVITY)


def test_active_bar_fused_and_numeric_agree(plant):
    test = maneuver("fishhook", amplitude_deg=120.0, speed_kph=70.0, vehicle=SUV)
    make = lambda: {"bar": ActiveAntiRollBar(vehicle=SUV, front_share=0.55)}  # noqa: E731
    fused = simulate(plant, make(), test, t_final=3.0, fused=True)
    numeric = simulate(plant, make(), test, t_final=3.0, fused=False)
    for name in ("roll_angle", "roll_moment_front", "roll_moment_rear", "lateral_acceleration"):
        scale = 1 + np.abs(numeric[name]).max()
        assert np.abs(fused[name] - numeric[name]).max() <= 1e-9 * scale, name


def test_bar_designed_on_yaw_roll_feeds_back_the_lateral_states(plant, fishhook_runs):
    test, passive, _ = fishhook_runs
    design = roll_feedback_design(SUV, model="yaw_roll", speed=80.0 / 3.6)
    assert set(design.gain_for("roll_moment")) == {"side_slip", "yaw_rate", "roll_rate",
                                                   "roll_angle"}
    run = simulate(plant, {"bar": ActiveAntiRollBar(vehicle=SUV, front_share=0.6,
                                                    design=design)}, test)
    assert _lift(run) == 0.0
    assert peak_load_transfer_ratio(run) < peak_load_transfer_ratio(passive)
    check_quoted("yaw_roll_bar.peak_roll_deg", np.degrees(np.abs(run["roll_angle"]).max()))
    check_quoted("yaw_roll_bar.peak_load_transfer_ratio", peak_load_transfer_ratio(run))


@pytest.mark.parametrize("model", ["roll_1d", "yaw_roll"])
def test_roll_feedback_design_is_stable(model):
    design = roll_feedback_design(SUV, model=model)
    assert np.all(design.closed_loop_poles.real < 0)
    assert design.riccati_residual() < 1e-10


def test_rollover_metrics_by_hand():
    time = np.linspace(0.0, 1.0, 11)
    run = SimResult.from_signals(time, {"load_transfer_ratio": np.linspace(-0.2, 0.7, 11),
                                        "lateral_acceleration": 6.0 * np.sin(3 * time)})
    assert peak_load_transfer_ratio(run) == pytest.approx(0.7)
    ssf = (SUV.track_front + SUV.track_rear) / 2 / (2 * SUV.cg_height)
    assert static_stability_factor(SUV) == pytest.approx(ssf)
    assert rollover_index(run, SUV) == pytest.approx(
        np.max(np.abs(6.0 * np.sin(3 * time))) / (ssf * GRAVITY))


def test_understeer_gradient_at_recovers_a_known_gradient():
    wheelbase, gradient, vx = 2.8, 0.004, 22.0  # K [rad/(m/s²)]
    ay = np.linspace(0.0, 7.0, 400)
    yaw_rate = ay / vx
    steer = wheelbase * yaw_rate / vx + gradient * ay + 1e-3 * (ay - 4.0) ** 3 / 50
    run = SimResult.from_signals(np.linspace(0, 8, 400), {
        "steer_front": steer, "yaw_rate": yaw_rate, "vx": np.full(400, vx),
        "lateral_acceleration": ay})
    # the local slope at 4 m/s²: K + d/da_y of the cubic term, zero at 4
    assert understeer_gradient_at(run, wheelbase=wheelbase) == pytest.approx(gradient, rel=1e-3)


def test_bad_bar_settings_are_named():
    with pytest.raises(ParameterError, match=r"front_share must lie in \[0, 1\]"):
        ActiveAntiRollBar(vehicle=SUV, front_share=1.2)
    with pytest.raises(ParameterError, match="front_share"):
        ActiveAntiRollBar(vehicle=SUV, front_share=-0.1)
    with pytest.raises(ParameterError, match="max_moment"):
        ActiveAntiRollBar(vehicle=SUV, max_moment=0.0)
    with pytest.raises(ChoiceError, match="Did you mean 'yaw_roll'"):
        roll_feedback_design(SUV, model="yawroll")
