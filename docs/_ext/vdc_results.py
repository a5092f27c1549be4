"""Pages of numbers that come from runs, generated from what the runs recorded.

- ``generated/suite_results.md``: every scenario of the built-in suite with its metrics, units,
  requirements and verdicts, from the recorded baseline ``vdc/scenarios/baseline.json``
  (``vdc regress`` fails when a run moves away from it, so the page cannot drift from the code);
- ``generated/benchmarks.md``: the last full benchmark run, ``benchmarks/results/results.md``
  as ``python benchmarks/run_all.py`` wrote it.

Numbers quoted in the prose of the guide pages carry a ``<!-- quoted: KEY -->`` marker after
them; the test that measures each compares it (``tests/quoted_numbers.py``).
"""

from __future__ import annotations

import json
import math
import shutil
from pathlib import Path

GENERATED_FOLDER = "generated"
"""The folder of the generated pages, relative to the docs source folder."""


def _number(value) -> str:
    if value is None:
        return "—"
    if isinstance(value, bool):
        return "yes" if value else "no"
    if not math.isfinite(value):
        return str(value)
    return f"{value:.4g}"


def suite_page(baseline: dict) -> str:
    """The Markdown page of the suite's recorded metrics and requirements.

    Parameters
    ----------
    baseline : dict
        The recorded baseline, as ``vdc baseline --write`` writes it.
    """
    scenarios = baseline["scenarios"]
    lines = ["# Suite results", "",
             "Every scenario of the built-in suite (`vdc suite`), with each metric as recorded in "
             "the baseline `vdc/scenarios/baseline.json` and each requirement with its limit. "
             "`vdc regress` fails when a run moves a metric beyond its tolerance from these "
             "values, so this page, generated from that file when the documentation is built, "
             "says what the code gives.", "",
             f"{sum(entry['passed'] for entry in scenarios.values())} of {len(scenarios)} "
             "scenarios pass every requirement.", ""]
    for name, entry in sorted(scenarios.items()):
        lines += [f"## {name}", "", f"Verdict: **{'pass' if entry['passed'] else 'FAIL'}**", "",
                  "| metric | value | unit | tolerance | requirement | met |",
                  "|---|---:|---|---|---|---|"]
        checks = {}
        for check in entry.get("checks", ()):
            checks.setdefault(check["metric"], []).append(check)
        for metric, record in entry["metrics"].items():
            tolerance = ", ".join(f"{kind} {amount:g}"
                                  for kind, amount in record.get("tolerance", {}).items())
            requirements = checks.get(metric, [])
            requirement = "; ".join(f"{check['relation']} {_number(check['limit'])}"
                                    for check in requirements)
            met = ", ".join("yes" if check["passed"] else "**no**" for check in requirements)
            lines.append(f"| `{metric}` | {_number(record['value'])} | {record.get('unit', '')} "
                         f"| {tolerance} | {requirement} | {met} |")
        lines.append("")
    return "\n".join(lines)


def benchmark_page(results_markdown: str) -> str:
    """The Markdown page of the last benchmark run.

    Parameters
    ----------
    results_markdown : str
        ``benchmarks/results/results.md`` as the benchmark command wrote it.
    """
    body = results_markdown.split("\n", 1)[1] if results_markdown.startswith("# ") else \
        results_markdown
    title = results_markdown.split("\n", 1)[0].lstrip("# ").strip()
    return "\n".join(["# Benchmarks", "",
                      f"The last full run of `python benchmarks/run_all.py` ({title}), as it "
                      "wrote `benchmarks/results/results.md`. Each case is a time ratio to a "
                      "baseline measured in the same run, so the ratios carry over between "
                      "machines while absolute figures do not.", "", body.strip(), ""])


def write_pages(source_folder: Path) -> None:
    """Write the generated pages into ``source_folder/generated``.

    Parameters
    ----------
    source_folder : pathlib.Path
        The docs source folder (where ``conf.py`` is).
    """
    repository = source_folder.parent
    folder = source_folder / GENERATED_FOLDER
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir()
    baseline = json.loads((repository / "vdc" / "scenarios" / "baseline.json").read_text("utf-8"))
    (folder / "suite_results.md").write_text(suite_page(baseline), encoding="utf-8")
    results = (repository / "benchmarks" / "results" / "results.md").read_text(encoding="utf-8")
    (folder / "benchmarks.md").write_text(benchmark_page(results), encoding="utf-8")


def _generate(app) -> None:
    write_pages(Path(app.srcdir))


def setup(app):
    """Register the generated pages with Sphinx.

    Parameters
    ----------
    app : sphinx.application.Sphinx
        The application being set up.
    """
    app.connect("builder-inited", _generate)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
