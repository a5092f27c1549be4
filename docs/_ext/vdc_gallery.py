"""The gallery: every example of ``examples/`` run when the docs are built, shown with its figures.

Each script runs in its own Python process, headless (``MPLBACKEND=Agg``), as a user would run
it: ``python examples/NAME.py --out FOLDER``, with ``--quick`` when the script offers it. Its
page shows the script's docstring, the figures it wrote, what it printed, how long it took and
its whole source, with a link to download it. An example that fails, or that writes no figure,
is a build warning (an error under ``-W``).

The runs are kept in ``docs/_build/gallery_runs`` under a key made of the example's source and
every source file of the packages, so a rebuild with nothing changed does not run them again.
"""

from __future__ import annotations

import ast
import hashlib
import os
import re
import shutil
import subprocess
import sys
import time
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

from sphinx.util import logging
from vdc_api import PACKAGES

LOGGER = logging.getLogger(__name__)

GALLERY_FOLDER = "gallery"
"""The folder of the generated pages, relative to the docs source folder."""

TIMEOUT = 600.0
"""[s] Longest run of one example before the build gives up on it."""

THUMBNAIL_WIDTH = 420
"""[px] Width of an example's first figure on the gallery's index page."""

PRINTED_LINES = 60
"""Lines of an example's printed output shown on its page (the rest is cut)."""


def examples(repository: Path) -> list[Path]:
    """The example scripts (``examples/*.py``), sorted by name.

    Parameters
    ----------
    repository : pathlib.Path
        The repository's root folder.
    """
    return sorted((repository / "examples").glob("*.py"))


def command(script: Path, out: Path) -> list[str]:
    """The command that runs ``script`` into ``out``: with ``--quick`` when it offers it.

    Parameters
    ----------
    script : pathlib.Path
        The example script.
    out : pathlib.Path
        The folder it writes its figures into.
    """
    arguments = [sys.executable, str(script), "--out", str(out)]
    if '"--quick"' in script.read_text(encoding="utf-8"):
        arguments.append("--quick")
    return arguments


def run_key(script: Path, repository: Path) -> str:
    """A digest of ``script`` and every source file of the packages: a run stays valid while
    it is unchanged.

    Parameters
    ----------
    script : pathlib.Path
        The example script.
    repository : pathlib.Path
        The repository's root folder.
    """
    digest = hashlib.sha256(script.read_bytes())
    for package in PACKAGES:
        for source in sorted((repository / package).rglob("*")):
            if source.suffix in {".py", ".toml", ".tir", ".csv", ".json"}:
                digest.update(str(source.relative_to(repository)).encode())
                digest.update(source.read_bytes())
    return digest.hexdigest()


def run_example(script: Path, repository: Path, runs: Path) -> dict:
    """Run one example (or reuse its kept run); its figures, printed output, time and return
    code.

    Parameters
    ----------
    script : pathlib.Path
        The example script.
    repository : pathlib.Path
        The repository's root folder.
    runs : pathlib.Path
        The folder of kept runs.
    """
    key = run_key(script, repository)
    folder = runs / script.stem
    record = folder / "run.txt"
    kept = record.read_text(encoding="utf-8").split("\n") if record.exists() else []
    if kept and kept[0] == key:
        seconds, code = kept[1:3]
        return {"figures": sorted(folder.glob("*.png")), "seconds": float(seconds),
                "code": int(code), "printed": (folder / "printed.txt").read_text("utf-8")}
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir(parents=True)
    environment = {**os.environ, "MPLBACKEND": "Agg", "PYTHONUNBUFFERED": "1"}
    start = time.perf_counter()
    try:
        finished = subprocess.run(command(script, folder), cwd=repository, env=environment,
                                  capture_output=True, text=True, timeout=TIMEOUT, check=False)
        code, printed = finished.returncode, finished.stdout + finished.stderr
    except subprocess.TimeoutExpired as timeout:
        code, printed = -1, f"did not finish in {TIMEOUT:g} s\n{timeout.stdout or ''}"
    seconds = time.perf_counter() - start
    (folder / "printed.txt").write_text(printed, encoding="utf-8")
    record.write_text(f"{key}\n{seconds:.1f}\n{code}\n", encoding="utf-8")
    return {"figures": sorted(folder.glob("*.png")), "seconds": seconds, "code": code,
            "printed": printed}


def summary(script: Path) -> tuple[str, str]:
    """(title, the rest) of the script's docstring: its first sentence is the title.

    Parameters
    ----------
    script : pathlib.Path
        The example script.
    """
    docstring = ast.get_docstring(ast.parse(script.read_text(encoding="utf-8"))) or script.stem
    title, _, rest = docstring.partition("\n\n")
    rest = re.sub(r"^Run:\s+(.+)$", r"Run: `\1`", rest.strip(), flags=re.MULTILINE)
    return " ".join(title.split()), rest


def _shown_output(printed: str, folder: Path) -> str:
    lines = [line.replace(str(folder), "out") for line in printed.rstrip().splitlines()]
    if len(lines) > PRINTED_LINES:
        lines = [*lines[:PRINTED_LINES], f"... ({len(lines) - PRINTED_LINES} more lines)"]
    return "\n".join(lines)


def page_text(script: Path, run: dict, figures: list[str], runs: Path) -> str:
    """The Markdown (MyST) page of one example.

    Parameters
    ----------
    script : pathlib.Path
        The example script.
    run : dict
        Its run, as :func:`run_example` returns it.
    figures : list of str
        Its figures' file names, as copied beside the page.
    runs : pathlib.Path
        The folder of kept runs (hidden from the printed output).
    """
    title, rest = summary(script)
    quick = "--quick" in command(script, runs)
    how = f"`python examples/{script.name} --out out{' --quick' if quick else ''}`"
    lines = [f"# {script.stem}", "", f"**{title}**", "", rest, "",
             f"Rendered by running {how} ({run['seconds']:.1f} s when these docs were built)."
             + (" Without `--quick` it runs the full study." if quick else ""), ""]
    lines += [f"{{download}}`Download {script.name} <../../examples/{script.name}>`", ""]
    for figure in figures:
        lines += [f"```{{image}} {script.stem}/{figure}", f":alt: {figure}", "```", ""]
    lines += ["## What it prints", "", "```text", _shown_output(run["printed"], runs / script.stem),
              "```", "", "## Source", "",
              f"```{{literalinclude}} ../../examples/{script.name}", ":language: python", "```",
              ""]
    return "\n".join(lines)


def index_text(entries: list[tuple[Path, list[str]]]) -> str:
    """The gallery's index page: each example's title and first figure, linked to its page.

    Parameters
    ----------
    entries : list of (pathlib.Path, list of str)
        Each example script with its figures' file names.
    """
    lines = ["# Gallery", "",
             "Every script of `examples/`, run when these pages were built. Each page has the "
             "script's figures, what it printed and its source.", "",
             "```{toctree}", ":hidden:", "", *(script.stem for script, _ in entries), "```", ""]
    for script, figures in entries:
        title, _ = summary(script)
        lines += [f"## [{script.stem}]({script.stem}.md)", "", title, ""]
        if figures:
            lines += [f"```{{image}} {script.stem}/{figures[0]}", f":alt: {script.stem}",
                      f":width: {THUMBNAIL_WIDTH}px", f":target: {script.stem}.html", "```", ""]
    return "\n".join(lines)


def write_gallery(source_folder: Path, runs: Path, workers: int = 2) -> list[str]:
    """Run every example and write the gallery's pages; returns the problems found (an example
    that failed or wrote no figure).

    Parameters
    ----------
    source_folder : pathlib.Path
        The docs source folder (where ``conf.py`` is).
    runs : pathlib.Path
        The folder of kept runs.
    workers : int
        Examples run at the same time.
    """
    repository = source_folder.parent
    scripts = examples(repository)
    with ThreadPoolExecutor(max_workers=workers) as pool:
        results = list(pool.map(lambda script: run_example(script, repository, runs), scripts))
    folder = source_folder / GALLERY_FOLDER
    shutil.rmtree(folder, ignore_errors=True)
    folder.mkdir()
    problems, entries = [], []
    for script, run in zip(scripts, results, strict=True):
        figures_folder = folder / script.stem
        figures_folder.mkdir()
        for figure in run["figures"]:
            shutil.copy2(figure, figures_folder / figure.name)
        names = [figure.name for figure in run["figures"]]
        if run["code"] != 0:
            tail = "\n".join(run["printed"].rstrip().splitlines()[-15:])
            problems.append(f"example {script.name} exited {run['code']}:\n{tail}")
        elif not names:
            problems.append(f"example {script.name} wrote no figure into its --out folder")
        (folder / f"{script.stem}.md").write_text(page_text(script, run, names, runs),
                                                  encoding="utf-8")
        entries.append((script, names))
    (folder / "index.md").write_text(index_text(entries), encoding="utf-8")
    return problems


def _generate(app) -> None:
    runs = Path(app.outdir).parent / "gallery_runs"
    for problem in write_gallery(Path(app.srcdir), runs):
        LOGGER.warning(problem, type="vdc", subtype="gallery")


def setup(app):
    """Register the gallery with Sphinx.

    Parameters
    ----------
    app : sphinx.application.Sphinx
        The application being set up.
    """
    app.connect("builder-inited", _generate)
    return {"parallel_read_safe": True, "parallel_write_safe": True}
