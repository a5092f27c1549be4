"""The suite's verdicts as a JUnit XML report, the format CI servers show (GitLab, GitHub
Actions, Jenkins): one test case per scenario, one failure per requirement that does not hold,
per metric that could not judge its run and (``vdc regress``) per metric that moved from the
baseline, each with the measured value, the limit and the tolerance in its message.

Written with the standard library (``xml.etree.ElementTree``) in the common JUnit schema:
``<testsuites><testsuite><testcase><failure message type>text</failure></testcase>``.
"""

from __future__ import annotations

import math
import xml.etree.ElementTree as ElementTree
from collections.abc import Mapping
from pathlib import Path

from vdc.files import write_atomically
from vdc.scenarios.baseline import Comparison, Row, row_values
from vdc.scenarios.result import ScenarioResult

__all__ = ["junit_failures", "junit_xml", "write_junit"]

CLASS_NAME = "vdc.scenarios"
"""The ``classname`` of every test case: CI servers group the cases by it."""


def _value(value: float, unit: str) -> str:
    shown = f" {unit}" if unit not in ("", "-") else ""
    return "NaN" if not math.isfinite(value) else f"{value:.6g}{shown}"


def junit_failures(result: ScenarioResult,
                   comparison: Comparison | None = None) -> list[tuple[str, str]]:
    """The failures of one scenario as ``(type, message)``: ``requirement``, ``unjudged`` or
    ``regression``.

    Parameters
    ----------
    result : ScenarioResult
        The scenario's run.
    comparison : Comparison, optional
        The comparison with a baseline (``vdc regress``); its rows of this scenario are read.
    """
    failures = []
    for name, reason in result.unjudged.items():
        reason = " ".join(reason.split())
        failures.append(("unjudged", f"{name}: could not judge the run: {reason}"))
    for check in result.checks:
        if not check.passed and check.metric not in result.unjudged:
            unit = result.metrics[check.metric].unit if check.metric in result.metrics else ""
            failures.append(("requirement", f"{check.metric} = {_value(check.value, unit)}; "
                                            f"required {check.relation} "
                                            f"{_value(check.limit, unit)}"))
    rows: list[Row] = [] if comparison is None else [
        row for row in comparison.failures if row.scenario == result.name]
    for row in rows:
        baseline, now, change = row_values(row)
        unit = f" {row.unit}" if row.unit and row.baseline is not None else ""
        failures.append(("regression", f"{row.metric} {row.status}: baseline {baseline}{unit}, "
                                       f"now {now}{unit}, change {change}, tolerance "
                                       f"{row.tolerance or '—'} (baseline "
                                       f"{comparison.baseline_file})"))
    return failures


def junit_xml(results: Mapping[str, ScenarioResult], comparison: Comparison | None = None,
              seconds: Mapping[str, float] | None = None, suite: str = "vdc") -> str:
    """The JUnit XML text of a suite's results.

    Parameters
    ----------
    results : mapping of str to ScenarioResult
        The scenarios run, by name (one test case each, in this order).
    comparison : Comparison, optional
        Their comparison with a baseline: a moved metric fails its scenario's case. A scenario
        of the baseline that was not run is a failed case of its own.
    seconds : mapping of str to float, optional
        Each scenario's run time [s].
    suite : str
        The test suite's name.
    """
    seconds = seconds or {}
    cases = []
    for name, result in results.items():
        case = ElementTree.Element("testcase", classname=CLASS_NAME, name=name,
                                   time=f"{seconds.get(name, 0.0):.3f}")
        for kind, message in junit_failures(result, comparison):
            failure = ElementTree.SubElement(case, "failure", message=message, type=kind)
            failure.text = message
        cases.append(case)
    missing = [] if comparison is None else [
        row for row in comparison.failures if row.scenario not in results]
    for row in missing:
        case = ElementTree.Element("testcase", classname=CLASS_NAME, name=row.scenario,
                                   time="0.000")
        message = f"{row.scenario}: {row.status} (in {comparison.baseline_file}, not run)"
        ElementTree.SubElement(case, "failure", message=message, type="regression").text = \
            message
        cases.append(case)
    failed = sum(1 for case in cases if case.find("failure") is not None)
    total = f"{sum(seconds.values()):.3f}"
    root = ElementTree.Element("testsuites", name=suite, tests=str(len(cases)),
                               failures=str(failed), errors="0", time=total)
    element = ElementTree.SubElement(root, "testsuite", name=suite, tests=str(len(cases)),
                                     failures=str(failed), errors="0", skipped="0", time=total)
    element.extend(cases)
    ElementTree.indent(root)
    return ElementTree.tostring(root, encoding="unicode", xml_declaration=True) + "\n"


def write_junit(path: str | Path, results: Mapping[str, ScenarioResult],
                comparison: Comparison | None = None,
                seconds: Mapping[str, float] | None = None) -> Path:
    """Write :func:`junit_xml` to ``path`` (atomically); the path.

    Parameters
    ----------
    path : str or path
        The XML file.
    results : mapping of str to ScenarioResult
        The scenarios run, by name.
    comparison : Comparison, optional
        Their comparison with a baseline.
    seconds : mapping of str to float, optional
        Each scenario's run time [s].
    """
    return write_atomically(path, junit_xml(results, comparison, seconds))
