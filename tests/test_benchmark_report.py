"""The benchmark table: targets judged on the ratio and on the value, and read back."""

from __future__ import annotations

import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "benchmarks"))

import readme_table  # noqa: E402
from report import Row, markdown_table, rows_from_json  # noqa: E402


def test_a_row_meets_its_targets_only_when_both_hold():
    assert Row("g", "c", 5.0, "x").meets_target is None
    assert Row("g", "c", 5.0, "x", ratio=1.2, target=1.3).meets_target is True
    assert Row("g", "c", 5.0, "x", ratio=1.4, target=1.3).meets_target is False
    assert Row("g", "c", 250.0, "µs median", bound=200.0).meets_target is False
    assert Row("g", "c", 150.0, "µs median", ratio=2.0, target=1.5,
               bound=200.0).meets_target is False


def test_the_table_writes_ratios_below_one_as_fractions_and_reads_back():
    rows = [Row("batch", "two processes", 21.0, "ms/run", ratio=0.5, versus="one by one",
                target=1 / 1.8),
            Row("mpc", "ours", 180.0, "µs median", bound=200.0)]
    table = markdown_table(rows)
    assert "| 1/2 | one by one | ratio ≤ 1/1.8 | yes |" in table
    assert "| ≤ 200 µs | yes |" in table
    assert rows_from_json([row.to_dict() for row in rows]) == rows


def test_the_readme_quotes_the_last_full_benchmark_run():
    """The README's performance table is the selection of results.json it would write now:
    a benchmark run that moved a figure rewrote it (run_all.py), and a hand edit is caught."""
    import json

    results = json.loads(readme_table.RESULTS.read_text(encoding="utf-8"))
    assert not results["quick"]
    text = readme_table.README.read_text(encoding="utf-8")
    written = text.split(readme_table.START)[1].split(readme_table.END)[0]
    assert written == "\n" + readme_table.block(results)
    assert len(readme_table.selected(rows_from_json(results["rows"]))) == \
        len(readme_table.SELECTION)  # every selected case is in the run
