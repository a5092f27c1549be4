"""Every number the guide pages quote from a run is checked by the test that makes the run."""

from __future__ import annotations

import json
import re
from pathlib import Path

import pytest
from quoted_numbers import check_quoted, quoted_numbers

TESTS = Path(__file__).resolve().parent
BASELINE = TESTS.parent / "vdc" / "scenarios" / "baseline.json"
SUITE = "suite."
"""Keys ``suite.<scenario>.<metric>``: a metric of the suite, as its baseline records it."""


def test_every_quoted_number_is_checked_by_a_test():
    checked = set()
    for source in TESTS.glob("test_*.py"):
        if source.name == Path(__file__).name:
            continue  # its own examples below
        text = source.read_text("utf-8")
        if "check_quoted(" in text:  # a key written in a test that checks quoted numbers
            checked |= set(re.findall(r'"(\w+\.[\w.]+)"', text)) & set(quoted_numbers())
    checked |= {key for key in quoted_numbers() if key.startswith(SUITE)}
    quoted = set(quoted_numbers())
    assert quoted, "the guide pages quote no marked number"
    assert quoted <= checked, f"quoted but checked by no test: {sorted(quoted - checked)}"


def test_a_quoted_number_must_match_to_its_digits(monkeypatch, tmp_path):
    import quoted_numbers as module

    (tmp_path / "page.md").write_text("stops in 118.7<!-- quoted: example.distance --> m, "
                                      "R = 2.6e-8<!-- quoted: example.weight -->, travel "
                                      "83.6<!-- quoted: example.travel in mm --> mm\n")
    monkeypatch.setattr(module, "DOCS", tmp_path)
    check_quoted("example.distance", 118.66)
    check_quoted("example.weight", 2.64e-8)
    with pytest.raises(AssertionError, match="quotes 118.7 for example.distance"):
        check_quoted("example.distance", 118.9)
    with pytest.raises(AssertionError, match="quotes 2.6e-8"):
        check_quoted("example.weight", 2.8e-8)
    check_quoted("example.travel", 0.08359, "m")
    with pytest.raises(AssertionError, match="quotes 83.6"):
        check_quoted("example.travel", 0.0841, "m")
    with pytest.raises(AssertionError, match="no number marked"):
        check_quoted("example.missing", 1.0)


def test_numbers_quoted_from_the_suite_are_its_recorded_metrics():
    """``vdc regress`` ties the recorded baseline to the code; the pages quote the baseline."""
    scenarios = json.loads(BASELINE.read_text(encoding="utf-8"))["scenarios"]
    keys = [key for key in quoted_numbers() if key.startswith(SUITE)]
    assert keys
    for key in keys:
        scenario, metric = key.removeprefix(SUITE).split(".")
        record = scenarios[scenario]["metrics"][metric]
        check_quoted(key, record["value"], record.get("unit"))
