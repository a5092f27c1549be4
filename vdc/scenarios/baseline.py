"""Baselines: the recorded metrics of a suite, and the comparison a regression run makes.

The comparison cannot be fooled by the usual holes: a NaN or an infinity on either side
fails (``abs(a - b) > tol`` is False for NaN, so it is never asked that way), a metric or a
scenario present on one side only fails (a new metric is reported as new, not silently
accepted), and so does a changed pass/fail verdict. Each metric is compared with the tolerance
its measure declares (:mod:`vdc.scenarios.measures`).
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from pathlib import Path

from vdc.errors import ConfigError
from vdc.files import write_atomically
from vdc.scenarios.metric import Tolerance
from vdc.scenarios.result import ScenarioResult

__all__ = ["FORMAT", "Comparison", "Row", "compare", "name_width", "read_baseline",
           "row_values", "write_atomically", "write_baseline"]

FORMAT = "vdc-baseline/1"
"""The ``format`` key of a baseline file."""
VERDICT = "passed"
"""Pseudo-metric name under which a scenario's pass/fail verdict is compared."""

OK, MOVED, NEW, MISSING, NOT_FINITE, VERDICT_CHANGED = (
    "ok", "moved", "new", "missing", "not finite", "verdict changed")


SCENARIO_COLUMN = 26
"""Narrowest scenario-name column of the text tables [characters]."""


def name_width(names) -> int:
    """Width of a text table's scenario column: the longest name plus two spaces, at least
    :data:`SCENARIO_COLUMN`.

    Parameters
    ----------
    names : iterable of str
        The scenario names of the table.
    """
    return max([SCENARIO_COLUMN, *(len(name) + 2 for name in names)])


@dataclass(frozen=True)
class Row:
    """One line of the comparison.

    Parameters
    ----------
    scenario : str
        The scenario.
    metric : str
        The metric (or the verdict).
    baseline, now : float or None
        The recorded and the new value (``None`` where a side has none).
    tolerance : str
        The metric's tolerance, as text.
    status : str
        ``ok``, ``moved``, ``new``, ``missing``, ``not finite`` or ``verdict changed``.
    unit : str
        The metric's unit.
    """

    scenario: str
    metric: str
    baseline: float | None
    now: float | None
    tolerance: str
    status: str
    unit: str = ""

    @property
    def failed(self) -> bool:
        return self.status != OK

    @property
    def change(self) -> float | None:
        """now − baseline (``None`` when either is absent)."""
        if self.baseline is None or self.now is None:
            return None
        return self.now - self.baseline


@dataclass(frozen=True)
class Comparison:
    """Every metric of both sides, compared.

    Parameters
    ----------
    rows : tuple of Row
        One row per metric and verdict of every scenario.
    baseline_file : str
        The baseline file compared with.
    """

    rows: tuple[Row, ...]
    baseline_file: str

    @property
    def failures(self) -> tuple[Row, ...]:
        return tuple(r for r in self.rows if r.failed)

    @property
    def passed(self) -> bool:
        """Nothing moved, appeared, disappeared or changed its verdict."""
        return not self.failures

    def table(self, only_failures: bool = False) -> str:
        """A text table: scenario, metric, baseline, now, change, tolerance, status.

        Parameters
        ----------
        only_failures : bool
            Only the rows that moved beyond their tolerance, changed verdict or are missing.
        """
        rows = self.failures if only_failures else self.rows
        width = name_width(r.scenario for r in rows)
        header = (f"{'scenario':<{width}}{'metric':<30}{'baseline':>13}{'now':>13}"
                  f"{'change':>12}  {'tolerance':<16}status")
        lines = [header]
        for r in rows:
            baseline, now, change = row_values(r)
            lines.append(f"{r.scenario:<{width}}{r.metric:<30}{baseline:>13}{now:>13}"
                         f"{change:>12}  {r.tolerance:<16}{r.status.upper() if r.failed else 'ok'}")
        return "\n".join(lines)

    def to_pandas(self):
        """One row per metric (pandas DataFrame)."""
        import pandas as pd

        return pd.DataFrame([{"scenario": r.scenario, "metric": r.metric, "unit": r.unit,
                              "baseline": r.baseline, "now": r.now, "change": r.change,
                              "tolerance": r.tolerance, "status": r.status}
                             for r in self.rows])


def _number(value: float | None) -> str:
    return "—" if value is None else f"{value:.6g}"


def row_values(row: Row) -> tuple[str, str, str]:
    """(baseline, now, change) as text; a verdict row reads pass / fail.

    Parameters
    ----------
    row : Row
        The row.
    """
    if row.metric == VERDICT:
        verdict = {None: "—", 1.0: "pass", 0.0: "fail"}
        return verdict[row.baseline], verdict[row.now], "—"
    return _number(row.baseline), _number(row.now), _number(row.change)


def write_baseline(results: Mapping[str, ScenarioResult], path: str | Path) -> Path:
    """Record ``results`` (metrics with units and tolerances, verdicts) as a baseline.

    Parameters
    ----------
    results : mapping of str to ScenarioResult
        The scenarios run, by name.
    path : str or path
        The file to write.
    """
    data = {"format": FORMAT,
            "scenarios": {name: r.to_dict() for name, r in sorted(results.items())}}
    return write_atomically(path, json.dumps(data, indent=2, sort_keys=False) + "\n")


def read_baseline(path: str | Path) -> dict[str, dict]:
    """Scenario → {"passed": bool, "metrics": {name: value}} from a baseline file.

    Parameters
    ----------
    path : str or path
        The baseline file.
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: no such baseline file (write one with `vdc baseline "
                          f"--write {path}`)")
    try:
        data = json.loads(path.read_text(encoding="utf-8"))
    except (json.JSONDecodeError, UnicodeDecodeError) as error:
        raise ConfigError(f"{path}: not a JSON baseline: {error}") from None
    if not isinstance(data, dict) or data.get("format") != FORMAT:
        found = data.get("format") if isinstance(data, dict) else type(data).__name__
        raise ConfigError(f"{path}: expected a baseline of format {FORMAT!r}; found "
                          f"{found!r}")
    scenarios = {}
    for name, entry in data.get("scenarios", {}).items():
        try:
            passed = entry["passed"]
            metrics = {k: _recorded_number(v["value"]) for k, v in entry["metrics"].items()}
        except (KeyError, TypeError, ValueError, AttributeError) as error:
            raise ConfigError(f"{path}: scenario {name!r} is malformed ({error}); expected "
                              "passed and metrics with a value each") from None
        if type(passed) is not bool:  # "false" is a true string, 0 no verdict
            raise ConfigError(f"{path}: scenario {name!r}: passed must be true or false; "
                              f"found {passed!r}")
        scenarios[name] = {"passed": passed, "metrics": metrics}
    return scenarios


def _recorded_number(value) -> float:
    """A recorded metric value: a JSON number (NaN and infinities as the writer spells them),
    never a boolean or a string."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ValueError(f"a metric value must be a number; found {value!r}")
    return float(value)


def _metric_row(name: str, metric: str, baseline: float | None, now, tolerance: Tolerance,
                unit: str) -> Row:
    if baseline is None:
        return Row(name, metric, None, now, str(tolerance), NEW, unit)
    if now is None:
        return Row(name, metric, baseline, None, str(tolerance), MISSING, unit)
    if not (math.isfinite(baseline) and math.isfinite(now)):
        return Row(name, metric, baseline, now, str(tolerance), NOT_FINITE, unit)
    status = OK if tolerance.allows(baseline, now) else MOVED
    return Row(name, metric, baseline, now, str(tolerance), status, unit)


def compare(results: Mapping[str, ScenarioResult], baseline: str | Path,
            only: Iterable[str] | None = None) -> Comparison:
    """Compare ``results`` with the baseline file, metric by metric and verdict by verdict.

    A scenario of the baseline that was not run is *missing*, unless ``only`` names the
    scenarios that were meant to run (``vdc regress --only``): then the others are left out.

    Parameters
    ----------
    results : mapping of str to ScenarioResult
        The scenarios run now, by name.
    baseline : str or path
        The baseline file.
    only : iterable of str, optional
        The scenarios meant to run (the others of the baseline are left out).
    """
    recorded = read_baseline(baseline)
    if only:
        wanted = set(only)
        recorded = {name: entry for name, entry in recorded.items() if name in wanted}
    rows: list[Row] = []
    for name in sorted(set(recorded) | set(results)):
        before, now = recorded.get(name), results.get(name)
        if now is None:
            rows.append(Row(name, "(scenario)", None, None, "", MISSING))
            continue
        if before is None:
            rows.append(Row(name, "(scenario)", None, None, "", NEW))
            continue
        for metric in sorted(set(before["metrics"]) | set(now.metrics)):
            current = now.metrics.get(metric)
            tolerance = current.tolerance if current else Tolerance()
            rows.append(_metric_row(name, metric, before["metrics"].get(metric),
                                    current.value if current else None, tolerance,
                                    current.unit if current else ""))
        verdict_changed = before["passed"] != now.passed
        rows.append(Row(name, VERDICT, float(before["passed"]), float(now.passed), "exact",
                        VERDICT_CHANGED if verdict_changed else OK))
    return Comparison(tuple(rows), str(baseline))
