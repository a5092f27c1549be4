"""JUnit XML reports of the suite (``vdc suite/regress --junit``) and the pytest helper that
makes each scenario its own test case: read back with a JUnit parser (junitparser)."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import junitparser
import pytest

from vdc.cli import main
from vdc.scenarios import Check, Comparison, Metric, ScenarioResult
from vdc.scenarios.baseline import Row
from vdc.scenarios.junit import junit_xml

MY_SUITE = Path(__file__).resolve().parents[1] / "examples" / "my_suite"


def _cases(path: Path) -> dict[str, junitparser.TestCase]:
    xml = junitparser.JUnitXml.fromfile(str(path))
    return {case.name: case for suite in xml for case in suite}


def _failures(case) -> list:
    return [item for item in case.result if isinstance(item, junitparser.Failure)]


def test_a_failing_requirement_is_a_failure_of_its_scenario_with_value_and_limit(tmp_path):
    """The user's wet-road ABS scenario with a requirement no ABS can meet: a stopping
    distance at most the ideal v²/(2 μ g)."""
    strict = tmp_path / "suite"
    strict.mkdir()
    text = (MY_SUITE / "abs_wet_road.toml").read_text()
    assert "at_most = 1.15" in text
    (strict / "abs_wet_road.toml").write_text(text.replace("at_most = 1.15", "at_most = 1.0"))
    (strict / "side_slip_lqr.toml").write_text((MY_SUITE / "side_slip_lqr.toml").read_text())
    report = tmp_path / "ci" / "junit.xml"
    status = main(["suite", str(strict), "--out", str(tmp_path / "out"), "--junit", str(report)])
    assert status == 1
    cases = _cases(report)
    assert sorted(cases) == ["abs_wet_road", "side_slip_lqr"]
    assert _failures(cases["side_slip_lqr"]) == []
    (failure,) = _failures(cases["abs_wet_road"])
    assert failure.type == "requirement"
    assert failure.message.startswith("distance_over_ideal = 1.")
    assert failure.message.endswith("required <= 1")
    assert all(case.classname == "vdc.scenarios" and case.time > 0 for case in cases.values())
    xml = junitparser.JUnitXml.fromfile(str(report))
    assert (xml.tests, xml.failures) == (2, 1)


def _result(value: float, limit: float, reason: str = "") -> ScenarioResult:
    return ScenarioResult("stop", {"distance": Metric(value, "m", reason=reason)},
                          [Check("distance", value, "<=", limit)])


def test_a_moved_metric_and_a_missing_scenario_fail_with_baseline_and_tolerance(tmp_path):
    comparison = Comparison((
        Row("stop", "distance", 40.0, 42.5, "±1 %", "moved", "m"),
        Row("gone", "(scenario)", None, None, "", "missing"),
    ), "mine/baseline.json")
    path = tmp_path / "r.xml"
    path.write_text(junit_xml({"stop": _result(42.5, 45.0)}, comparison, {"stop": 1.5}))
    cases = _cases(path)
    (moved,) = _failures(cases["stop"])
    assert moved.type == "regression"
    assert moved.message == ("distance moved: baseline 40 m, now 42.5 m, change 2.5, "
                             "tolerance ±1 % (baseline mine/baseline.json)")
    (missing,) = _failures(cases["gone"])
    assert "missing" in missing.message and "not run" in missing.message
    assert cases["stop"].time == pytest.approx(1.5)


def test_an_unjudged_metric_fails_once_with_its_reason(tmp_path):
    path = tmp_path / "r.xml"
    path.write_text(junit_xml({"stop": _result(float("nan"), 45.0, "the car did not stop")}))
    (failure,) = _failures(_cases(path)["stop"])
    assert failure.type == "unjudged"
    assert failure.message == "distance: could not judge the run: the car did not stop"


def test_pytest_makes_each_scenario_of_the_users_folder_its_own_case(tmp_path):
    report = tmp_path / "pytest.xml"
    done = subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider",
                           str(MY_SUITE), f"--junitxml={report}"], capture_output=True,
                          text=True, timeout=600, check=False)
    assert done.returncode == 0, done.stdout[-2000:]
    names = sorted(_cases(report))
    assert names == [f"test_scenario_meets_its_requirements_and_has_not_moved[{n}]"
                     for n in ("abs_wet_road", "side_slip_lqr")]
