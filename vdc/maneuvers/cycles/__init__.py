"""Drive cycles (NEDC, WLTC classes 1–3b) as speed-reference manoeuvres; sources in SOURCES.md."""

from __future__ import annotations

from importlib import resources

import numpy as np

from vdc.errors import ConfigError, did_you_mean
from vdc.maneuvers.library import KPH, Maneuver

__all__ = ["CYCLES", "cycle_speed", "drive_cycle"]

CYCLES = ("NEDC", "WLTC_class1", "WLTC_class2", "WLTC_class3a", "WLTC_class3b")
"""Names of the shipped cycles."""


def cycle_speed(name: str) -> tuple[np.ndarray, np.ndarray]:
    """(time [s], speed [m/s]) of the cycle ``name`` at 1 Hz.

    Parameters
    ----------
    name : str
        The cycle.
    """
    if name not in CYCLES:
        hint = did_you_mean(name, CYCLES)
        raise ConfigError(f"unknown drive cycle {name!r}; known: {CYCLES}.{hint}")
    text = resources.files("vdc.maneuvers.cycles").joinpath(f"{name}.csv").read_text(
        encoding="utf-8")
    table = np.loadtxt(text.splitlines()[1:], delimiter=",")
    return table[:, 0], table[:, 1] * KPH


def drive_cycle(name: str = "WLTC_class3b") -> Maneuver:
    """The cycle as a manoeuvre: reference ``speed_reference`` [m/s] for a speed driver.

    Parameters
    ----------
    name : str
        The cycle.
    """
    time, speed = cycle_speed(name)
    return Maneuver(name, {}, float(time[-1]), float(speed[0]),
                    references={"speed_reference": lambda t: np.interp(t, time, speed)},
                    info={"distance_m": float(np.trapezoid(speed, time))})
