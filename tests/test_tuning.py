"""Tuning on closed-loop metrics: ABS thresholds over four road frictions, the ride trade-off
front against the passive and skyhook cars, resumable and reproducible searches, and every
bad input refused before a run."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest
from quoted_numbers import check_quoted

import vdc.scenarios.tuning as tuning
from vdc.cli import main
from vdc.errors import ConfigError, ParameterError
from vdc.scenarios.sweep import sweep
from vdc.scenarios.table_files import read_table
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
    check_quoted("abs_tuning.shipped_mean_distance", result.baseline["objective"])
    check_quoted("abs_tuning.tuned_mean_distance", result.objective)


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
    check_quoted("esc_tuning.shipped_max_ratio", shipped["max_ratio_at_1_00"])
    check_quoted("esc_tuning.tuned_max_ratio", tuned["max_ratio_at_1_00"])
    check_quoted("esc_tuning.shipped_brake_effort", shipped["brake_effort_bar_s"])
    check_quoted("esc_tuning.tuned_brake_effort", tuned["brake_effort_bar_s"])
    check_quoted("esc_tuning.tuned_moment_weight", result.best["controllers.esc.moment_weight"])
    check_quoted("esc_tuning.tuned_integral_weight",
                 result.best["controllers.esc.state_weights.yaw_rate_error_integral"])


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
    assert "no candidate beats" not in printed  # a lower comfort weight does beat it
    assert "tire_deflection" in written.read_text()
    for name in ("tune_convergence.png", "tune_comparison.png"):
        assert (tmp_path / name).read_bytes().startswith(b"\x89PNG"), name
    history = (tmp_path / "tune_history.csv").read_text().splitlines()
    assert history[0].startswith("generation,")
    # a units row under the names: the objective (W_k RMS) is an acceleration
    units = read_table(tmp_path / "tune_history.csv").attrs["units"]
    assert units["objective"] == "m/s²" and units["generation"] == "-"
    # the scenario as shipped (-1), the initial population (0) and one generation
    assert {line.split(",")[0] for line in history[2:]} == {"-1", "0", "1"}
    status = main(["tune", "ride_quarter_car_h2", "--param",
                   "controllers.h2.weights.tire_deflection=1e4:1e5:log", "--objective",
                   "wk_weighted_rms_m_s2", "--objective", "dynamic_tire_load_ratio", "--case",
                   "maneuver.duration=5", "--samples", "3", "--out", str(tmp_path)])
    assert status == 0 and (tmp_path / "tune_front.png").read_bytes().startswith(b"\x89PNG")
    assert main(["tune", "abs_dry", "--param", "controllers.abs.slip_release=0.1",
                 "--objective", "stopping_distance_m"]) == 2


def _judge_one(evaluator, record):
    return evaluator.judged([record])


def test_the_penalty_grows_with_the_requirement_violation_and_names_it():
    """Deb's rule graded: a run 10 % over its requirement scores less than one 50 % over, and
    the history says which requirement failed."""
    requirement = Bound("distance_over_ideal", at_most=1.15)
    evaluator = tuning._Evaluator("abs_dry", list(ABS_THRESHOLDS), "stopping_distance_m",
                                  "mean", False, [], [{}], 1, None, None, False,
                                  requirement_bounds=[requirement])

    def failing(ratio):
        return {"status": "ok", "passed": False,
                "metrics": {"stopping_distance_m": 60.0, "distance_over_ideal": ratio}}

    _, feasible, near, failed = evaluator.judged([failing(1.15 * 1.1)])
    _, _, far, _ = evaluator.judged([failing(1.15 * 1.5)])
    assert not feasible and near == pytest.approx(0.1) and far == pytest.approx(0.5)
    assert failed == ["distance_over_ideal (case 0)"]
    assert evaluator.score(60.0, False, near) < evaluator.score(60.0, False, far)
    _, _, violation, failed = evaluator.judged([{"status": "error", "error": "x"}])
    assert violation == 1.0 and failed == ["raised (case 0)"]
    nan = {"status": "ok", "passed": False,
           "metrics": {"stopping_distance_m": 60.0, "distance_over_ideal": float("nan")}}
    assert evaluator.judged([nan])[2] == 1.0
    # a verdict no bound describes counts on its own case, whatever another case broke
    verdict_only = {"status": "ok", "passed": False,
                    "metrics": {"stopping_distance_m": 60.0, "distance_over_ideal": 1.0}}
    _, _, violation, failed = evaluator.judged([failing(1.15 * 1.1), verdict_only])
    assert violation == pytest.approx(1.1) and failed == ["distance_over_ideal (case 0)",
                                                          "passed (case 1)"]


@pytest.mark.slow
def test_the_cache_of_one_scenario_is_not_replayed_for_a_changed_one(tmp_path):
    """The same cache with the car made 1000 kg heavier makes new runs (it replayed the
    lighter car's before, "0 runs"), and the shipped setting is among the candidates."""
    from vdc.scenarios import scenario_tables

    cache = tmp_path / "cache.jsonl"
    search = {"generations": 1, "population": 2, "seed": 3, "cache": cache}
    parameter = [Tunable("controllers.abs.slip_release", 0.04, 0.08)]
    light = tune("abs_dry", parameter, "stopping_distance_m", **search)
    tables = scenario_tables("abs_dry").tables
    heavy_tables = {**tables, "vehicle": {**tables["vehicle"], "mass": 2500.0},
                    # the heavier car on the same tyres: their stiffness at its loads
                    "plant": {**tables["plant"], "cornering_stiffness": "tires"}}
    heavy = tune(heavy_tables, parameter, "stopping_distance_m", **search)
    assert light.runs > 0 and heavy.runs == light.runs  # nothing replayed across the cars
    assert heavy.baseline["objective"] > light.baseline["objective"]
    again = tune(heavy_tables, parameter, "stopping_distance_m", **search)
    assert again.runs == 0 and again.best == heavy.best  # its own runs replay
    shipped = heavy.history[heavy.history["generation"] == tuning.SHIPPED_GENERATION]
    assert len(shipped) == 1 and np.isnan(shipped["controllers.abs.slip_release"].iloc[0])
    assert shipped["objective"].iloc[0] == heavy.baseline["objective"]


@pytest.mark.slow
def test_a_tune_that_cannot_beat_the_shipped_setting_says_so_and_writes_no_tuned_file(
        tmp_path, capsys):
    """Release slips of 0.012-0.02 release the brakes far too early: every candidate stops
    longer than the shipped 0.06 (76 m against 52 m), beyond its 1.15 x ideal."""
    (tmp_path / "abs_dry_tuned.toml").write_text("# an older search's result\n")
    status = main(["tune", "abs_dry", "--param", "controllers.abs.slip_release=0.012:0.02",
                   "--objective", "stopping_distance_m", "--generations", "1",
                   "--population", "2", "--out", str(tmp_path)])
    printed = capsys.readouterr().out
    assert status == 0
    assert "no candidate beats the scenario as shipped: no tuned file written" in printed
    assert not (tmp_path / "abs_dry_tuned.toml").exists()
    # the search's own best so far: none of its candidates is feasible (the shipped one is
    # drawn as its own line, not as the search's)

    history = read_table(tmp_path / "tune_history.csv")
    assert not history[history["generation"] >= 0]["feasible"].any()
    again = tune("abs_dry", [Tunable("controllers.abs.slip_release", 0.012, 0.02)],
                 "stopping_distance_m", generations=1, population=2,
                 cache=tmp_path / "tune_cache.jsonl")
    assert again.runs == 0 and not again.improved and np.isnan(again.convergence).all()


def test_a_tune_whose_every_run_raised_exits_1(tmp_path, capsys):
    """A case with an ABS sample time that is no whole number of plant steps: every run
    raises (a ConfigError inside the run, kept as the sweep row's error)."""
    status = main(["tune", "abs_dry", "--param", "controllers.abs.slip_release=0.05:0.07",
                   "--objective", "stopping_distance_m", "--case",
                   "controllers.abs.dt=0.0013", "--generations", "1", "--population", "2",
                   "--out", str(tmp_path)])
    error = capsys.readouterr().err
    assert status == 1
    assert "run failed: every run of the tune of 'abs_dry' raised" in error
    assert "dt = 0.0013 s must be a whole multiple" in error
    assert len(error.strip().splitlines()) == 1
    assert not (tmp_path / "abs_dry_tuned.toml").exists()


@pytest.mark.parametrize(("arguments", "message"), [
    (["--param", "controllers.abs.slip_release=0.15:0.03"], r"bounds must be finite with low < "
                                                            r"high; got \(0\.15, 0\.03\)"),
    (["--param", "controllers.abs.slip_release=nan:0.1"], r"bounds must be finite"),
    (["--param", "controllers.abs.slip_release=0.03:0.1", "--generations", "0"],
     r"generations must be a whole number >= 1; got 0"),
])
def test_bad_tune_arguments_exit_2_on_one_line(tmp_path, capsys, monkeypatch, arguments,
                                               message):
    monkeypatch.setattr(tuning, "sweep", lambda *a, **k: pytest.fail("a run started"))
    status = main(["tune", "abs_dry", *arguments, "--objective", "stopping_distance_m",
                   "--out", str(tmp_path)])
    error = capsys.readouterr().err
    assert status == 2 and len(error.strip().splitlines()) == 1, error
    assert re.search(message, error), error


def test_a_cache_line_cut_by_an_interruption_is_dropped_and_any_other_bad_line_refused(
        tmp_path):
    good = json.dumps({"key": "k", "record": {"status": "ok"}})
    cache = tmp_path / "cache.jsonl"
    cache.write_text(good + "\n" + good[:17], encoding="utf-8")  # the last line cut
    evaluator = tuning._Evaluator("abs_dry", list(ABS_THRESHOLDS), "stopping_distance_m",
                                  "mean", False, [], [{}], 1, None, cache, False)
    assert evaluator.records == {"k": {"status": "ok"}}
    assert cache.read_text(encoding="utf-8") == good + "\n"  # rewritten without it
    cache.write_text("not json\n" + good + "\n", encoding="utf-8")
    with pytest.raises(ConfigError, match=r"cache.jsonl: line 1 is no cache record"):
        tuning._Evaluator("abs_dry", list(ABS_THRESHOLDS), "stopping_distance_m", "mean",
                          False, [], [{}], 1, None, cache, False)


def test_ctrl_c_in_a_batch_caches_the_runs_that_finished(tmp_path, monkeypatch):
    """A search interrupted in the middle of a generation resumes with its finished runs."""
    import pandas as pd

    from vdc.errors import RunInterrupted
    from vdc.scenarios.sweep import SweepResult

    def interrupted_after_one(scenario, samples, **options):
        row = {**samples[0], "stopping_distance_m": 50.0, "passed": True, "status": "ok",
               "error": ""}
        raise RunInterrupted("interrupted", SweepResult(
            "abs_dry", tuple(samples[0]), ("stopping_distance_m",), {"stopping_distance_m": "m"},
            pd.DataFrame([row])))

    monkeypatch.setattr(tuning, "sweep", interrupted_after_one)
    cache = tmp_path / "cache.jsonl"
    evaluator = tuning._Evaluator("abs_dry", list(ABS_THRESHOLDS), "stopping_distance_m",
                                  "mean", False, [], [{}], 1, None, cache, False)
    first, second = ({"controllers.abs.slip_release": 0.05},
                     {"controllers.abs.slip_release": 0.07})
    with pytest.raises(KeyboardInterrupt):
        evaluator.run([first, second])
    resumed = tuning._Evaluator("abs_dry", list(ABS_THRESHOLDS), "stopping_distance_m",
                                "mean", False, [], [{}], 1, None, cache, False)
    assert list(resumed.records) == [resumed._key(first, {})]
