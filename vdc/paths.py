"""Reference paths with cone positions: ISO 3888-1 and -2 lane changes, slalom, circle.

A path is a dense polyline (x, y) in the ground frame, x along the initial heading, y to the
left. Lane-change paths run through the lane centres and blend between them with a cosine
over each transition section, so the curvature stays finite.

References
----------
ISO 3888-1:2018 (double lane change), ISO 3888-2:2011 (obstacle avoidance), ISO 4138 (circle);
section lengths and widths from the standards' layouts (named constants here, to be checked
against the current editions).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vdc.validation import positive_argument

__all__ = ["Path", "circle", "double_lane_change_path", "obstacle_avoidance_path", "slalom_path"]

PATH_SPACING = 0.1
"""[m] Distance between path points."""
DLC_SECTIONS = (15.0, 30.0, 25.0, 25.0, 15.0)
"""ISO 3888-1 section lengths [m]: entry lane, offset, side lane, offset back, exit lane."""
DLC_OFFSET = 3.5
"""ISO 3888-1 lateral offset of the side lane [m] (verify)."""
OBSTACLE_SECTIONS = (12.0, 13.5, 11.0, 12.5, 12.0)
"""ISO 3888-2 section lengths [m] (verify)."""
SLALOM_SPACING = 18.0
"""[m] Cone spacing of the common 18 m slalom."""


@dataclass(frozen=True)
class Path:
    """A polyline path and its cones.

    Attributes
    ----------
    x, y : ndarray
        Path points [m].
    cones : ndarray
        Cone positions, shape (n, 2) [m] (empty when the test has none).
    name : str
    """

    x: np.ndarray
    y: np.ndarray
    cones: np.ndarray
    name: str

    @property
    def length(self) -> float:
        """Arc length [m]."""
        return float(np.sum(np.hypot(np.diff(self.x), np.diff(self.y))))


def _blend(x: np.ndarray, start: float, length: float, y0: float, y1: float) -> np.ndarray:
    phase = np.clip((x - start) / length, 0.0, 1.0)
    return y0 + (y1 - y0) * (1 - np.cos(np.pi * phase)) / 2


def _lane_path(sections, offsets, name, widths, run_out: float) -> Path:
    boundaries = np.concatenate([[0.0], np.cumsum(sections)])
    x = np.arange(-run_out, boundaries[-1] + run_out, PATH_SPACING)
    y = np.full_like(x, offsets[0])
    for k in range(1, len(sections), 2):  # odd sections are the transitions
        y = np.where(x >= boundaries[k], _blend(x, boundaries[k], sections[k], offsets[k - 1],
                                                offsets[k + 1]), y)
    cones = []
    for k in range(0, len(sections), 2):  # gates at both ends of each lane section
        for gate_x in (boundaries[k], boundaries[k + 1]):
            half = widths[k // 2] / 2
            cones += [(gate_x, offsets[k] + half), (gate_x, offsets[k] - half)]
    return Path(x, y, np.array(cones), name)


def double_lane_change_path(vehicle_width: float = 1.8, offset: float = DLC_OFFSET,
                            run_out: float = 40.0) -> Path:
    """ISO 3888-1 double lane change: a left lane change by ``offset`` and back.

    Lane widths 1.1 b + 0.25, 1.2 b + 0.25 and 1.3 b + 0.25 m with the vehicle width b.
    """
    b = positive_argument("vehicle_width", vehicle_width, "m")
    widths = (1.1 * b + 0.25, 1.2 * b + 0.25, 1.3 * b + 0.25)
    offsets = (0.0, 0.0, offset, offset, 0.0)
    return _lane_path(DLC_SECTIONS, offsets, "iso3888_1_double_lane_change", widths, run_out)


def obstacle_avoidance_path(vehicle_width: float = 1.8, run_out: float = 40.0) -> Path:
    """ISO 3888-2 obstacle avoidance (moose test): left by the side-lane offset and back.

    Widths 1.1 b + 0.25 m (entry), b + 1 m (side lane), 1.3 b + 0.25 m but >= 3 m (exit); the
    side lane is offset by the entry width + 1 m.
    """
    b = positive_argument("vehicle_width", vehicle_width, "m")
    entry = 1.1 * b + 0.25
    widths = (entry, b + 1.0, max(1.3 * b + 0.25, 3.0))
    side = entry / 2 + 1.0 + widths[1] / 2
    offsets = (0.0, 0.0, side, side, 0.0)
    return _lane_path(OBSTACLE_SECTIONS, offsets, "iso3888_2_obstacle_avoidance", widths, run_out)


def slalom_path(cones: int = 6, spacing: float = SLALOM_SPACING, amplitude: float = 1.0,
                run_in: float = 30.0) -> Path:
    """Slalom through ``cones`` cones in a line ``spacing`` apart, passing them ± ``amplitude``.

    The path is a sine of wavelength 2 × spacing through points ± amplitude beside the cones.
    """
    spacing = positive_argument("spacing", spacing, "m")
    amplitude = positive_argument("amplitude", amplitude, "m")
    cone_x = run_in + spacing * np.arange(cones)
    x = np.arange(0.0, cone_x[-1] + 2 * spacing, PATH_SPACING)
    phase = np.clip(x - run_in + spacing / 2, 0.0, spacing * cones)
    y = amplitude * np.sin(np.pi * phase / spacing)
    return Path(x, y, np.column_stack([cone_x, np.zeros(cones)]), "slalom")


def circle(radius: float, laps: float = 3.0) -> Path:
    """Left-hand circle of ``radius`` [m] starting at the origin heading along x (ISO 4138)."""
    radius = positive_argument("radius", radius, "m")
    angle = np.arange(0.0, 2 * np.pi * laps, PATH_SPACING / radius)
    return Path(radius * np.sin(angle), radius * (1 - np.cos(angle)), np.zeros((0, 2)),
                f"circle_R{radius:g}")
