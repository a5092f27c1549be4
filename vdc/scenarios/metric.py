"""A scenario's metric (value, unit, tolerance) and a requirement stated on it.

A metric declares where it is defined how far it may move before the change counts as a
regression: exactly (counts and verdicts), by an absolute amount (ratios and errors that sit
near zero, where a relative bound would turn round-off into a failure), or by a relative amount
(distances, times, accelerations). See ``docs/scenarios.md``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from vdc.errors import ConfigError
from vdc.validation import choice_argument

__all__ = ["EXACT", "Check", "Metric", "Tolerance"]

RELATIONS = ("<=", ">=")
"""How a requirement compares a metric with its limit."""


@dataclass(frozen=True)
class Tolerance:
    """How far a metric may move from its baseline.

    |now − baseline| ≤ absolute + relative·|baseline|; both zero means exact (counts,
    verdicts).
    """

    absolute: float = 0.0
    """Allowed absolute change, in the metric's unit."""
    relative: float = 0.0
    """Allowed change as a share of |baseline| [-]."""

    def __post_init__(self) -> None:
        for name in ("absolute", "relative"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | float) or not (
                    math.isfinite(value) and value >= 0):
                raise ConfigError(f"tolerance {name} must be a finite number >= 0; got {value!r}")

    @property
    def exact(self) -> bool:
        """No change allowed."""
        return self.absolute == 0 and self.relative == 0

    def allows(self, baseline: float, now: float) -> bool:
        """Whether ``now`` is within tolerance of ``baseline`` (False when either is not finite).

        Parameters
        ----------
        baseline : float
            The recorded value.
        now : float
            The new one.
        """
        if not (math.isfinite(baseline) and math.isfinite(now)):
            return False
        return abs(now - baseline) <= self.absolute + self.relative * abs(baseline)

    def __str__(self) -> str:
        if self.exact:
            return "exact"
        parts = [f"±{self.absolute:g}"] if self.absolute else []
        parts += [f"±{100 * self.relative:g} %"] if self.relative else []
        return " + ".join(parts)

    def to_dict(self) -> dict[str, float]:
        """JSON form (only the nonzero parts)."""
        return {k: float(v) for k, v in (("absolute", self.absolute),
                                         ("relative", self.relative)) if v}


EXACT = Tolerance()
"""Counts and verdicts: any change is a regression."""


@dataclass(frozen=True)
class Metric:
    """One number a scenario reports.

    Parameters
    ----------
    value : float
        The number.
    description : str
        What it is.
    """

    value: float
    unit: str = ""
    """SI unit ("" for a dimensionless number or a count)."""
    tolerance: Tolerance = EXACT
    """Change that still counts as unchanged (see :class:`Tolerance`)."""
    description: str = ""
    reason: str = ""
    """Why the metric could not judge the run (its value is then NaN and the scenario
    fails); empty when it did."""


@dataclass(frozen=True)
class Check:
    """One requirement: ``value`` compared with ``limit`` by ``relation`` ("<=" or ">=").

    A NaN value fails either way (a metric that could not be computed meets nothing).

    Parameters
    ----------
    metric : str
        The metric.
    value : float
        Its value.
    relation : str
        ``"<="`` or ``">="``.
    limit : float
        The limit.
    """

    metric: str
    value: float
    relation: str
    limit: float

    def __post_init__(self) -> None:
        choice_argument(f"relation of the requirement on {self.metric!r}", self.relation,
                        RELATIONS)

    @property
    def passed(self) -> bool:
        """Whether the requirement holds."""
        return self.value <= self.limit if self.relation == "<=" else self.value >= self.limit

    def __str__(self) -> str:
        return f"{self.relation} {self.limit:g}"
