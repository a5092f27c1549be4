"""Cone tests as their sources lay them out, driven by the 20 m preview driver of the lecture
(slide 140): the smoothest line through the cones, no cone hit at the standard speeds, and the
speed a car's grip rules out."""

from __future__ import annotations

import math

import numpy as np
import pytest
from quoted_numbers import check_quoted

from vdc import simulate
from vdc.conventions import GRAVITY
from vdc.errors import ParameterError
from vdc.maneuvers import double_lane_change, obstacle_avoidance, slalom
from vdc.maneuvers.driver import PREVIEW_DISTANCE, PreviewDriver, SpeedDriver
from vdc.maneuvers.paths import (
    Passage,
    circle,
    double_lane_change_path,
    obstacle_avoidance_path,
    slalom_path,
    smoothest_line,
)
from vdc.metrics import cone_hits, path_deviation
from vdc.plants import PlanarVehicle

KPH = 1 / 3.6
CAR_WIDTH = 1.8
"""[m] The width the paths are laid out for and the cone check uses."""


def _drive(test):
    plant = PlanarVehicle()
    driver = PreviewDriver(test.path, plant.vehicle)
    assert driver.preview_distance == PREVIEW_DISTANCE == 20.0
    run = simulate(plant, {"driver": driver, "speed": SpeedDriver()}, test)
    assert run["x_position"][-1] > test.path.cones[:, 0].max()  # drove past every cone
    return run


def _hits(run, test) -> int:
    return cone_hits(run["x_position"], run["y_position"], run["yaw_angle"], test.path.cones,
                     width=CAR_WIDTH)


@pytest.mark.parametrize(("test", "speed_kph"), [
    (double_lane_change, 80.0),  # ISO 3888-1, nominal speed
    (double_lane_change, 60.0),
    (slalom, 60.0),               # the 18 m slalom's entry speed
    (slalom, 50.0),
    (obstacle_avoidance, 55.0),   # ISO 3888-2 below its 80 km/h: see the grip bound below
])
def test_the_preview_driver_hits_no_cone(test, speed_kph):
    maneuver = test(speed_kph)
    run = _drive(maneuver)
    assert _hits(run, maneuver) == 0
    assert path_deviation(run["x_position"], run["y_position"], maneuver.path)[0] < 0.2


def test_the_slalom_is_laid_out_as_its_source():
    """9 cones 18 m apart in a line, passed on alternate sides with the car's side clear."""
    path = slalom_path()
    assert path.cones.shape == (9, 2)
    assert np.allclose(np.diff(path.cones[:, 0]), 18.0) and np.all(path.cones[:, 1] == 0.0)
    beside = np.interp(path.cones[:, 0], path.x, path.y)
    sides = np.where(np.arange(9) % 2 == 0, 1.0, -1.0)
    assert np.all(sides * beside >= CAR_WIDTH / 2 + 0.15 - 1e-9)


@pytest.mark.parametrize("make", [double_lane_change_path, obstacle_avoidance_path,
                                  slalom_path])
def test_a_car_on_the_path_clears_every_cone(make):
    path = make()
    assert cone_hits(path.x, path.y, path.heading, path.cones, width=CAR_WIDTH) == 0


def test_the_smoothest_line_has_the_closed_form_peak_curvature():
    """To reach y >= A at x = 0 from a straight line at x = −D (the end free) the least peak
    curvature is 2 A / D²: one arc of constant curvature, y = κ (x + D)² / 2."""
    height, run = 1.0, 10.0
    x, y = smoothest_line([Passage(0.0, height, math.inf)], -run, run, ramp_length=0.0)
    curvature = np.diff(y, 2) / (x[1] - x[0]) ** 2
    arc = (x[1:-1] > -run + 0.5) & (x[1:-1] < -0.5)
    assert np.allclose(curvature[arc], 2 * height / run**2, rtol=0.03)
    assert y[np.argmin(np.abs(x))] >= height - 1e-9
    assert np.allclose(curvature[x[1:-1] > 0.5], 0.0, atol=1e-9)  # straight past the passage


def test_impossible_passages_are_named():
    with pytest.raises(ParameterError, match="no line passes every station"):
        smoothest_line([Passage(0.0, 1.0, 2.0)], -1.0, 1.0, straight_until=0.5)
    with pytest.raises(ParameterError, match="cannot clear the cones"):
        double_lane_change_path(clearance=0.5)


def test_a_circle_path_has_the_curvature_of_its_radius():
    path = circle(50.0, laps=1.0)
    assert np.allclose(path.curvature[5:-5], 1 / 50.0, rtol=1e-3)


def test_the_moose_test_at_80_kph_needs_more_grip_than_the_car_has():
    """No line at all passes ISO 3888-2 at 80 km/h below 10.5 m/s² (its lanes written out
    here: 12 / 13.5 / 11 / 12.5 / 12 m, widths 1.1 b + 0.25, b + 1, max(1.3 b + 0.25, 3) m,
    the side lane 1 m beside the entry lane; no clearance, curvature free to step); the car's
    lateral acceleration cannot exceed Σ max F_y / m at its static loads (peak forces are
    concave in the load), 9.0 m/s²."""
    b = CAR_WIDTH
    entry, side, leave = 1.1 * b + 0.25, b + 1.0, max(1.3 * b + 0.25, 3.0)
    offset = entry / 2 + 1.0 + side / 2
    lanes = [(0.0, 12.0, 0.0, entry), (25.5, 36.5, offset, side), (49.0, 61.0, 0.0, leave)]
    passages = [Passage(start, centre - (width - b) / 2, centre + (width - b) / 2, to=end)
                for start, end, centre, width in lanes]
    x, y = smoothest_line(passages, -40.0, 101.0, straight_until=0.0, ramp_length=0.0)
    least = float(np.max(np.abs(np.diff(y, 2))) / (x[1] - x[0]) ** 2) * (80 * KPH) ** 2
    plant = PlanarVehicle()
    v = plant.vehicle
    alpha = np.linspace(0.0, 0.4, 4001)
    peak = sum(2 * float(np.max(tire.forces(0.0, alpha, load / 2).Fy))
               for tire, load in ((plant.tire, v.static_load_front),
                                  (plant.rear_tire, v.static_load_rear)))
    grip = peak / v.mass
    assert least == pytest.approx(10.55, abs=0.05)
    check_quoted("cone_paths.moose_least_any_line", least)
    assert grip == pytest.approx(9.0, abs=0.05)
    assert grip < least < GRAVITY * 1.1


QUOTED_PATHS = {
    "double_lane_change": (double_lane_change_path, 80.0, "cone_paths.lane_change_curvature",
                           "cone_paths.lane_change_needs"),
    "slalom": (slalom_path, 60.0, "cone_paths.slalom_curvature", "cone_paths.slalom_needs"),
    "moose": (obstacle_avoidance_path, 55.0, "cone_paths.moose_curvature",
              "cone_paths.moose_needs"),
}
"""Path → (its function, the speed [km/h] docs/simulation.md quotes, the keys of its peak
curvature [1/m] and of the lateral acceleration it needs there [m/s²])."""


def test_the_peak_curvatures_of_the_docs_are_the_paths():
    for make, speed_kph, curvature_key, needs_key in QUOTED_PATHS.values():
        peak = float(np.max(np.abs(make(vehicle_width=CAR_WIDTH).curvature)))
        check_quoted(curvature_key, peak)
        check_quoted(needs_key, peak * (speed_kph * KPH) ** 2)
    moose = float(np.max(np.abs(obstacle_avoidance_path(vehicle_width=CAR_WIDTH).curvature)))
    check_quoted("cone_paths.moose_needs_at_80", moose * (80 * KPH) ** 2)
