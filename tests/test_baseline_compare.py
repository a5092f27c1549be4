"""The regression comparison cannot be fooled: NaN, inf, a metric or scenario on one side
only and a flipped verdict each fail; tolerances are the metric's own; writes are atomic."""

from __future__ import annotations

import json
import math

import pytest

from vdc.errors import ConfigError
from vdc.scenarios import Check, Metric, ScenarioResult, Tolerance, compare, write_baseline
from vdc.scenarios.baseline import read_baseline, write_atomically

RELATIVE = Tolerance(relative=1e-3)
NEAR_ZERO = Tolerance(absolute=5e-3)


def _results(**changes) -> dict[str, ScenarioResult]:
    metrics = {"distance_m": Metric(50.0, "m", RELATIVE),
               "ratio": Metric(0.001, "-", NEAR_ZERO),
               "count": Metric(0.0, "-", Tolerance())}
    metrics.update(changes)
    checks = [Check("distance_m", metrics["distance_m"].value, "<=", 60.0)]
    return {"braking": ScenarioResult("braking", metrics, checks)}


@pytest.fixture
def baseline(tmp_path):
    return write_baseline(_results(), tmp_path / "baseline.json")


def _statuses(comparison) -> dict[tuple[str, str], str]:
    return {(r.scenario, r.metric): r.status for r in comparison.rows if r.failed}


def test_the_same_results_pass(baseline):
    comparison = compare(_results(), baseline)
    assert comparison.passed and not comparison.failures


@pytest.mark.parametrize(("metric", "now", "passes"), [
    ("distance_m", 50.0 * (1 + 0.9e-3), True), ("distance_m", 50.0 * (1 + 1.1e-3), False),
    ("ratio", 0.001 + 4.9e-3, True), ("ratio", 0.001 + 5.1e-3, False),
    ("count", 1.0, False),
])
def test_each_metric_uses_its_own_tolerance(baseline, metric, now, passes):
    old = _results()["braking"].metrics[metric]
    comparison = compare(_results(**{metric: Metric(now, old.unit, old.tolerance)}), baseline)
    assert comparison.passed is passes


@pytest.mark.parametrize("bad", [math.nan, math.inf, -math.inf])
def test_a_non_finite_value_now_fails(baseline, bad):
    comparison = compare(_results(ratio=Metric(bad, "-", NEAR_ZERO)), baseline)
    assert _statuses(comparison) == {("braking", "ratio"): "not finite"}


def test_nan_and_inf_in_the_baseline_fail_even_when_equal(tmp_path):
    path = write_baseline(_results(ratio=Metric(math.nan, "-", NEAR_ZERO),
                                   count=Metric(math.inf, "-", Tolerance())),
                          tmp_path / "b.json")
    comparison = compare(_results(ratio=Metric(math.nan, "-", NEAR_ZERO),
                                  count=Metric(math.inf, "-", Tolerance())), path)
    assert _statuses(comparison) == {("braking", "ratio"): "not finite",
                                     ("braking", "count"): "not finite"}


def test_a_metric_or_scenario_on_one_side_only_fails(baseline):
    results = _results(new_metric=Metric(1.0, "-", NEAR_ZERO))
    del results["braking"].metrics["count"]
    results["extra"] = ScenarioResult("extra", {"x": Metric(1.0)})
    assert _statuses(compare(results, baseline)) == {
        ("braking", "new_metric"): "new", ("braking", "count"): "missing",
        ("extra", "(scenario)"): "new"}
    assert _statuses(compare({}, baseline)) == {("braking", "(scenario)"): "missing"}


def test_only_leaves_out_the_scenarios_not_asked_for(baseline):
    assert compare({}, baseline, only=["other"]).passed


def test_a_flipped_verdict_fails_though_every_value_is_within_tolerance(tmp_path):
    results = _results()
    results["braking"].checks = [Check("distance_m", 50.0, ">=", 60.0)]  # now fails
    comparison = compare(results, write_baseline(_results(), tmp_path / "b.json"))
    assert _statuses(comparison) == {("braking", "passed"): "verdict changed"}


def test_the_table_names_scenario_metric_baseline_now_change_tolerance(baseline):
    table = compare(_results(distance_m=Metric(51.0, "m", RELATIVE)), baseline).table()
    header, *rows = table.splitlines()
    assert header.split() == ["scenario", "metric", "baseline", "now", "change", "tolerance",
                              "status"]
    moved = next(r for r in rows if "distance_m" in r)
    assert moved.split()[:5] == ["braking", "distance_m", "50", "51", "1"]
    assert "MOVED" in moved and "±0.1 %" in moved


def test_the_baseline_file_is_checked(tmp_path):
    path = tmp_path / "b.json"
    path.write_text(json.dumps({"abs": {"x": 1.0}}), encoding="utf-8")
    with pytest.raises(ConfigError, match="expected a baseline of format 'vdc-baseline/1'"):
        read_baseline(path)
    path.write_text(json.dumps({"format": "vdc-baseline/1", "scenarios": {
        "abs": {"metrics": {"x": 1.0}}}}), encoding="utf-8")
    with pytest.raises(ConfigError, match="scenario 'abs' is malformed"):
        read_baseline(path)


def test_tolerances_are_checked():
    with pytest.raises(ConfigError, match="absolute must be a finite number >= 0"):
        Tolerance(absolute=-1.0)
    with pytest.raises(ConfigError, match="relation of the requirement on 'x' must be one of"):
        Check("x", 1.0, "<", 2.0)
    assert not Check("x", math.nan, "<=", 1.0).passed
    assert not Check("x", math.nan, ">=", 1.0).passed


def test_an_interrupted_write_leaves_the_old_file(tmp_path, monkeypatch):
    target = tmp_path / "metrics.json"
    target.write_text("old", encoding="utf-8")

    def interrupted(*args):
        raise KeyboardInterrupt

    monkeypatch.setattr("os.replace", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_atomically(target, "new")
    assert target.read_text(encoding="utf-8") == "old"
    assert [p.name for p in tmp_path.iterdir()] == ["metrics.json"]


def test_ctrl_c_during_a_suite_leaves_no_metrics_that_look_current(tmp_path, monkeypatch,
                                                                   capsys):
    from vdc.cli import main

    (tmp_path / "metrics.json").write_text("{}", encoding="utf-8")

    def interrupted(*args, **kwargs):
        raise KeyboardInterrupt

    monkeypatch.setattr("vdc.scenarios.run_suite", interrupted)
    assert main(["suite", "--only", "step_steer", "--out", str(tmp_path)]) == 130
    assert not (tmp_path / "metrics.json").exists()
    assert "interrupted; no metrics written" in capsys.readouterr().err


@pytest.mark.parametrize(("field", "value", "message"), [
    ("passed", "false", r"passed must be true or false; found 'false'"),
    ("passed", 0, r"passed must be true or false; found 0"),
    ("value", True, r"a metric value must be a number; found True"),
    ("value", "50.0", r"a metric value must be a number; found '50.0'"),
])
def test_a_verdict_or_value_of_the_wrong_type_is_refused_not_read_loosely(baseline, field,
                                                                          value, message):
    """``"passed": "false"`` is a true string in Python and ``true`` a 1.0: read loosely, a
    changed verdict or a doctored value would pass the comparison."""
    data = json.loads(baseline.read_text(encoding="utf-8"))
    entry = data["scenarios"]["braking"]
    if field == "passed":
        entry["passed"] = value
    else:
        entry["metrics"]["distance_m"]["value"] = value
    baseline.write_text(json.dumps(data), encoding="utf-8")
    with pytest.raises(ConfigError, match=rf"scenario 'braking'.*{message}"):
        compare(_results(), baseline)
