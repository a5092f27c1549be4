"""Named scenarios: plant + controllers + manoeuvre + metrics, each judged by requirements.

The application layer of vdc (the one part of ``vdc`` that imports ``controllers``). A scenario
runs, returns its metrics and the requirement checks stated on them, and keeps its runs for
figures. ``vdc run NAME`` runs one, ``vdc suite`` all of them (see :mod:`vdc.cli`).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path

from vdc.errors import ConfigError, did_you_mean

__all__ = [
    "GOLDEN_FILE",
    "Check",
    "Regression",
    "Scenario",
    "ScenarioResult",
    "compare_with_golden",
    "get_scenario",
    "run_suite",
    "scenario_names",
    "write_golden",
]

GOLDEN_FILE = Path(__file__).with_name("golden_metrics.json")
"""The suite's metrics as recorded (regenerate with ``vdc suite --write-golden``)."""
GOLDEN_RTOL = 1e-3
"""Relative change of a metric that counts as a regression (platform round-off stays below)."""
GOLDEN_ATOL = 1e-6
"""Absolute slack for metrics that are zero (cone hits, lock time)."""


@dataclass(frozen=True)
class Check:
    """One requirement: ``value`` compared with ``limit`` by ``relation`` ("<=" or ">=")."""

    metric: str
    value: float
    relation: str
    limit: float

    @property
    def passed(self) -> bool:
        """Whether the requirement holds."""
        return self.value <= self.limit if self.relation == "<=" else self.value >= self.limit


@dataclass
class ScenarioResult:
    """Metrics, the requirement checks on them, and the runs (for figures)."""

    name: str
    metrics: dict[str, float]
    checks: list[Check] = field(default_factory=list)
    runs: dict = field(default_factory=dict)
    plot_signals: tuple[str, ...] = ()

    @property
    def passed(self) -> bool:
        """Every check holds (a scenario without checks is informational and passes)."""
        return all(check.passed for check in self.checks)

    def to_dict(self) -> dict:
        """JSON-ready summary (metrics and checks)."""
        return {
            "metrics": {k: float(v) for k, v in self.metrics.items()},
            "checks": [{"metric": c.metric, "value": float(c.value), "relation": c.relation,
                        "limit": float(c.limit), "passed": bool(c.passed)} for c in self.checks],
            "passed": bool(self.passed),
        }

    def save_figures(self, out_dir: str | Path) -> list[Path]:
        """One figure per run with the scenario's plot signals."""
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        paths = []
        for label, run in self.runs.items():
            path = out / f"{self.name}_{label}.png"
            signals = [s for s in self.plot_signals if s in run]
            run.plot(signals, path=path, title=f"{self.name}: {label}")
            paths.append(path)
        return paths


@dataclass(frozen=True)
class Scenario:
    """A named, documented scenario."""

    name: str
    description: str
    run: Callable[[], ScenarioResult]


def _registry() -> dict[str, Scenario]:
    from vdc.scenarios.builtin import BUILTIN

    return BUILTIN


def scenario_names() -> tuple[str, ...]:
    """Names of the built-in scenarios."""
    return tuple(_registry())


def get_scenario(name: str) -> Scenario:
    """The scenario ``name`` (with a suggestion when misspelt)."""
    registry = _registry()
    if name not in registry:
        raise ConfigError(f"unknown scenario {name!r}; known: {sorted(registry)}."
                          f"{did_you_mean(name, registry)}")
    return registry[name]


def run_suite(names: Sequence[str] | None = None, out_dir: str | Path | None = None,
              progress: Callable[[str], None] | None = None) -> dict[str, ScenarioResult]:
    """Run scenarios (all by default); with ``out_dir``, write ``metrics.json`` there."""
    selected = [get_scenario(n) for n in (names or scenario_names())]
    results = {}
    for scenario in selected:
        if progress:
            progress(scenario.name)
        results[scenario.name] = scenario.run()
    if out_dir is not None:
        out = Path(out_dir)
        out.mkdir(parents=True, exist_ok=True)
        summary = {name: result.to_dict() for name, result in results.items()}
        (out / "metrics.json").write_text(json.dumps(summary, indent=2), encoding="utf-8")
    return results


@dataclass(frozen=True)
class Regression:
    """A metric that moved away from its recorded value."""

    scenario: str
    metric: str
    recorded: float
    now: float


def write_golden(results: dict[str, ScenarioResult], path: str | Path = GOLDEN_FILE) -> Path:
    """Record the metrics of ``results`` as the reference for :func:`compare_with_golden`."""
    target = Path(path)
    data = {name: {k: float(v) for k, v in r.metrics.items()} for name, r in results.items()}
    target.write_text(json.dumps(data, indent=2, sort_keys=True) + "\n", encoding="utf-8")
    return target


def compare_with_golden(results: dict[str, ScenarioResult], path: str | Path = GOLDEN_FILE,
                        rtol: float = GOLDEN_RTOL, atol: float = GOLDEN_ATOL) -> list[Regression]:
    """Metrics that differ from the recorded ones by more than rtol·|recorded| + atol.

    A scenario or metric missing from the recording is reported with ``recorded = nan``.
    """
    recorded = json.loads(Path(path).read_text(encoding="utf-8"))
    regressions = []
    for name, result in results.items():
        for metric, value in result.metrics.items():
            reference = recorded.get(name, {}).get(metric)
            if reference is None:
                regressions.append(Regression(name, metric, float("nan"), float(value)))
            elif abs(value - reference) > rtol * abs(reference) + atol:
                regressions.append(Regression(name, metric, float(reference), float(value)))
    return regressions
