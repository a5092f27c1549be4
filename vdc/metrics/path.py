"""Path-following metrics: lateral deviation from a path and cone hits."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

if TYPE_CHECKING:
    from vdc.maneuvers.paths import Path

__all__ = ["cone_hits", "path_deviation"]


def path_deviation(x, y, path: Path) -> tuple[float, float]:
    """(largest, RMS) distance [m] of the points (x, y) from the path's polyline points.

    Parameters
    ----------
    x, y : numpy.ndarray
        The points [m].
    path : Path
        The path.
    """
    points = np.column_stack([np.asarray(x, float), np.asarray(y, float)])
    reference = np.column_stack([path.x, path.y])
    distances = np.empty(len(points))
    for k in range(0, len(points), 2000):  # chunks keep the distance matrix small
        block = points[k:k + 2000, None, :] - reference[None, :, :]
        distances[k:k + 2000] = np.sqrt(np.min(np.sum(block**2, axis=2), axis=1))
    return float(np.max(distances)), float(np.sqrt(np.mean(distances**2)))


def cone_hits(x, y, yaw_angle, cones, length: float = 4.7, width: float = 1.8) -> int:
    """Number of cones that the car's rectangle (``length`` × ``width``, centred on the
    centre of gravity) touches at any sample.

    Parameters
    ----------
    x, y : numpy.ndarray
        The car's centre [m].
    yaw_angle : numpy.ndarray
        ψ [rad].
    cones : numpy.ndarray
        (cones, 2) positions [m].
    length, width : float
        The car's rectangle [m].
    """
    cones = np.asarray(cones, float).reshape(-1, 2)
    x, y, yaw = (np.asarray(v, float) for v in (x, y, yaw_angle))
    hit = np.zeros(len(cones), dtype=bool)
    for i, (cx, cy) in enumerate(cones):
        dx, dy = cx - x, cy - y
        along = np.cos(yaw) * dx + np.sin(yaw) * dy
        across = -np.sin(yaw) * dx + np.cos(yaw) * dy
        hit[i] = np.any((np.abs(along) <= length / 2) & (np.abs(across) <= width / 2))
    return int(np.sum(hit))
