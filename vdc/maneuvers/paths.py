"""Reference paths with cone positions: ISO 3888-1 and -2 lane changes, slalom, circle.

A path is a dense polyline (x, y) in the ground frame, x along the initial heading, y to the
left. A cone test's path is the line with the smallest peak curvature that keeps the car's
side a clearance away from every cone (:func:`smoothest_line`): the line a driver aims for,
and the lowest lateral acceleration at which the test can be driven.

References
----------
ISO 3888-1:2018 (double lane change), ISO 3888-2:2011 (obstacle avoidance), ISO 4138 (circle);
section lengths and widths from the standards' layouts (named constants here, to be checked
against the current editions).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.interpolate import CubicSpline
from scipy.optimize import linprog

from vdc.errors import ParameterError
from vdc.validation import nonnegative_argument, positive_argument

__all__ = ["Passage", "Path", "circle", "double_lane_change_path", "obstacle_avoidance_path",
           "slalom_path", "smoothest_line"]

PATH_SPACING = 0.1
"""[m] Distance between path points."""
DLC_SECTIONS = (15.0, 30.0, 25.0, 25.0, 15.0)
"""ISO 3888-1 section lengths [m]: entry lane, offset, side lane, offset back, exit lane."""
DLC_OFFSET = 3.5
"""ISO 3888-1 lateral offset of the side lane [m] (verify)."""
OBSTACLE_SECTIONS = (12.0, 13.5, 11.0, 12.5, 12.0)
"""ISO 3888-2 section lengths [m] (verify)."""
SLALOM_SPACING = 18.0
"""[m] Cone spacing of the 18 m pylon slalom."""
SLALOM_CONES = 9
"""Cones of the 18 m pylon slalom."""
CLEARANCE = 0.15
"""[m] Room the path leaves between the car's side and each cone (a driver's margin)."""
TURNING_WEIGHT = 1e-4
"""[1/m] Weight of the total turning ∫|κ| ds [rad] in the smoothest-line programme: small
against the peak curvature (some 0.03 1/m), it only decides where that leaves the line free."""
LINE_GRID = 0.25
"""[m] Grid of the smoothest-line programme: 0.2–0.5 s a layout, where a 0.1 m grid takes
2.5 s; a cubic spline resamples the line to :data:`PATH_SPACING`, its peak curvature within
1 % of the programme's."""
RAMP_LENGTH = 1.0
"""[m] Weight of the peak curvature change |dκ/ds| against the peak curvature |κ| in the
smoothest-line programme: the line's curvature ramps up over some 5 m, what a car covers in
its lateral response time (0.2–0.3 s) at 60–80 km/h, instead of stepping."""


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

    @functools.cached_property
    def heading(self) -> np.ndarray:
        """Direction of the path at each point [rad], continuous (unwrapped)."""
        return np.unwrap(np.arctan2(np.gradient(self.y), np.gradient(self.x)))

    @functools.cached_property
    def curvature(self) -> np.ndarray:
        """Curvature κ = dθ/ds at each point [1/m] (positive turning left)."""
        return np.gradient(self.heading) / np.hypot(np.gradient(self.x), np.gradient(self.y))

    @property
    def length(self) -> float:
        """Arc length [m]."""
        return float(np.sum(np.hypot(np.diff(self.x), np.diff(self.y))))


@dataclass(frozen=True)
class Passage:
    """Where the centre of the car must pass: ``low <= y <= high`` [m] at the station ``x``,
    or at every station from ``x`` to ``to`` [m] (a lane).

    Parameters
    ----------
    x : float
        The station [m].
    low, high : float
        The lateral bounds of the car's centre there [m].
    to : float, optional
        The end of a lane: the bounds hold from ``x`` to ``to`` [m].
    """

    x: float
    low: float
    high: float
    to: float | None = None


def smoothest_line(passages: Sequence[Passage], start: float, end: float,
                   straight_until: float | None = None, ramp_length: float = RAMP_LENGTH,
                   step: float = LINE_GRID) -> tuple[np.ndarray, np.ndarray]:
    """The line y(x) with the smallest peak curvature through every passage.

    Driven at constant speed v its peak lateral acceleration is v² max|κ|: the line of least
    peak curvature is the one a driver aims for at the limit. A car cannot step its curvature
    though, so the programme (linear, on a grid of ``step``) minimises t + ℓ u subject to
    |y''| <= t, |y'''| <= u, the passages and y = y' = 0 at the start (a straight run-in; the
    end is free), with ℓ = ``ramp_length``: the peak curvature and the peak curvature change over
    ℓ weigh alike; a small weight :data:`TURNING_WEIGHT` on the total turning ∫|κ| ds picks,
    among those lines, the one that runs straight wherever nothing bends it. With ℓ = 0 the
    peak curvature is the least of any line: v² times it bounds
    from below the lateral acceleration any car needs to pass at v.

    Parameters
    ----------
    passages : sequence of Passage
    start, end : float
        First and last x of the line [m]; it starts straight (y = y' = 0).
    straight_until : float, optional
        The line is y = 0 from ``start`` up to this x [m]: the approach, where a car arrives
        straight (a line free to swing there would ask a car starting at the test's entry
        to have begun its manoeuvre before it).
    ramp_length : float
        ℓ [m] (default :data:`RAMP_LENGTH`).
    step : float
        Grid spacing [m].

    Returns
    -------
    (x, y) on the grid [m].

    Raises
    ------
    ParameterError
        When the passages cannot all be met.
    """
    approach = start if straight_until is None else float(straight_until)
    ramp = nonnegative_argument("ramp_length", ramp_length, "m")
    return _solve_line(tuple(passages), float(start), float(end), approach, ramp, float(step))


@functools.lru_cache(maxsize=32)
def _solve_line(passages: tuple[Passage, ...], start: float, end: float, approach: float,
                ramp: float, step: float):
    """:func:`smoothest_line`, solved once per layout (0.4–0.6 s); read-only arrays."""
    grid = np.arange(start, end + step / 2, step)
    n = grid.size
    second = sparse.diags([1.0, -2.0, 1.0], [0, 1, 2], shape=(n - 2, n), format="csr") / step**2
    third = (second[1:] - second[:-1]) / step
    # variables: y (n), peak curvature t, peak curvature change u, |curvature| w (n - 2)
    m = n - 2
    peak = sparse.csr_matrix(np.c_[np.ones(m), np.zeros(m)])
    change = sparse.csr_matrix(np.c_[np.zeros(m - 1), np.ones(m - 1)])
    size = sparse.identity(m, format="csr")
    rows = sparse.vstack([
        sparse.hstack([second, -peak, sparse.csr_matrix((m, m))]),
        sparse.hstack([-second, -peak, sparse.csr_matrix((m, m))]),
        sparse.hstack([third, -change, sparse.csr_matrix((m - 1, m))]),
        sparse.hstack([-third, -change, sparse.csr_matrix((m - 1, m))]),
        sparse.hstack([second, sparse.csr_matrix((m, 2)), -size]),
        sparse.hstack([-second, sparse.csr_matrix((m, 2)), -size]),
    ]).tocsc()
    low, high = np.full(n, -np.inf), np.full(n, np.inf)
    straight = np.r_[np.flatnonzero(grid <= approach + step / 2), 0, 1]
    low[straight] = high[straight] = 0.0
    for passage in passages:
        if passage.to is None:
            k = [int(np.argmin(np.abs(grid - passage.x)))]
        else:
            k = np.flatnonzero((grid >= passage.x - step / 2) & (grid <= passage.to + step / 2))
        low[k], high[k] = np.maximum(low[k], passage.low), np.minimum(high[k], passage.high)
        if np.any(low[k] > high[k]):
            raise ParameterError(f"no line passes every station: at x = {passage.x} m it "
                                 f"must lie in [{passage.low}, {passage.high}] m and also "
                                 f"on the straight (y = 0) or another passage")
    bounds = [*zip(np.where(np.isfinite(low), low, None), np.where(np.isfinite(high), high,
                                                                  None), strict=True),
              (0.0, None), (0.0, None), *[(0.0, None)] * m]
    cost = np.r_[np.zeros(n), 1.0, ramp, np.full(m, TURNING_WEIGHT * step)]
    solution = linprog(cost, A_ub=rows, b_ub=np.zeros(rows.shape[0]), bounds=bounds,
                       method="highs")
    if solution.status != 0:
        raise ParameterError(f"no line passes every station: {solution.message}")
    y = solution.x[:n].copy()
    grid.flags.writeable = y.flags.writeable = False
    return grid, y


def _resampled(grid: np.ndarray, y: np.ndarray, cones, name: str) -> Path:
    """The line every :data:`PATH_SPACING` through a cubic spline of the programme's points."""
    x = np.arange(grid[0], grid[-1] + PATH_SPACING / 2, PATH_SPACING)
    return Path(x, CubicSpline(grid, y)(x), np.asarray(cones, dtype=float).reshape(-1, 2), name)


def _lane_path(sections, offsets, widths, name, vehicle_width, clearance, run_out,
               ramp_length: float = RAMP_LENGTH) -> Path:
    """Lanes at the even sections, cone pairs at both ends of each (the gates). The line is
    the smoothest one whose car, ``vehicle_width`` wide, stays ``clearance`` inside each lane
    over its whole length (the exit lane through the run-out)."""
    boundaries = np.concatenate([[0.0], np.cumsum(sections)])
    end = boundaries[-1] + run_out
    cones, passages = [], []
    for k in range(0, len(sections), 2):
        half = widths[k // 2] / 2
        room = half - vehicle_width / 2 - clearance
        if room < 0:
            raise ParameterError(f"a {vehicle_width} m wide car cannot clear the cones of a "
                                 f"{2 * half:.3g} m lane by {clearance} m")
        for gate_x in (boundaries[k], boundaries[k + 1]):
            cones += [(gate_x, offsets[k] + half), (gate_x, offsets[k] - half)]
        last = end if k == len(sections) - 1 else boundaries[k + 1]
        passages.append(Passage(float(boundaries[k]), offsets[k] - room, offsets[k] + room,
                                to=float(last)))
    return _resampled(*smoothest_line(passages, -run_out, end, straight_until=0.0,
                                      ramp_length=ramp_length), cones, name)


def double_lane_change_path(vehicle_width: float = 1.8, offset: float = DLC_OFFSET,
                            run_out: float = 40.0, clearance: float = CLEARANCE) -> Path:
    """ISO 3888-1 double lane change: a left lane change by ``offset`` and back.

    Lane widths 1.1 b + 0.25, 1.2 b + 0.25 and 1.3 b + 0.25 m with the vehicle width b; cones
    at both ends of each lane. The path is the smoothest line (:func:`smoothest_line`) whose
    car stays ``clearance`` [m] inside each lane: peak curvature 0.0080 1/m (4.0 m/s² at
    80 km/h), where the lane centres joined by cosines over the transitions need 0.028 1/m.

    Parameters
    ----------
    vehicle_width : float
        The car's width b [m].
    offset : float
        Lateral offset of the middle lane [m].
    run_out : float
        Straight after the last lane [m].
    clearance : float
        Room kept between the car's side and a cone [m].
    """
    b = positive_argument("vehicle_width", vehicle_width, "m")
    widths = (1.1 * b + 0.25, 1.2 * b + 0.25, 1.3 * b + 0.25)
    offsets = (0.0, 0.0, offset, offset, 0.0)
    return _lane_path(DLC_SECTIONS, offsets, widths, "iso3888_1_double_lane_change", b,
                      nonnegative_argument("clearance", clearance, "m"), run_out)


def obstacle_avoidance_path(vehicle_width: float = 1.8, run_out: float = 40.0,
                            clearance: float = CLEARANCE,
                            ramp_length: float = RAMP_LENGTH) -> Path:
    """ISO 3888-2 obstacle avoidance (moose test): left by the side-lane offset and back.

    Widths 1.1 b + 0.25 m (entry), b + 1 m (side lane), 1.3 b + 0.25 m but >= 3 m (exit); the
    side lane is offset by the entry width + 1 m. The path is the smoothest line whose car
    stays ``clearance`` [m] inside each lane: peak curvature 0.031 1/m, 7.2 m/s² at 55 km/h
    and 15.2 m/s² at the standard's 80 km/h. No line at all needs less than 0.0214 1/m (no
    clearance, curvature free to step): 10.5 m/s² at 80 km/h.

    Parameters
    ----------
    vehicle_width : float
        The car's width b [m].
    run_out : float
        Straight after the exit lane [m].
    clearance : float
        Room kept between the car's side and a cone [m].
    ramp_length : float
        Length over which the line's curvature ramps in and out [m].
    """
    b = positive_argument("vehicle_width", vehicle_width, "m")
    entry = 1.1 * b + 0.25
    widths = (entry, b + 1.0, max(1.3 * b + 0.25, 3.0))
    side = entry / 2 + 1.0 + widths[1] / 2
    offsets = (0.0, 0.0, side, side, 0.0)
    return _lane_path(OBSTACLE_SECTIONS, offsets, widths, "iso3888_2_obstacle_avoidance", b,
                      nonnegative_argument("clearance", clearance, "m"), run_out, ramp_length)


def slalom_path(cones: int = SLALOM_CONES, spacing: float = SLALOM_SPACING,
                vehicle_width: float = 1.8, clearance: float = CLEARANCE,
                run_in: float = 40.0) -> Path:
    """Slalom through ``cones`` cones in a line ``spacing`` apart, the first passed on the left.

    The 18 m pylon slalom: 9 cones 18 m apart, timed from 6 m before the first cone to 6 m
    after the last, entered at 60 km/h (Laboratorio Automotriz, "Prueba de slalom", 2010). The
    path is the smoothest line (:func:`smoothest_line`) whose car, ``vehicle_width`` wide,
    clears every cone by ``clearance`` [m]: peak curvature 0.026 1/m for the 1.8 m car
    (7.3 m/s² at 60 km/h), where a sine through the same points needs 0.032 1/m. After the
    last cone the line swings out once and comes back within the cones' band.

    Parameters
    ----------
    cones : int
        Number of cones.
    spacing : float
        Distance between cones [m].
    vehicle_width : float
        The car's width [m].
    clearance : float
        Room kept between the car's side and a cone [m].
    run_in : float
        Straight before the first cone [m].
    """
    count = int(positive_argument("cones", cones, ""))
    spacing = positive_argument("spacing", spacing, "m")
    b = positive_argument("vehicle_width", vehicle_width, "m")
    reach = b / 2 + nonnegative_argument("clearance", clearance, "m")
    cone_x = run_in + spacing * np.arange(count)
    passages = [Passage(x, reach, math.inf) if i % 2 == 0 else Passage(x, -math.inf, -reach)
                for i, x in enumerate(cone_x)]
    end = float(cone_x[-1] + run_in)
    passages.append(Passage(float(cone_x[-1] + spacing), -reach, reach, to=end))  # back in line
    line = smoothest_line(passages, 0.0, end, straight_until=run_in - spacing)
    return _resampled(*line, np.column_stack([cone_x, np.zeros(count)]), "slalom")


def circle(radius: float, laps: float = 3.0) -> Path:
    """Left-hand circle of ``radius`` [m] starting at the origin heading along x (ISO 4138).

    Parameters
    ----------
    radius : float
        Radius [m].
    laps : float
        Laps of the path.
    """
    radius = positive_argument("radius", radius, "m")
    angle = np.arange(0.0, 2 * np.pi * laps, PATH_SPACING / radius)
    return Path(radius * np.sin(angle), radius * (1 - np.cos(angle)), np.zeros((0, 2)),
                f"circle_R{radius:g}")
