"""Every axis of every figure the project writes names its unit.

:func:`axes_without_units` lists the axes of a drawn figure whose x or y label does not end in
``[unit]``. The test session wraps ``Figure.savefig`` (``conftest.py``) so that each figure
any test or example saves is checked when it is written: a label without a unit fails the
test that wrote it.
"""

from __future__ import annotations

import re

UNIT = re.compile(r"\[[^\]]+\]$")
"""A label that ends in a unit: ``"yaw rate [deg/s]"``, ``"braking slip [-]"``."""


def _shows_ticks(ticks) -> bool:
    return any(tick.get_visible() and tick.get_text() for tick in ticks)


def _has_data(axis) -> bool:
    return bool(axis.lines or axis.collections or axis.patches or axis.images)


def _categorical(axis, which: str) -> bool:
    """An axis of named categories (a bar per mode) names things, not a quantity."""
    from matplotlib.category import StrCategoryConverter

    scale = axis.xaxis if which == "x" else axis.yaxis
    converter = scale.get_converter() if hasattr(scale, "get_converter") else scale.converter
    return isinstance(converter, StrCategoryConverter)


def _sibling_labels(axis, which: str) -> list[str]:
    group = axis.get_shared_x_axes() if which == "x" else axis.get_shared_y_axes()
    getter = "get_xlabel" if which == "x" else "get_ylabel"
    return [getattr(other, getter)() for other in group.get_siblings(axis) if other is not axis]


def axes_without_units(figure) -> list[str]:
    """``"<title>: y label 'F_y'"`` for each shown axis of ``figure`` (drawn) without a unit.

    An axis whose tick labels are hidden (the inner panels of a shared axis) is judged by the
    label of the panel it shares with; an axis of named categories, with no data or switched
    off is not judged.
    """
    problems = []
    for axis in figure.axes:
        if not axis.axison or not _has_data(axis):
            continue
        for which, label, ticks in (("x", axis.get_xlabel(), axis.get_xticklabels()),
                                    ("y", axis.get_ylabel(), axis.get_yticklabels())):
            if UNIT.search(label.strip()) or _categorical(axis, which):
                continue
            if not _shows_ticks(ticks) or any(UNIT.search(other.strip()) for other in
                                               _sibling_labels(axis, which) if other):
                continue
            title = axis.get_title() or figure.get_suptitle() or "untitled"
            problems.append(f"{title}: {which} label {label!r}")
    return problems
