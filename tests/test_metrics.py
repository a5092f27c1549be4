"""Metrics on synthetic traces whose answers are known by hand."""

from __future__ import annotations

import numpy as np
import pytest

from vdc.errors import MetricError, ParameterError
from vdc.maneuvers import sine_with_dwell_shape
from vdc.maneuvers.paths import double_lane_change_path
from vdc.metrics import (
    circle_understeer_gradient,
    cone_hits,
    dynamic_tire_load_ratio,
    handwheel_angle_at,
    ideal_stopping_distance,
    iso2631_wk_response,
    longest_lock,
    mean_fully_developed_deceleration,
    path_deviation,
    sine_with_dwell_metrics,
    slip_tracking_rms,
    step_response_metrics,
    stopping_distance,
    weighted_rms_acceleration,
    wheel_lift_time,
)
from vdc.simulation.results import SimResult

DT = 1e-3
ISO2631_WK_TABLE = {1.0: 0.482, 2.0: 0.531, 4.0: 0.967, 6.3: 1.054, 8.0: 1.036, 16.0: 0.768,
                    31.5: 0.405, 63.0: 0.186}
"""ISO 2631-1 Table 3, W_k at one-third-octave centre frequencies [Hz] → factor."""


def _synthetic_sine_with_dwell():
    """Steer: the FMVSS shape from t = 0.5 s. Yaw rate: chosen by hand, piecewise linear."""
    time = np.arange(0.0, 6.0, DT)
    steer = sine_with_dwell_shape(time, 100.0, start=0.5)
    # first lobe +0.3 rad/s, then the second lobe peaks at −0.5 rad/s at t = 1.8 s and decays
    # linearly to −0.1 at COS + 1.00 and −0.05 at COS + 1.75 (COS = 0.5 + 1/0.7 + 0.5).
    cos = 0.5 + 1 / 0.7 + 0.5
    knots_t = [0.0, 0.5, 0.9, 1.3, 1.8, cos + 1.0, cos + 1.75, 6.0]
    knots_r = [0.0, 0.0, 0.3, 0.0, -0.5, -0.1, -0.05, 0.0]
    yaw_rate = np.interp(time, knots_t, knots_r)
    speed, heading = 22.0, 0.0
    x = speed * time
    y = np.where(time > 0.5, 0.8 * (time - 0.5) ** 2, 0.0)  # 0.8 · 1.07² m at BOS + 1.07 s
    return time, steer, yaw_rate, x, y, cos, heading


def _swd_run(time, steer, yaw_rate, x, y, bos, cos) -> SimResult:
    return SimResult.from_signals(
        time, {"steer_front": steer, "yaw_rate": yaw_rate, "x_position": x, "y_position": y},
        info={"beginning_of_steer": bos, "completion_of_steer": cos})


def test_sine_with_dwell_ratios_and_displacement_by_hand():
    time, steer, yaw_rate, x, y, cos, _ = _synthetic_sine_with_dwell()
    bos = 0.5 + np.arcsin(5.0 / 100.0) / (2 * np.pi * 0.7)
    result = sine_with_dwell_metrics(_swd_run(time, steer, yaw_rate, x, y, bos, cos))
    assert result.peak_yaw_rate == pytest.approx(-0.5, abs=1e-3)
    assert result.ratio_at_1_00 == pytest.approx(0.1 / 0.5, abs=1e-3)
    assert result.ratio_at_1_75 == pytest.approx(0.05 / 0.5, abs=1e-3)
    expected = 0.8 * ((bos + 1.07 - 0.5) ** 2 - (bos - 0.5) ** 2)
    assert result.lateral_displacement == pytest.approx(expected, rel=1e-3)
    assert result.stable and result.responsive(limit=0.9 * expected)
    assert not result.responsive(limit=1.1 * expected)
    record = result.to_dict()
    assert record["ratio_at_1_00"] == result.ratio_at_1_00 and record["stable"] is True
    assert record["responsive"] is bool(expected >= 1.83)
    assert result.to_pandas()["ratio_at_1_75"] == result.ratio_at_1_75


def test_sine_with_dwell_refuses_what_it_cannot_judge():
    time, steer, yaw_rate, x, y, cos, _ = _synthetic_sine_with_dwell()
    signals = {"steer_front": steer, "yaw_rate": yaw_rate, "x_position": x, "y_position": y}
    with pytest.raises(MetricError, match="needs 'beginning_of_steer'"):
        sine_with_dwell_metrics(SimResult.from_signals(time, signals))
    short = time < cos + 1.5
    with pytest.raises(MetricError, match=r"before COS \+ 1.75 s"):
        sine_with_dwell_metrics(_swd_run(time[short], steer[short], yaw_rate[short], x[short],
                                         y[short], 0.55, cos))
    del signals["yaw_rate"]
    with pytest.raises(MetricError, match="needs the signal 'yaw_rate'"):
        sine_with_dwell_metrics(SimResult.from_signals(
            time, signals, info={"beginning_of_steer": 0.55, "completion_of_steer": cos}))


def test_sine_with_dwell_flags_a_spin():
    time, steer, yaw_rate, x, y, cos, _ = _synthetic_sine_with_dwell()
    spinning = np.where(time > 1.8, -0.5, yaw_rate)  # the yaw rate never comes back
    result = sine_with_dwell_metrics(_swd_run(time, steer, spinning, x, y, 0.55, cos))
    assert result.ratio_at_1_00 == pytest.approx(1.0) and not result.stable


def test_step_response_metrics_of_a_second_order_response():
    time = np.arange(0.0, 5.0, DT)
    steer = np.clip((time - 0.5) / 0.1, 0, 1)  # 50 % of the steer at t = 0.55 s
    zeta, omega = 0.5, 2 * np.pi * 1.5
    tau = np.maximum(time - 0.55, 0)
    damped = omega * np.sqrt(1 - zeta**2)
    response = 1 - np.exp(-zeta * omega * tau) * (np.cos(damped * tau) + zeta / np.sqrt(
        1 - zeta**2) * np.sin(damped * tau))
    run = SimResult.from_signals(time, {"steer_front": steer, "yaw_rate": 0.2 * response})
    result = step_response_metrics(run)
    assert result.steady_state == pytest.approx(0.2, rel=1e-3)
    assert result.overshoot == pytest.approx(np.exp(-np.pi * zeta / np.sqrt(1 - zeta**2)),
                                             rel=1e-2)
    assert result.peak_response_time == pytest.approx(np.pi / damped, abs=2 * DT)
    assert 0 < result.response_time < result.peak_response_time
    assert set(result.to_dict()) == {"steady_state", "response_time", "peak_response_time",
                                     "overshoot"}


def test_braking_metrics_for_a_constant_deceleration():
    deceleration, v0 = 8.0, 30.0
    time = np.arange(0.0, v0 / deceleration, DT)
    vx = v0 - deceleration * time
    run = SimResult.from_signals(time, {"vx": vx}, info={"brake_start": 0.0})
    assert stopping_distance(run) == pytest.approx(v0**2 / (2 * deceleration), rel=1e-3)
    assert mean_fully_developed_deceleration(run) == pytest.approx(deceleration, rel=1e-3)
    assert ideal_stopping_distance(100 / 3.6, 0.9) == pytest.approx(43.7, abs=0.05)
    with pytest.raises(ParameterError):
        ideal_stopping_distance(10.0, 0.0)


def test_a_stop_that_did_not_stop_has_no_stopping_distance():
    """A locked car on ice that still slides at 8 km/h when the run ends (the issue's case)."""
    time = np.arange(0.0, 12.0, DT)
    speed = np.maximum(100 / 3.6 - 0.3 * 9.80665 * np.maximum(time - 0.2, 0), 8 / 3.6)
    run = SimResult.from_signals(time, {"speed": speed, "vx": speed}, info={"brake_start": 0.2})
    with pytest.raises(MetricError, match="did not stop: 8.0 km/h at the end"):
        stopping_distance(run)
    sliding = SimResult.from_signals(time, {"speed": np.maximum(speed, 15 / 3.6)})
    with pytest.raises(MetricError, match="from 0.8 v0 to 0.1 v0"):
        mean_fully_developed_deceleration(sliding)  # never below 0.1 v0 = 10 km/h
    stopped = SimResult.from_signals(time, {"speed": np.maximum(
        100 / 3.6 - 9.0 * np.maximum(time - 0.2, 0), 0.0)}, info={"brake_start": 0.2})
    v0 = 100 / 3.6  # from the brake start: v0² / (2 · 9) [m]
    assert stopping_distance(stopped) == pytest.approx(v0**2 / (2 * 9.0), rel=1e-3)


def test_lock_detection_counts_only_above_the_speed_limit():
    time = np.arange(0.0, 1.0, DT)
    vx = np.where(time < 0.5, 20.0, 2.0)
    slip = np.where((time > 0.2) & (time < 0.3), -1.0, -0.1)
    slip[(time > 0.6) & (time < 0.9)] = -1.0  # locked, but below 15 km/h
    assert longest_lock(time, slip, vx) == pytest.approx(0.1, abs=2 * DT)
    assert slip_tracking_rms(np.full(10, 0.12), np.full(10, 0.1)) == pytest.approx(0.02)


def test_wk_weighting_matches_the_iso_table():
    for frequency, factor in ISO2631_WK_TABLE.items():
        assert iso2631_wk_response(frequency) == pytest.approx(factor, rel=0.01)


def test_weighted_rms_of_a_sine_is_its_rms_times_the_weighting():
    time = np.arange(0.0, 60.0, DT)
    signal = 2.0 * np.sin(2 * np.pi * 8.0 * time)
    expected = 2.0 / np.sqrt(2) * iso2631_wk_response(8.0)
    assert weighted_rms_acceleration(time, signal) == pytest.approx(expected, rel=0.01)
    with pytest.raises(ParameterError, match="uniformly"):
        weighted_rms_acceleration(np.array([0.0, 0.1, 0.3]), np.zeros(3))
    assert dynamic_tire_load_ratio(np.array([300.0, -300.0]), 3000.0) == pytest.approx(0.1)


def test_cone_hits_and_path_deviation():
    path = double_lane_change_path()
    on_path = path_deviation(path.x[::5], path.y[::5], path)
    assert on_path[0] < 1e-9
    assert path_deviation(path.x, path.y + 0.3, path)[0] == pytest.approx(0.3, abs=0.05)
    # a car driving straight on y = 0 hits the cones of the side lane gates? no: it passes
    # beside them; a car along y = 1.115 (the entry cone line) hits the left entry cones.
    x = np.linspace(-10.0, 120.0, 2000)
    assert cone_hits(x, np.zeros_like(x), np.zeros_like(x), path.cones) == 0
    assert cone_hits(x, np.full_like(x, 1.115), np.zeros_like(x), path.cones) >= 2


def test_handwheel_angle_at_point_three_g_and_wheel_lift():
    handwheel = np.linspace(0.0, 60.0, 601)
    ay = 0.1 * handwheel  # m/s² per degree
    assert handwheel_angle_at(ay, handwheel) == pytest.approx(0.3 * 9.80665 / 0.1, rel=1e-9)
    with pytest.raises(ParameterError, match="never reaches"):
        handwheel_angle_at(ay * 0.01, handwheel)
    time = np.arange(0.0, 1.0, DT)
    loads = np.full((time.size, 4), 3000.0)
    loads[(time > 0.4) & (time < 0.6), 1] = 0.0
    assert wheel_lift_time(time, loads) == pytest.approx(0.2, abs=2 * DT)


def test_step_and_circle_metrics_refuse_runs_they_cannot_judge():
    time = np.arange(0.0, 2.0, DT)
    straight = SimResult.from_signals(time, {
        "steer_front": np.zeros_like(time), "yaw_rate": np.zeros_like(time),
        "vx": np.full_like(time, 20.0), "lateral_acceleration": np.zeros_like(time)})
    with pytest.raises(MetricError, match="needs a step steer"):
        step_response_metrics(straight)
    with pytest.raises(MetricError, match="at least 10 samples .* after 5 s; the run has 0"):
        circle_understeer_gradient(straight, wheelbase=2.7, after=5.0)
    without_ay = SimResult.from_signals(time, {"steer_front": time, "yaw_rate": time,
                                               "vx": time})
    with pytest.raises(MetricError, match="needs the signal 'lateral_acceleration'"):
        circle_understeer_gradient(without_ay, wheelbase=2.7)
