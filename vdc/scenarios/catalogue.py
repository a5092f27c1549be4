"""``docs/catalogue.md``: every name a scenario file may use, generated from the registries.

One registry per kind holds each name once: plants and actuators and controller types
(:mod:`vdc.scenarios.registry`), tyre models (:data:`vdc.tires.MODELS`), manoeuvres
(:data:`vdc.maneuvers.registry.MANEUVER_TYPES`) and measures
(:data:`vdc.scenarios.measures.MEASURES`). The scenario parser reads the same registries, so
the page lists exactly what a file may name (a test keeps the two equal).
"""

from __future__ import annotations

import inspect

from vdc.maneuvers.registry import MANEUVER_TYPES
from vdc.scenarios.measures import MEASURES
from vdc.scenarios.registry import ACTUATORS, CONTROLLERS, PLANTS, resolve
from vdc.tires import MODELS

__all__ = ["catalogue_markdown"]


def _summary(obj) -> str:
    """The first sentence line of ``obj``'s docstring, for a table cell."""
    text = inspect.getdoc(obj) or ""
    return text.split("\n\n")[0].replace("\n", " ").replace("|", "\\|")


def _table(title: str, key: str, rows: list[tuple[str, str, str]]) -> list[str]:
    lines = ["", f"## {title}", "", f"| {key} | what | defined by |", "|---|---|---|"]
    lines += [f"| `{name}` | {what} | `{where}` |" for name, what, where in rows]
    return lines


def catalogue_markdown() -> str:
    """The page, from the registries (regenerate after adding a name to one of them)."""
    lines = [
        "# What a scenario file may name",
        "",
        "Generated from the registries (`vdc/scenarios/catalogue.py`; do not edit by hand;",
        "regenerate with `python -c \"from vdc.scenarios.catalogue import catalogue_markdown as "
        "m; print(m(), end='')\" > docs/catalogue.md`). The settings of each, with their units "
        "and ranges: `docs/settings.md`.",
    ]
    lines += _table("Plants (`[plant] model`)", "model", [
        (name, _summary(resolve(kind.plant)), kind.plant) for name, kind in PLANTS.items()])
    lines += _table("Actuators (`[plant] actuators`)", "actuator", [
        (name, _summary(resolve(path)), path) for name, path in ACTUATORS.items()])
    lines += _table("Tyre models (`[tire] model`)", "model", [
        (name, _summary(model), f"{model.__module__}:{model.__name__}")
        for name, model in MODELS.items()])
    lines += _table("Manoeuvres (`[maneuver] name`)", "name", [
        (name, f"({kind.form}) {_summary(kind.function())}", kind.function_path)
        for name, kind in MANEUVER_TYPES.items()])
    lines += _table("Controller types (`[controllers.<name>] type`)", "type", [
        (name, _summary(resolve(kind.cls)), kind.cls) for name, kind in CONTROLLERS.items()])
    lines += _table("Measures (`[metrics.<name>] compute`)", "measure", [
        (name, f"[{measure.unit or 'the signal’s unit'}] {_summary(measure.function)}",
         f"vdc.scenarios.measures:{name}") for name, measure in MEASURES.items()])
    return "\n".join(lines) + "\n"
