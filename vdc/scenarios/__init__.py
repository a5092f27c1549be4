"""Scenarios: plant + controllers + manoeuvre + metrics, each judged by its requirements.

The application layer of vdc (the one part of ``vdc`` that imports ``controllers``). A
scenario is data — a TOML file (format in ``docs/scenarios.md``) or one of the built-in
suite's, which are the same tables — checked strictly and assembled before anything runs.

>>> from vdc import scenarios
>>> suite = scenarios.collect(["my_scenarios/"])            # files, folders or built-in names
>>> results = scenarios.run_suite(suite)
>>> comparison = scenarios.compare(results, "my_scenarios/baseline.json")
>>> assert comparison.passed, comparison.table(only_failures=True)

Its names load on first use, so ``import vdc.scenarios`` (the command line's help and its
listing of the built-in suite) imports no physics.
"""

from __future__ import annotations

import importlib
from pathlib import Path

HOMES = {
    **dict.fromkeys(("Comparison", "compare", "read_baseline", "write_baseline"),
                    "baseline"),
    **dict.fromkeys(("Check", "Metric", "Tolerance"), "metric"),
    "ScenarioResult": "result",
    **dict.fromkeys(("Scenario", "ScenarioTables", "builtin", "collect", "load", "run",
                     "run_suite", "scenario_names", "scenario_tables"),
                    "collection"),
}
"""Name → the submodule that defines it."""

__all__ = ["BASELINE_FILE", *sorted(HOMES)]

BASELINE_FILE = Path(__file__).with_name("baseline.json")
"""The built-in suite's metrics as recorded (``vdc baseline --write`` regenerates it)."""


def __getattr__(name: str):
    if name in HOMES:
        value = getattr(importlib.import_module(f"{__name__}.{HOMES[name]}"), name)
        globals()[name] = value
        return value
    raise AttributeError(f"module 'vdc.scenarios' has no attribute {name!r}")


def __dir__() -> list[str]:
    return sorted({*globals(), *HOMES})
