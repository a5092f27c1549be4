"""Figures of a sweep: a metric over one parameter, and the pass/fail map over two."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from vdc.errors import ConfigError, did_you_mean
from vdc.scenarios.table_files import parameter_unit
from vdc.signals import signal_unit

__all__ = ["metric_figure", "parameter_label", "pass_fail_figure"]

SUFFIX_UNITS = {"_kph": "km/h", "_deg": "deg", "_deg_s": "deg/s", "_bar": "bar", "_s": "s",
                "_m": "m", "_hz": "Hz"}
"""Units of scenario keys named by their unit suffix (``speed_kph``, ``amplitude_deg``)."""
PASSED, FAILED, ERROR = "tab:green", "tab:red", "tab:gray"


def parameter_label(path: str) -> str:
    """``"maneuver.speed_kph [km/h]"``: the unit of the setting
    (:func:`vdc.scenarios.table_files.parameter_unit`), else from the key's suffix or the
    signal table; ``[as in the scenario file]`` where none tells (never a guessed unit).

    Parameters
    ----------
    path : str
        The parameter's path.
    """
    unit = parameter_unit(path)
    if unit is not None:
        return f"{path} [{unit}]"
    key = path.rsplit(".", 1)[-1]
    for suffix in sorted(SUFFIX_UNITS, key=len, reverse=True):
        if key.endswith(suffix):
            return f"{path} [{SUFFIX_UNITS[suffix]}]"
    unit = signal_unit(key)
    return f"{path} [{unit}]" if unit else f"{path} [as in the scenario file]"


def _column(result, name: str, what: str) -> np.ndarray:
    if name not in result.table.columns:
        valid = (*result.parameters, *result.metrics)
        raise ConfigError(f"the sweep has no {what} {name!r}.{did_you_mean(name, valid)}")
    return result.table[name].to_numpy()


def _positions(result, name: str) -> tuple[np.ndarray, list[str] | None]:
    """A parameter's values as axis positions: the numbers themselves, or, for a setting that
    is a name (a road class), the index of each name in sorted order with the names as tick
    labels."""
    values = _column(result, name, "parameter")
    try:
        return values.astype(float), None
    except (TypeError, ValueError):
        names = sorted({str(v) for v in values})
        return np.array([names.index(str(v)) for v in values], dtype=float), names


def _label_ticks(axis, which: str, names: list[str] | None) -> None:
    if names is not None:
        getattr(axis, f"set_{which}ticks")(range(len(names)), names)


def _verdict_colours(result) -> list[str]:
    return [ERROR if status != "ok" else PASSED if passed else FAILED
            for status, passed in zip(result.table["status"], result.table["passed"],
                                      strict=True)]


def metric_figure(result, metric: str, over: str) -> Figure:
    """``metric`` of every run against the parameter ``over``: one line per combination of the
    other parameters, points coloured by verdict; the runs that raised are marked × on the
    bottom edge at their ``over`` value. A named setting (a road class) is spread evenly in
    sorted order.

    Parameters
    ----------
    result : SweepResult
        The sweep.
    metric : str
        The metric.
    over : str
        The parameter on the horizontal axis.
    """
    x, names = _positions(result, over)
    y = _column(result, metric, "metric").astype(float)
    colours = np.array(_verdict_colours(result))
    others = [name for name in result.parameters if name != over]
    groups = result.table.groupby(others, sort=True).indices if others else {(): np.arange(
        len(x))}
    figure = Figure(figsize=(8, 4.5), layout="constrained")
    axis = figure.subplots()
    for key, rows in groups.items():
        rows = rows[np.argsort(x[rows])]
        values = key if isinstance(key, tuple) else (key,)
        label = ", ".join(f"{n} = {v:g}" if isinstance(v, float) else f"{n} = {v}"
                          for n, v in zip(others, values, strict=True))
        axis.plot(x[rows], y[rows], linewidth=0.9, label=label or None)
    ran = np.isfinite(y)
    axis.scatter(x[ran], y[ran], c=list(colours[ran]), zorder=3)
    if (~ran).any():
        axis.scatter(x[~ran], np.full((~ran).sum(), 0.02), marker="x", color=ERROR, zorder=3,
                     transform=axis.get_xaxis_transform(), label="raised")
    for label, colour in (("passed", PASSED), ("failed", FAILED)):
        if colour in colours[ran]:
            axis.scatter([], [], c=colour, label=label)
    _label_ticks(axis, "x", names)
    axis.set_xlabel(parameter_label(over))
    axis.set_ylabel(f"{metric} [{result.units.get(metric) or '-'}]")
    axis.set_title(f"{result.scenario}: {metric} over {over}")
    axis.grid(True, alpha=0.3)
    axis.legend(fontsize="small")
    return figure


def pass_fail_figure(result, x: str, y: str) -> Figure:
    """Every run at its (x, y) parameter values, green where the scenario passed, red where it
    failed, grey where it raised.

    Parameters
    ----------
    result : SweepResult
        The sweep.
    x, y : str
        The parameters on the axes.
    """
    xs, x_names = _positions(result, x)
    ys, y_names = _positions(result, y)
    colours = _verdict_colours(result)
    figure = Figure(figsize=(8, 5.5), layout="constrained")
    axis = figure.subplots()
    axis.scatter(xs, ys, c=colours, s=60, edgecolors="black", linewidths=0.5)
    for label, colour in (("passed", PASSED), ("failed", FAILED), ("raised", ERROR)):
        if colour in colours:
            axis.scatter([], [], c=colour, s=60, label=label)
    _label_ticks(axis, "x", x_names)
    _label_ticks(axis, "y", y_names)
    axis.set_xlabel(parameter_label(x))
    axis.set_ylabel(parameter_label(y))
    axis.set_title(f"{result.scenario}: verdict over\n{x} and {y}", fontsize="medium")
    axis.grid(True, alpha=0.3)
    axis.legend(fontsize="small", loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return figure
