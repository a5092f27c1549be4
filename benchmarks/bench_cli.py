"""How fast the command line answers: the import time of ``vdc --help``, of each
``vdc COMMAND --help`` and of ``vdc scenarios`` (the built-in listing), measured with
``python -X importtime`` in a fresh interpreter, against importing the scenario machinery with
its physics (what argument parsing imported before the handlers imported their own).

The import time of a process is the sum of the cumulative times of its top-level imports
(the lines of ``-X importtime`` whose module name is not indented); the interpreter's own
start-up is not counted. Not a test: prints medians and ratios.

Run:  python benchmarks/bench_cli.py [--repeats R]
"""

from __future__ import annotations

import argparse
import statistics
import subprocess
import sys

from report import Row, print_rows

COMMANDS = ("suite", "regress", "baseline", "run", "scenarios", "sweep", "tune", "export-fmu",
            "tires")
BUDGET = 0.5
"""[s] the import time the command line may spend before it answers."""
HEAVY = ("-c", "import vdc.scenarios.collection, vdc.scenarios.runner")
"""The baseline: the scenario machinery with the physics under it."""


def import_seconds(arguments: tuple[str, ...]) -> float:
    """Import time [s] of ``python -X importtime ARGUMENTS`` (sum of its top-level imports).

    Parameters
    ----------
    arguments : tuple of str
        What follows ``python -X importtime``.
    """
    run = subprocess.run([sys.executable, "-X", "importtime", *arguments],
                         capture_output=True, text=True, check=True)
    total = 0
    for line in run.stderr.splitlines():
        if not line.startswith("import time:") or "self [us]" in line:
            continue
        _, cumulative, name = line.split("|")
        if not name.startswith("  "):  # one space after the bar: a top-level import
            total += int(cumulative)
    return total * 1e-6


def measure(repeats: int = 5) -> list[Row]:
    """Import time of each answer of the command line, as a ratio to the heavy import."""
    group = "command line: import time before it answers"
    cases = {"vdc --help": ("-m", "vdc", "--help"), "vdc scenarios": ("-m", "vdc", "scenarios")}
    cases |= {f"vdc {command} --help": ("-m", "vdc", command, "--help")
              for command in COMMANDS}
    heavy = statistics.median(import_seconds(HEAVY) for _ in range(repeats))
    rows = [Row(group, "baseline: import the scenario machinery and its physics", heavy, "s")]
    for case, arguments in cases.items():
        seconds = statistics.median(import_seconds(arguments) for _ in range(repeats))
        rows.append(Row(group, case, seconds, "s", seconds / heavy,
                        "baseline: import the scenario machinery and its physics",
                        bound=BUDGET))
    return rows


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    print_rows(measure(parser.parse_args().repeats))
