"""The standard figure of a path manoeuvre (lane change, slalom, moose test): the x–y path.

Top: the driven path of the centre of gravity over the reference line and the cones (the
lateral scale stretched, so that a 4 m wide lane over 100 m can be read), the car's outline
drawn where it passes each cone, the cones it touched marked (the same rectangle test
as :func:`vdc.metrics.cone_hits`). Bottom: speed and lateral acceleration along the path.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from vdc.metrics.braking import speed_signal
from vdc.metrics.path import cone_hits
from vdc.plots.axes import quantity_label, scaled

__all__ = ["path_figure"]

CAR_LENGTH, CAR_WIDTH = 4.7, 1.8
"""[m] The rectangle the cone test uses."""


def path_figure(run, test=None, *, title: str = "", length: float = CAR_LENGTH,
                width: float = CAR_WIDTH) -> Figure:
    """Driven path over the reference path and the cones, and speed and a_y along x.

    Parameters
    ----------
    run : SimResult
        With ``x_position``, ``y_position``, ``yaw_angle`` (and ``speed`` or ``vx``,
        ``lateral_acceleration``).
    test : Maneuver, optional
        Its ``path`` is drawn as the reference; its (or the run's) ``info["cones"]`` the cones.
    title : str
    length, width : float
        The car's rectangle [m].
    """
    info = {**run.info, **(getattr(test, "info", None) or {})}
    cones = np.asarray(info.get("cones", np.zeros((0, 2))), float).reshape(-1, 2)
    x, y, yaw = run["x_position"], run["y_position"], run["yaw_angle"]
    figure = Figure(figsize=(13, 7), layout="constrained")
    plan, along = figure.subplots(2, 1, height_ratios=(3, 2), sharex=True)
    path = getattr(test, "path", None)
    if path is not None:
        plan.plot(path.x, path.y, color="tab:gray", linestyle="--", linewidth=1.0,
                  label="reference line")
    plan.plot(x, y, color="black", linewidth=1.3, label="centre of gravity")
    if cones.size:
        touched = _touched(x, y, yaw, cones, length, width)
        plan.plot(*cones[~touched].T, "^", color="tab:orange", label="cone")
        if touched.any():
            plan.plot(*cones[touched].T, "X", color="tab:red", markersize=9,
                      label=f"cone hit ({int(touched.sum())})")
        for cone_x in np.unique(cones[:, 0]):
            k = int(np.argmin(np.abs(x - cone_x)))
            plan.fill(*_outline(x[k], y[k], yaw[k], length, width), color="tab:blue",
                      alpha=0.15, label="car at the cones" if cone_x == cones[0, 0] else None)
        hits = cone_hits(x, y, yaw, cones, length, width)
        plan.set_title(f"{hits} cone{'s' if hits != 1 else ''} hit", fontsize="medium")
    # a lane change is 100 m long and 4 m wide: the lateral scale is stretched to be read
    lateral = np.concatenate([y, cones[:, 1]]) if cones.size else y
    margin = max(1.0, 0.15 * float(np.ptp(lateral)))
    plan.set_ylim(float(np.min(lateral)) - margin, float(np.max(lateral)) + 2 * margin)
    plan.set_xlim(float(np.min(x)), float(np.max(x)))
    plan.set_ylabel(quantity_label("y_position", "Y (stretched)"))
    plan.legend(fontsize="small", loc="upper left", ncol=3)
    speed = speed_signal(run)
    along.plot(x, scaled(run, speed), color="black", linewidth=1.0, label=speed)
    along.set_ylabel(quantity_label(speed))
    acceleration = along.twinx()
    acceleration.plot(x, run["lateral_acceleration"], color="tab:blue", linewidth=1.0,
                      label="lateral acceleration")
    acceleration.set_ylabel(quantity_label("lateral_acceleration"), color="tab:blue")
    along.set_xlabel(quantity_label("x_position", "X"))
    lines = along.get_lines() + acceleration.get_lines()
    along.legend(lines, [line.get_label() for line in lines], fontsize="small")
    for axis in (plan, along):
        axis.grid(True, alpha=0.3)
    figure.suptitle(title or "Path manoeuvre")
    return figure


def _outline(x: float, y: float, yaw: float, length: float, width: float):
    """Corners of the car's rectangle at (x, y, ψ)."""
    along = np.array([1, 1, -1, -1]) * length / 2
    across = np.array([1, -1, -1, 1]) * width / 2
    return (x + np.cos(yaw) * along - np.sin(yaw) * across,
            y + np.sin(yaw) * along + np.cos(yaw) * across)


def _touched(x, y, yaw, cones, length: float, width: float) -> np.ndarray:
    """Which cones the rectangle touches at any sample."""
    return np.array([cone_hits(x, y, yaw, cone, length, width) > 0 for cone in cones],
                    dtype=bool)
