"""Numbers the documentation quotes from a run, checked by the test that makes the run.

A guide page marks such a number with an HTML comment right after it (invisible when the page
is rendered): ``1139<!-- quoted: esc_tuning.tuned_brake_effort --> bar s``. The test that
measures the number calls :func:`check_quoted` with the key and what it measured, and
``tests/test_quoted_numbers.py`` fails for a marker that no test checks.
"""

from __future__ import annotations

import re
from functools import cache
from pathlib import Path

import pint

DOCS = Path(__file__).resolve().parents[1] / "docs"

MARKER = re.compile(r"([-+−]?\d[\d,]*(?:\.\d+)?(?:e[-+−]?\d+)?)"
                    r"<!-- quoted: ([\w.]+)(?: in ([^ ]+))? -->")
"""A number followed by its marker, which may name the number's unit (``in mm``) where it is
not the unit the run measures in."""

RELATIVE = 1e-3
"""Relative agreement allowed beyond the quoted digits (round-off differs between machines)."""


@cache
def _units() -> pint.UnitRegistry:
    return pint.UnitRegistry()


def quoted_numbers() -> dict[str, tuple[str, Path, str | None]]:
    """Every marked number of the guide pages: key → (the number as written, its page, the
    unit it is written in where the marker names one)."""
    found = {}
    for page in sorted(DOCS.glob("*.md")):
        for number, key, unit in MARKER.findall(page.read_text(encoding="utf-8")):
            if key in found:
                raise AssertionError(f"{key} is quoted twice ({found[key][1].name}, {page.name})")
            found[key] = (number, page, unit or None)
    return found


def check_quoted(key: str, measured: float, unit: str | None = None) -> None:
    """Fail unless the page's number under ``key`` is ``measured`` to its quoted digits.

    Parameters
    ----------
    key : str
        The marker's key.
    measured : float
        The value the test measured.
    unit : str, optional
        Its unit, converted to the unit the marker names (if it names one).
    """
    numbers = quoted_numbers()
    assert key in numbers, f"no number marked <!-- quoted: {key} --> in docs/*.md"
    written, page, written_unit = numbers[key]
    if written_unit is not None and unit not in (None, "-", written_unit):
        measured = _units().Quantity(measured, unit).to(written_unit).magnitude
    text = written.replace(",", "").replace("−", "-")
    mantissa = text.lower().split("e")[0]
    decimals = len(mantissa.split(".")[1]) if "." in mantissa else 0
    exponent = int(text.lower().split("e")[1]) if "e" in text.lower() else 0
    half_digit = 0.5 * 10.0 ** (exponent - decimals)
    value = float(text)
    assert abs(value - measured) <= half_digit + RELATIVE * abs(measured), (
        f"docs/{page.name} quotes {written} for {key}; the run measured {measured:.6g}")
