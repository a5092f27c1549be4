"""A self-contained HTML report of a suite: the summary table (requirements, and the
comparison with a baseline when there is one, failures highlighted) and every scenario's
figures embedded as PNG, so the one file can be mailed, archived by CI or opened offline."""

from __future__ import annotations

import base64
import datetime
import html
import io
from collections.abc import Mapping
from pathlib import Path

from vdc._version import __version__
from vdc.scenarios.baseline import Comparison, row_values, write_atomically
from vdc.scenarios.figures import scenario_figures
from vdc.scenarios.result import ScenarioResult

__all__ = ["REPORT_NAME", "write_report"]

REPORT_NAME = "report.html"
"""File name of the report in its folder."""
DPI = 90
"""Resolution of the embedded figures [dots per inch]."""

STYLE = """
body { font-family: system-ui, sans-serif; margin: 2em auto; max-width: 1100px; color: #222; }
h1 { font-size: 1.6em; } h2 { font-size: 1.25em; margin-top: 2em; }
table { border-collapse: collapse; width: 100%; font-size: 0.9em; }
th, td { border-bottom: 1px solid #ddd; padding: 0.3em 0.6em; text-align: left; }
td.number { text-align: right; font-variant-numeric: tabular-nums; }
tr.fail td { background: #fde2e1; } tr.moved td { background: #fff1cc; }
.verdict-pass { color: #1a7f37; font-weight: 600; }
.verdict-fail { color: #cf222e; font-weight: 600; }
.summary { font-size: 1.1em; } img { max-width: 100%; border: 1px solid #eee; }
.muted { color: #666; font-size: 0.9em; }
"""


def _png(figure) -> str:
    buffer = io.BytesIO()
    figure.savefig(buffer, format="png", dpi=DPI)
    return base64.b64encode(buffer.getvalue()).decode("ascii")


def _cell(value: float | None) -> str:
    return "—" if value is None else f"{value:.6g}"


def _rows(results: Mapping[str, ScenarioResult], comparison: Comparison | None) -> list[str]:
    compared = {(r.scenario, r.metric): r for r in comparison.rows} if comparison else {}
    rows = []
    for name, result in results.items():
        verdict = "pass" if result.passed else "FAIL"
        for metric, value in result.metrics.items():
            checks = result.checks_of(metric)
            row = compared.get((name, metric))
            failed_requirement = (not all(c.passed for c in checks)) or bool(value.reason)
            classes = "fail" if failed_requirement else ("moved" if row and row.failed else "")
            status = (f"could not judge: {value.reason}" if value.reason
                      else (row.status if row else ""))
            rows.append(
                f'<tr class="{classes}"><td>{html.escape(name)}</td>'
                f'<td class="verdict-{verdict.lower()}">{verdict}</td>'
                f"<td>{html.escape(metric)}</td><td class=number>{_cell(value.value)}</td>"
                f"<td>{html.escape(value.unit)}</td>"
                f"<td>{html.escape(result.requirement_text(metric))}"
                f"{' ✗' if failed_requirement else (' ✓' if checks else '')}</td>"
                f"<td class=number>{_cell(row.baseline) if row else ''}</td>"
                f"<td class=number>{_cell(row.change) if row else ''}</td>"
                f"<td>{html.escape(str(value.tolerance))}</td>"
                f"<td>{html.escape(status)}</td></tr>")
    for row in (comparison.rows if comparison else ()):
        if row.failed and (row.scenario not in results
                           or row.metric not in results[row.scenario].metrics):
            baseline, now, _ = row_values(row)
            rows.append(
                f'<tr class="moved"><td>{html.escape(row.scenario)}</td><td></td>'
                f"<td>{html.escape(row.metric)}</td><td class=number>{now}</td>"
                f"<td></td><td></td><td class=number>{baseline}</td><td></td>"
                f"<td>{html.escape(row.tolerance)}</td><td>{html.escape(row.status)}</td></tr>")
    return rows


def report_html(results: Mapping[str, ScenarioResult],
                comparison: Comparison | None = None) -> str:
    """The report as one HTML string (figures embedded as base64 PNG)."""
    failed = [n for n, r in results.items() if not r.passed]
    summary = (f"{len(results) - len(failed)} of {len(results)} scenarios meet their "
               "requirements")
    if comparison is not None:
        moved = comparison.failures
        summary += (f"; {len(moved)} differences from the baseline "
                    f"<code>{html.escape(comparison.baseline_file)}</code>")
    header = ("<tr><th>scenario</th><th>verdict</th><th>metric</th><th>value</th><th>unit</th>"
              "<th>requirement</th><th>baseline</th><th>change</th><th>tolerance</th>"
              "<th>status</th></tr>")
    sections = []
    for name, result in results.items():
        images = "".join(
            f'<p><img alt="{html.escape(file)}" src="data:image/png;base64,{_png(figure)}"></p>'
            for file, figure in scenario_figures(result).items())
        sections.append(
            f'<h2 id="{html.escape(name)}">{html.escape(name)}</h2>'
            f"<p>{html.escape(result.description)}</p>"
            f'<p class="muted">from {html.escape(result.source)}</p>{images}')
    stamp = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    return (
        "<!DOCTYPE html>\n<html lang=en><head><meta charset=utf-8>"
        "<title>vdc scenario report</title>"
        f"<style>{STYLE}</style></head><body>"
        f"<h1>vdc scenario report</h1><p class=muted>vdc {__version__}, {stamp}</p>"
        f'<p class="summary">{summary}</p>'
        f"<table>{header}{''.join(_rows(results, comparison))}</table>"
        f"{''.join(sections)}</body></html>\n")


def write_report(results: Mapping[str, ScenarioResult], folder: str | Path,
                 comparison: Comparison | None = None) -> Path:
    """Write ``folder/report.html`` (atomically); its path.

    Parameters
    ----------
    results : mapping of str to ScenarioResult
        The scenarios by name.
    folder : str or path
        The folder.
    comparison : Comparison, optional
        The comparison with a baseline.
    """
    folder = Path(folder)
    folder.mkdir(parents=True, exist_ok=True)
    return write_atomically(folder / REPORT_NAME, report_html(results, comparison))
