"""The scenario suite: every scenario runs and meets its requirements; the CLI reports it."""

from __future__ import annotations

import json

import pytest

from vdc.cli import main
from vdc.errors import ConfigError
from vdc.scenarios import (
    Check,
    compare_with_golden,
    get_scenario,
    run_suite,
    scenario_names,
    write_golden,
)


@pytest.fixture(scope="module")
def suite(tmp_path_factory):
    folder = tmp_path_factory.mktemp("suite")
    return folder, run_suite(out_dir=folder)


def test_the_suite_meets_every_requirement_and_writes_metrics(suite):
    tmp_path, results = suite
    assert set(results) == set(scenario_names())
    failing = {name: [c for c in r.checks if not c.passed] for name, r in results.items()
               if not r.passed}
    assert not failing
    summary = json.loads((tmp_path / "metrics.json").read_text())
    assert summary["abs_dry"]["checks"][0]["metric"] == "distance_over_ideal"
    assert summary["sine_with_dwell_no_esc"]["checks"] == []  # informational


def test_the_suite_metrics_have_not_moved_from_the_recording(suite):
    _, results = suite
    moved = compare_with_golden(results)
    assert not moved, "\n".join(f"{r.scenario}.{r.metric}: {r.recorded} -> {r.now}"
                                 for r in moved)


def test_a_changed_metric_is_reported(suite, tmp_path):
    _, results = suite
    path = write_golden(results, tmp_path / "golden.json")
    assert compare_with_golden(results, path) == []
    results["abs_dry"].metrics["distance_over_ideal"] *= 1.01
    try:
        moved = compare_with_golden(results, path)
    finally:
        results["abs_dry"].metrics["distance_over_ideal"] /= 1.01
    assert [(r.scenario, r.metric) for r in moved] == [("abs_dry", "distance_over_ideal")]


def test_checks_compare_both_ways():
    assert Check("a", 1.0, "<=", 1.0).passed and not Check("a", 1.1, "<=", 1.0).passed
    assert Check("b", 0.9, ">=", 0.8).passed and not Check("b", 0.7, ">=", 0.8).passed


def test_unknown_scenario_suggests_the_nearest():
    with pytest.raises(ConfigError, match="Did you mean 'abs_dry'"):
        get_scenario("abs_dri")


def test_cli_run_writes_figures_and_lists(tmp_path, capsys):
    assert main(["run", "step_steer", "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out
    assert "yaw_rate_response_time_s" in printed
    assert (tmp_path / "step_steer_run.png").stat().st_size > 10_000
    assert main(["run", "step_ster", "--out", str(tmp_path)]) == 2
    assert "Did you mean 'step_steer'" in capsys.readouterr().err
    assert main(["scenarios"]) == 0
    assert "abs_split_mu" in capsys.readouterr().out


def test_cli_regress_passes_on_the_recorded_metrics(capsys):
    assert main(["regress"]) == 0
    assert "0 metrics moved" in capsys.readouterr().out
