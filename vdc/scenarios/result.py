"""What a scenario run gives: its metrics, the requirement checks on them and its runs."""

from __future__ import annotations

from dataclasses import dataclass, field

from vdc.scenarios.metric import Check, Metric

__all__ = ["ScenarioResult"]


@dataclass
class ScenarioResult:
    """Metrics by name, the requirement checks, and the runs (for figures and reports).

    Parameters
    ----------
    name : str
        The scenario.
    metrics : dict of str to Metric
        The metrics by name.
    checks : list of Check
        The requirement checks.
    plot_signals : tuple of str
        The signals of its own figure.
    description : str
        What it shows.
    """

    name: str
    metrics: dict[str, Metric]
    checks: list[Check] = field(default_factory=list)
    runs: dict = field(default_factory=dict)
    """Label → :class:`~vdc.simulation.results.SimResult`."""
    plot_signals: tuple[str, ...] = ()
    description: str = ""
    source: str = ""
    """The scenario file (or "built-in")."""
    series: object | None = None
    """The FMVSS 126 :class:`~vdc.maneuvers.fmvss126.SeriesResult` of a series scenario."""
    signal_limits: dict = field(default_factory=dict)
    """Signal → its requirements' :class:`~vdc.simulation.results.LimitLine` for its plot."""
    maneuver: object = None
    """The :class:`~vdc.maneuvers.Maneuver` of the run (for its standard figure)."""
    figure_options: dict = field(default_factory=dict)
    """What the standard figure of the run needs of the plant (wheel radius, peak slip)."""

    @property
    def passed(self) -> bool:
        """Every check holds and every metric could judge the run (a scenario without checks
        is informational and passes)."""
        return (all(check.passed for check in self.checks)
                and not any(metric.reason for metric in self.metrics.values()))

    @property
    def unjudged(self) -> dict[str, str]:
        """Metric → why it could not judge the run."""
        return {name: m.reason for name, m in self.metrics.items() if m.reason}

    @property
    def values(self) -> dict[str, float]:
        """Metric name → value."""
        return {name: metric.value for name, metric in self.metrics.items()}

    def checks_of(self, metric: str) -> tuple[Check, ...]:
        """The requirements on ``metric``: none, one, or two (``at_least`` and ``at_most``).

        Parameters
        ----------
        metric : str
            The metric.
        """
        return tuple(c for c in self.checks if c.metric == metric)

    def requirement_text(self, metric: str) -> str:
        """The requirements on ``metric`` as written in a table (``">= 0.163, <= 0.199"``;
        empty where it has none).

        Parameters
        ----------
        metric : str
            The metric.
        """
        checks = sorted(self.checks_of(metric), key=lambda check: check.relation != ">=")
        return ", ".join(str(check) for check in checks)

    def to_dict(self) -> dict:
        """JSON-ready summary: each metric with unit and tolerance, each check, the verdict."""
        return {
            "passed": bool(self.passed),
            "metrics": {name: {"value": float(m.value), "unit": m.unit,
                               "tolerance": m.tolerance.to_dict(),
                               **({"reason": m.reason} if m.reason else {})}
                        for name, m in self.metrics.items()},
            "checks": [{"metric": c.metric, "value": float(c.value), "relation": c.relation,
                        "limit": float(c.limit), "passed": bool(c.passed)}
                       for c in self.checks],
        }
