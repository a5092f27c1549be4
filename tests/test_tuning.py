"""Tuning on closed-loop metrics: ABS thresholds over four road frictions, the ride trade-off
front against the passive and skyhook cars, resumable and reproducible searches, and every
bad input refused before a run."""

from __future__ import annotations

import numpy as np
import pytest

import vdc.scenarios.tuning as tuning
from vdc.cli import main
from vdc.errors import ConfigError, ParameterError
from vdc.scenarios.sweep import sweep
from vdc.scenarios.tuning import Bound, Tunable, pareto_front, tune, tuned_tables

FRICTIONS = ({"road.mu": 0.9}, {"road.mu": 0.6}, {"road.mu": 0.35}, {"road.mu": 0.2})
ABS_THRESHOLDS = (Tunable("controllers.abs.slip_release", 0.03, 0.15),
                  Tunable("controllers.abs.reapply_fraction", 0.3, 0.9))
RIDE_CASE = ({"maneuver.duration": 20.0},)
RIDE_OBJECTIVES = ("wk_weighted_rms_m_s2", "dynamic_tire_load_ratio")


@pytest.fixture(scope="module")
def abs_tuning(tmp_path_factory):
    cache = tmp_path_factory.mktemp("tune") / "cache.jsonl"
    result = tune("abs_dry", ABS_THRESHOLDS, "stopping_distance_m", cases=FRICTIONS,
                  generations=2, population=3, seed=1, workers=2, cache=cache)
    return result, cache


@pytest.mark.slow
def test_tuned_abs_thresholds_stop_shorter_over_four_frictions_without_locking(abs_tuning):
    result, _ = abs_tuning
    assert result.baseline["feasible"]  # the shipped thresholds pass on every friction
    assert result.feasible
    assert result.objective < result.baseline["objective"]
    for case in result.per_case:  # the scenario's requirement: no lock above 15 km/h
        assert case["longest_lock_s"] <= 0.05
        assert case["distance_over_ideal"] <= 1.15
    mean = np.mean([case["stopping_distance_m"] for case in result.per_case])
    assert result.objective == pytest.approx(mean, rel=1e-12)
    for tunable in ABS_THRESHOLDS:
        assert tunable.low <= result.best[tunable.path] <= tunable.high
    assert result.convergence[-1] == pytest.approx(result.objective)
    assert np.all(np.diff(result.convergence) <= 0)  # the best so far never gets worse


@pytest.mark.slow
def test_a_search_run_again_replays_its_cache(abs_tuning):
    result, cache = abs_tuning
    again = tune("abs_dry", ABS_THRESHOLDS, "stopping_distance_m", cases=FRICTIONS,
                 generations=2, population=3, seed=1, workers=2, cache=cache)
    assert again.runs == 0  # every candidate was in the cache: resumed, same seed, same path
    assert again.best == result.best and again.objective == result.objective


@pytest.mark.slow
def test_tuned_esc_weights_lower_the_largest_ratio_at_no_more_brake_effort():
    """The LQR ESC's R and its yaw-rate-error integral weight, tuned on the largest FMVSS 126
    ratio with the shipped design's brake effort as a bound: every amplitude still passes."""
    shipped = sweep("esc_lqr_sine_with_dwell", [{}]).table.iloc[0]
    result = tune("esc_lqr_sine_with_dwell",
                  [Tunable("controllers.esc.moment_weight", 3e-9, 3e-8, log=True),
                   Tunable("controllers.esc.state_weights.yaw_rate_error_integral", 10.0,
                           100.0, log=True)],
                  "max_ratio_at_1_00",
                  constraints=[Bound("brake_effort_bar_s",
                                     at_most=float(shipped["brake_effort_bar_s"]))],
                  generations=1, population=3, seed=2, workers=2)
    assert result.baseline["objective"] == pytest.approx(shipped["max_ratio_at_1_00"])
    assert result.feasible  # every amplitude of the series passes, effort within the bound
    tuned = result.per_case[0]
    assert tuned["max_ratio_at_1_00"] < 0.8 * shipped["max_ratio_at_1_00"]
    assert tuned["max_ratio_at_1_75"] <= 0.2 and tuned["min_lateral_displacement_m"] >= 1.83
    assert tuned["brake_effort_bar_s"] <= shipped["brake_effort_bar_s"]


def test_the_ride_front_is_monotone_and_beats_passive_and_skyhook():
    front = pareto_front("ride_quarter_car_h2",
                         [Tunable("controllers.h2.weights.tire_deflection", 1e3, 1e6, log=True)],
                         RIDE_OBJECTIVES, samples=12, cases=RIDE_CASE, seed=1)
    points = front.front[list(RIDE_OBJECTIVES)].to_numpy()
    assert len(points) >= 8
    assert np.all(np.diff(points[:, 0]) > 0) and np.all(np.diff(points[:, 1]) < 0)
    for name in ("ride_quarter_car_passive", "ride_quarter_car_skyhook"):
        other = sweep(name, list(RIDE_CASE)).table[list(RIDE_OBJECTIVES)].to_numpy()[0]
        assert np.any(np.all(points < other, axis=1)), name  # some front point beats it in both
    again = pareto_front("ride_quarter_car_h2",
                         [Tunable("controllers.h2.weights.tire_deflection", 1e3, 1e6, log=True)],
                         RIDE_OBJECTIVES, samples=12, cases=RIDE_CASE, seed=1)
    assert again.samples.equals(front.samples)  # seeded: the same samples, the same runs


def test_constraints_and_infeasible_candidates_are_scored_worse(monkeypatch):
    bound = Bound("longest_lock_s", at_most=0.05)
    assert bound.violation(0.04) == 0.0
    assert bound.violation(0.1) == pytest.approx(1.0)
    assert Bound("x", at_least=2.0).violation(1.0) == pytest.approx(0.5)
    evaluator = tuning._Evaluator("abs_dry", list(ABS_THRESHOLDS), "stopping_distance_m",
                                  "mean", False, [bound], [{}], 1, None, None, False)
    ok = {"status": "ok", "passed": True, "metrics": {"stopping_distance_m": 50.0,
                                                      "longest_lock_s": 0.0}}
    locked = {"status": "ok", "passed": True, "metrics": {"stopping_distance_m": 40.0,
                                                          "longest_lock_s": 0.2}}
    best, feasible, violation = evaluator.judge([ok])
    assert (best, feasible, violation) == (50.0, True, 0.0)
    _, feasible, violation = evaluator.judge([locked])
    assert not feasible and violation == pytest.approx(3.0)
    assert evaluator.score(40.0, False, 3.0) > evaluator.score(50.0, True, 0.0)


def test_bad_tuning_input_is_refused_before_any_run(monkeypatch):
    def no_run(*args, **kwargs):
        raise AssertionError("a run started")

    monkeypatch.setattr(tuning, "sweep", no_run)
    with pytest.raises(ConfigError, match="Did you mean 'slip_release'"):
        tune("abs_dry", [Tunable("controllers.abs.slip_relese", 0.03, 0.15)],
             "stopping_distance_m")
    with pytest.raises(ParameterError, match="low < high"):
        Tunable("controllers.abs.slip_release", 0.15, 0.03)
    with pytest.raises(ParameterError, match="log scale needs low > 0"):
        Tunable("controllers.abs.slip_release", 0.0, 0.1, log=True)
    with pytest.raises(ConfigError, match="Did you mean 'longest_lock_s'"):
        tune("abs_dry", ABS_THRESHOLDS, "stopping_distance_m",
             constraints=[Bound("longest_lock", at_most=0.05)])
    with pytest.raises(ConfigError, match="no metric 'stoping_distance_m'"):
        tune("abs_dry", ABS_THRESHOLDS, "stoping_distance_m")
    with pytest.raises(ConfigError, match="both tuned and set by a case"):
        tune("abs_dry", ABS_THRESHOLDS, "stopping_distance_m",
             cases=[{"controllers.abs.slip_release": 0.05}])
    with pytest.raises(ParameterError, match="at_least 2 exceeds at_most 1"):
        Bound("longest_lock_s", at_most=1.0, at_least=2.0)
    with pytest.raises(ConfigError, match="generations must be a whole number"):
        tune("abs_dry", ABS_THRESHOLDS, "stopping_distance_m", generations=0)


def test_tuned_tables_set_the_best_values():
    result = tuning.TuneResult({"controllers.abs.slip_release": 0.05}, 1.0, True, {}, [],
                               None, [], 0, "abs_dry", "stopping_distance_m", [{}])
    tables = tuned_tables("abs_dry", result)
    assert tables["controllers"]["abs"]["slip_release"] == 0.05
    assert tables["name"] == "abs_dry_tuned"


def test_the_tune_command_writes_a_scenario_file_and_figures(tmp_path, capsys):
    status = main(["tune", "ride_quarter_car_h2", "--param",
                   "controllers.h2.weights.tire_deflection=1e4:1e5:log", "--objective",
                   "wk_weighted_rms_m_s2", "--case", "maneuver.duration=5", "--generations",
                   "1", "--population", "2", "--out", str(tmp_path)])
    printed = capsys.readouterr().out
    assert status == 0 and "as shipped" in printed and "tuned" in printed
    written = tmp_path / "ride_quarter_car_h2_tuned.toml"
    assert "tire_deflection" in written.read_text()
    for name in ("tune_convergence.png", "tune_comparison.png"):
        assert (tmp_path / name).read_bytes().startswith(b"\x89PNG"), name
    history = (tmp_path / "tune_history.csv").read_text().splitlines()
    assert history[0].startswith("generation,")
    assert {line.split(",")[0] for line in history[1:]} == {"0", "1"}  # initial, 1 generation
    status = main(["tune", "ride_quarter_car_h2", "--param",
                   "controllers.h2.weights.tire_deflection=1e4:1e5:log", "--objective",
                   "wk_weighted_rms_m_s2", "--objective", "dynamic_tire_load_ratio", "--case",
                   "maneuver.duration=5", "--samples", "3", "--out", str(tmp_path)])
    assert status == 0 and (tmp_path / "tune_front.png").read_bytes().startswith(b"\x89PNG")
    assert main(["tune", "abs_dry", "--param", "controllers.abs.slip_release=0.1",
                 "--objective", "stopping_distance_m"]) == 2
