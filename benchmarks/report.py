"""One row format for every benchmark: a value, and its ratio to a baseline of the same run."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

__all__ = ["Row", "markdown_table", "print_rows", "rows_from_json"]


@dataclass(frozen=True)
class Row:
    """One measured case.

    ``value`` in ``unit`` (real-time factor, µs per solve, ...); ``ratio`` = this case's time
    over the time of ``versus``, measured in the same run (< 1: faster than it); ``target``
    the largest ratio the project aims at, ``bound`` the largest value (an absolute target,
    such as 200 µs per MPC step), if it has one.
    """

    group: str
    case: str
    value: float
    unit: str
    ratio: float | None = None
    versus: str = ""
    target: float | None = None
    bound: float | None = None

    @property
    def meets_target(self) -> bool | None:
        """Whether the ratio and the value are within their targets (None: none set)."""
        checks = []
        if self.target is not None and self.ratio is not None:
            checks.append(self.ratio <= self.target)
        if self.bound is not None:
            checks.append(self.value <= self.bound)
        return all(checks) if checks else None

    def to_dict(self) -> dict:
        return {**asdict(self), "meets_target": self.meets_target}


def _number(value: float | None, digits: int = 3) -> str:
    if value is None:
        return ""
    if not math.isfinite(value):
        return "–"
    return f"{value:.{digits}g}"


def _ratio(value: float | None) -> str:
    """A time ratio; below 1 as 1/n (n times faster), which reads at a glance."""
    if value is None or not math.isfinite(value) or value >= 1:
        return _number(value)
    return f"1/{1 / value:.3g}"


def markdown_table(rows: list[Row]) -> str:
    """The rows as a Markdown table."""
    lines = ["| benchmark | case | value | unit | time ratio | versus | target | met |",
             "|---|---|---:|---|---:|---|---|---|"]
    for row in rows:
        met = {None: "", True: "yes", False: "**no**"}[row.meets_target]
        targets = ([f"ratio ≤ {_ratio(row.target)}"] if row.target is not None else []) + (
            [f"≤ {row.bound:g} {row.unit.split()[0]}"] if row.bound is not None else [])
        lines.append(f"| {row.group} | {row.case} | {_number(row.value)} | {row.unit} | "
                     f"{_ratio(row.ratio)} | {row.versus} | {', '.join(targets)} | {met} |")
    return "\n".join(lines) + "\n"


def print_rows(rows: list[Row]) -> None:
    """The rows as a Markdown table on standard output."""
    print(markdown_table(rows))


def rows_from_json(records: list[dict]) -> list[Row]:
    """Rows back from ``results.json`` (to draw its table again)."""
    return [Row(**{k: v for k, v in record.items() if k != "meets_target"})
            for record in records]
