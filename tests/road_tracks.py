"""Test helper: whether a logged road height is a track's where the car was."""

from __future__ import annotations

import numpy as np

from vdc.maneuvers.roads import RoadProfile


def within_reach(track: RoadProfile, distance: np.ndarray, road: np.ndarray,
                 reach: float = 0.05) -> bool:
    """Whether each ``road`` height is the track's somewhere within ``reach`` [m] of its
    ``distance`` (where a contact point of a pitched car is around its axle's distance: 3°
    of dive about a pivot 0.5 m above the ground moves it 2.6 cm): between the lowest and
    highest of the piecewise-linear track over that stretch, its ends and its vertices."""
    for at, height in zip(distance, road, strict=True):
        inside = (track.distance > at - reach) & (track.distance < at + reach)
        ends = np.interp([at - reach, at + reach], track.distance, track.height)
        stretch = np.concatenate([ends, track.height[inside]])
        if not stretch.min() - 1e-12 <= height <= stretch.max() + 1e-12:
            return False
    return True
