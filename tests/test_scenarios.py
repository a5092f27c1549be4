"""The scenario suite: `vdc regress` on the committed baseline passes and meets every
requirement; scenario files run the built-in numbers to 1e-12; a changed controller
or a doctored baseline fails by name; round-off-sized changes stay within the tolerances."""

from __future__ import annotations

import base64
import copy
import json
import math
from html.parser import HTMLParser
from pathlib import Path

import pytest

from vdc.cli import main
from vdc.params.toml_io import toml_text
from vdc.scenarios import BASELINE_FILE, collect, compare, run_suite, scenario_names
from vdc.scenarios.builtin_suite import BUILTIN_TABLES

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "scenarios"
SAME_RUN = 1e-12
"""Relative agreement of a scenario run from its file with the built-in run (same numbers)."""
ROUND_OFF = 1e-9
"""Relative change of the vehicle mass that stands for another machine's round-off: it moves
the MPC-ESC ratio at 1.75 s from 8.58e-4 to 7.39e-4, exactly the two machines' values."""
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


@pytest.fixture(scope="module")
def regress_run(tmp_path_factory):
    """`vdc regress` of the built-in suite against the committed baseline, with a report."""
    folder = tmp_path_factory.mktemp("regress")
    status = main(["regress", "--out", str(folder), "--report", str(folder)])
    return status, folder


def test_regress_on_the_committed_baseline_passes_every_requirement(regress_run, capsys):
    status, folder = regress_run
    assert status == 0
    recorded = json.loads((folder / "metrics.json").read_text(encoding="utf-8"))
    assert set(recorded["scenarios"]) == set(scenario_names())
    assert all(entry["passed"] for entry in recorded["scenarios"].values())
    failing = [c for e in recorded["scenarios"].values() for c in e["checks"] if not c["passed"]]
    assert not failing


FROM_FILES = ("step_steer", "ride_class_c", "esc_lqr_sine_with_dwell_mf61")
"""Scenario files run here, one per plant and tyre kind; every other file parses to the spec of
its built-in table (test_scenario_files.py), so it runs the same numbers."""


def test_scenario_files_give_the_builtin_metrics(regress_run):
    _, folder = regress_run
    builtin = json.loads((folder / "metrics.json").read_text(encoding="utf-8"))["scenarios"]
    from_files = run_suite(collect([EXAMPLES / f"{name}.toml" for name in FROM_FILES]))
    assert set(from_files) == set(FROM_FILES)
    for name, result in from_files.items():
        for metric, value in result.metrics.items():
            expected = builtin[name]["metrics"][metric]["value"]
            assert math.isclose(value.value, expected, rel_tol=SAME_RUN, abs_tol=0), (
                name, metric)


MANEUVERS_WITH_A_STANDARD_FIGURE = {
    "pedal_braking", "straight_braking", "split_mu_braking", "sine_with_dwell",
    "fmvss126_series", "double_lane_change", "slalom", "obstacle_avoidance", "road_ride"}
"""The manoeuvres of the braking, sine-with-dwell, path and ride families (vdc.plots)."""


class _ReportParser(HTMLParser):
    def __init__(self):
        super().__init__()
        self.images, self.rows, self.links = [], 0, []

    def handle_starttag(self, tag, attrs):
        attributes = dict(attrs)
        if tag == "img":
            self.images.append(attributes.get("src", ""))
        if tag == "tr":
            self.rows += 1
        for key in ("href", "src"):
            if key in attributes and tag != "img":
                self.links.append(attributes[key])


def test_the_report_is_self_contained_with_the_table_and_every_figure(regress_run):
    _, folder = regress_run
    text = (folder / "report.html").read_text(encoding="utf-8")
    parser = _ReportParser()
    parser.feed(text)
    metrics = sum(len(t["metrics"]) for t in BUILTIN_TABLES.values())
    assert parser.rows == metrics + 1  # the header and one row per metric
    assert not parser.links  # no style sheet, script or page outside the file
    series = sum(t["maneuver"]["name"] == "fmvss126_series" for t in BUILTIN_TABLES.values())
    standard = sum(t["maneuver"]["name"] in MANEUVERS_WITH_A_STANDARD_FIGURE
                   for t in BUILTIN_TABLES.values())
    assert len(parser.images) == len(BUILTIN_TABLES) + series + standard
    for source in parser.images:
        prefix = "data:image/png;base64,"
        assert source.startswith(prefix)
        assert base64.b64decode(source[len(prefix):], validate=True).startswith(PNG_SIGNATURE)
    count = len(BUILTIN_TABLES)
    assert f"{count} of {count} scenarios meet their requirements; 0 differences" in text


def _file_with(tmp_path: Path, name: str, change) -> Path:
    table = copy.deepcopy(BUILTIN_TABLES[name])
    change(table)
    path = tmp_path / f"{name}.toml"
    path.write_text(toml_text(table), encoding="utf-8")
    return path


def test_halving_an_abs_gain_makes_regress_fail_naming_scenario_and_metric(tmp_path, capsys):
    def halve(table):
        table["controllers"]["abs"]["reapply_fraction"] = 0.3  # the default 0.6, halved

    changed = _file_with(tmp_path, "abs_dry", halve)
    out = str(tmp_path / "out")
    assert main(["regress", str(changed), "--only", "abs_dry", "--out", out]) == 1
    moved = [line for line in capsys.readouterr().out.splitlines() if "MOVED" in line]
    assert moved and all(line.startswith("abs_dry ") for line in moved)
    assert any(" stopping_distance_m " in line for line in moved)
    unchanged = _file_with(tmp_path, "abs_dry", lambda table: None)
    assert main(["regress", str(unchanged), "--only", "abs_dry", "--out", out]) == 0


@pytest.mark.parametrize("upper, verdict", [(4.0, "pass"), (3.5, "FAIL")])
def test_a_metric_with_both_bounds_shows_and_judges_both(tmp_path, capsys, upper, verdict):
    def bound(table):
        table["metrics"]["steady_lateral_acceleration"].update(at_least=3.0, at_most=upper)

    path = _file_with(tmp_path, "step_steer", bound)  # 3.81 m/s²
    out = tmp_path / "out"
    status = main(["suite", str(path), "--out", str(out), "--report", str(out)])
    assert status == (0 if verdict == "pass" else 1)
    row = next(line for line in capsys.readouterr().out.splitlines()
               if " steady_lateral_acceleration " in line)
    assert f">= 3, <= {upper:g}" in row and row.rstrip().endswith(verdict)
    page = (out / "report.html").read_text(encoding="utf-8")
    assert f"&gt;= 3, &lt;= {upper:g}" in page


def test_a_doctored_baseline_fails_naming_each_of_five_defects(tmp_path, capsys):
    data = json.loads(BASELINE_FILE.read_text(encoding="utf-8"))
    entry = data["scenarios"]["step_steer"]
    entry["metrics"]["yaw_rate_overshoot"]["value"] = float("nan")
    entry["metrics"]["steady_lateral_acceleration"]["value"] = float("inf")
    del entry["metrics"]["yaw_rate_response_time_s"]
    entry["passed"] = False
    data["scenarios"] = {"step_steer": entry, "ghost_scenario": entry}
    doctored = tmp_path / "baseline.json"
    doctored.write_text(json.dumps(data), encoding="utf-8")
    status = main(["regress", "step_steer", "--baseline", str(doctored), "--out",
                   str(tmp_path / "out")])
    printed = capsys.readouterr().out
    assert status == 1
    rows = {tuple(line.split()[:2]): line for line in printed.splitlines()}
    assert "NOT FINITE" in rows[("step_steer", "yaw_rate_overshoot")]
    assert "NOT FINITE" in rows[("step_steer", "steady_lateral_acceleration")]
    assert "NEW" in rows[("step_steer", "yaw_rate_response_time_s")]
    assert "VERDICT CHANGED" in rows[("step_steer", "passed")]
    assert "MISSING" in rows[("ghost_scenario", "(scenario)")]


ROUND_OFF_SCENARIOS = ("abs_dry", "abs_split_mu", "tcs_split_mu_launch",
                       "esc_mpc_sine_with_dwell")
"""The scenarios whose controllers switch (ABS cycles, TCS, ESC entry and exit), where
round-off is amplified most."""


@pytest.mark.slow
def test_a_round_off_sized_change_stays_within_every_tolerance(tmp_path):
    """Another machine's floating point, played by a 1e-9 relative change of the mass."""
    for name in ROUND_OFF_SCENARIOS:
        def perturb(table):
            table["vehicle"] = {**table["vehicle"], "mass": 1500.0 * (1 + ROUND_OFF)}

        _file_with(tmp_path, name, perturb)
    results = run_suite(collect([tmp_path]))
    comparison = compare(results, BASELINE_FILE, only=ROUND_OFF_SCENARIOS)
    assert comparison.passed, comparison.table(only_failures=True)
