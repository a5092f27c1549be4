"""Every manoeuvre by name, in one registry: the library's schedules, the tests built on the
plant they run on, and the procedures of several runs.

A scenario file names its manoeuvre from here (``[maneuver] name = ...``), the scenario parser
reads the settings each takes from it, and the docs' tables list it. Each entry points at its
function by import path, imported only when used (a procedure imports the simulation engine).
"""

from __future__ import annotations

import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field

from vdc.maneuvers.library import MANEUVERS

__all__ = ["MANEUVER_TYPES", "ON_PLANT", "PROCEDURE", "SCHEDULE", "ManeuverType"]

SCHEDULE = "schedule"
"""Input schedules built from the settings alone (:mod:`vdc.maneuvers.library`)."""
ON_PLANT = "on plant"
"""Schedules measured on the plant first (the fishhook's amplitude: 6.5 times the plant's
handwheel angle at 0.3 g); the function takes the plant and the vehicle."""
PROCEDURE = "procedure"
"""A test procedure of several runs (the FMVSS 126 series), run by the scenario runner."""


@dataclass(frozen=True)
class ManeuverType:
    """A manoeuvre kind: its function (``"package.module:name"``), its form and, for a
    procedure, the settings it takes with their defaults.

    Parameters
    ----------
    function_path : str
        ``"package.module:name"``.
    form : str
        ``schedule``, ``on_plant`` or ``procedure``.
    options : mapping of str to object
        A procedure's settings with their defaults.
    """

    function_path: str
    form: str = SCHEDULE
    options: Mapping[str, object] = field(default_factory=dict)

    def function(self) -> Callable:
        """The function, imported."""
        module, _, name = self.function_path.partition(":")
        return getattr(importlib.import_module(module), name)


MANEUVER_TYPES: dict[str, ManeuverType] = {
    **{name: ManeuverType(f"vdc.maneuvers.library:{factory.__name__}")
       for name, factory in MANEUVERS.items()},
    "nhtsa_fishhook": ManeuverType("vdc.maneuvers.nhtsa_fishhook:nhtsa_fishhook", ON_PLANT),
    "fmvss126_series": ManeuverType("vdc.maneuvers.fmvss126:sine_with_dwell_series", PROCEDURE,
                                    {"amplitudes_deg": (), "direction": 1}),
}
"""Manoeuvre name → its type. The FMVSS 126 series takes the amplitudes [deg] (empty: the
standard's series) and the direction (+1 left first, −1 right first)."""
