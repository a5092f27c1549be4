"""Drawing a run's signals on an axis in display units, labelled with their unit."""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from vdc.signals import axis_label, display_unit

__all__ = ["DRAWN_POINTS", "draw_signal", "draw_wheels", "for_drawing", "quantity_label",
           "scaled"]

DRAWN_POINTS = 4000
"""At most about this many samples of a run are drawn per line: a figure is some 1000 pixels
wide, and drawing every 0.5 ms of a 25 s stop (50 000 points a line) only slows the writing."""

WHEEL_STYLES = {"fl": "-", "fr": "--", "rl": "-.", "rr": ":"}
"""Line style of each wheel, so that four wheels stay apart in grey print too."""


def for_drawing(run):
    """``run`` thinned to about :data:`DRAWN_POINTS` rows (the metrics are computed on the
    full run, never on this).

    Parameters
    ----------
    run : SimResult
        The run.
    """
    return run.decimated(max(1, len(run.time) // DRAWN_POINTS))


def scaled(run, name: str) -> np.ndarray:
    """Signal ``name`` of ``run`` in its display unit (deg, km/h, bar, ...).

    Parameters
    ----------
    run : SimResult
        The run.
    name : str
        The signal.
    """
    return run[name] * display_unit(name, run.units.get(name))[1]


def quantity_label(name: str, words: str | None = None) -> str:
    """Axis label of the quantity of ``name`` in its display unit: ``"braking slip [-]"``.

    Parameters
    ----------
    name : str
        The signal.
    words : str, optional
        Words instead of the signal table's.
    """
    label = axis_label(name)
    if words is None:
        return label
    unit = label[label.rfind("[") :] if label.endswith("]") else ""
    return f"{words} {unit}".strip()


def draw_signal(axis, run, name: str, **style):
    """Plot ``name`` against time in its display unit; returns the line.

    Parameters
    ----------
    axis : matplotlib.axes.Axes
        The axes to draw on.
    run : SimResult
        The run.
    name : str
        The signal.
    style : dict
        Line properties for matplotlib.
    """
    (line,) = axis.plot(run.time, scaled(run, name), **{"linewidth": 1.0, **style})
    return line


def draw_wheels(axis, run, base: str, wheels: Sequence[str], **style) -> None:
    """One line per wheel of ``base_<wheel>``, labelled with the wheel.

    Parameters
    ----------
    axis : matplotlib.axes.Axes
        The axes to draw on.
    run : SimResult
        The run.
    base : str
        The signal's name without its wheel.
    wheels : sequence of str
        The wheels.
    style : dict
        Line properties for matplotlib.
    """
    for wheel in wheels:
        name = f"{base}_{wheel}"
        if name in run:
            draw_signal(axis, run, name, linestyle=WHEEL_STYLES.get(wheel, "-"), label=wheel,
                        **style)
