"""The cone tests with the lecture's 20 m preview driver: ISO 3888-1 double lane change at
80 km/h, the 18 m slalom at 60 km/h and the ISO 3888-2 moose test at 55 km/h (the default
sedan's grip rules out the standard's 80 km/h). Prints cones hit, path deviation and peak
lateral acceleration, and saves the car's track over the cones.

Run:  python examples/cone_tests.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np
from matplotlib.figure import Figure
from tqdm.auto import tqdm

from vdc import simulate
from vdc.maneuvers import double_lane_change, obstacle_avoidance, slalom
from vdc.maneuvers.driver import PreviewDriver, SpeedDriver
from vdc.metrics import cone_hits, path_deviation
from vdc.plants import PlanarVehicle
from vdc.plots.figures import save_figures

TESTS = {
    "ISO 3888-1 double lane change, 80 km/h": lambda: double_lane_change(80.0),
    "18 m slalom, 60 km/h": lambda: slalom(60.0),
    "ISO 3888-2 moose test, 55 km/h": lambda: obstacle_avoidance(55.0),
}
CAR_LENGTH, CAR_WIDTH = 4.7, 1.8
"""[m] The car's rectangle, as the cone check uses it."""
STRETCH = 3.0
"""Lateral scale of the plots against the longitudinal one (the tests are long and narrow)."""
BODY_EVERY = 0.2
"""[s] Time between the drawn outlines of the car."""


def car_outline(x: float, y: float, heading: float) -> np.ndarray:
    """The corners of the car's rectangle at a pose (closed polygon, 5 × 2) [m]."""
    corners = np.array([[1, 1], [1, -1], [-1, -1], [-1, 1], [1, 1]]) * [CAR_LENGTH / 2,
                                                                         CAR_WIDTH / 2]
    turn = np.array([[np.cos(heading), -np.sin(heading)], [np.sin(heading), np.cos(heading)]])
    return corners @ turn.T + [x, y]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="folder for the figure")
    parser.add_argument("--quick", action="store_true", help="the first test only (tests)")
    arguments = parser.parse_args()
    tests = dict(list(TESTS.items())[:1]) if arguments.quick else TESTS
    plant = PlanarVehicle()
    figure = Figure(figsize=(11, 2.9 * len(tests) + 0.5), layout="constrained")
    axes = np.atleast_1d(figure.subplots(len(tests), 1))
    print(f"{'test':<42}{'cones hit':>10}{'deviation [m]':>15}{'max a_y [m/s²]':>16}")
    for ax, (label, make) in zip(axes, tqdm(tests.items(), desc="tests", disable=None,
                                            leave=False), strict=True):
        test = make()
        driver = PreviewDriver(test.path, plant.vehicle)
        run = simulate(plant, {"driver": driver, "speed": SpeedDriver()}, test)
        x, y, heading = run["x_position"], run["y_position"], run["yaw_angle"]
        hits = cone_hits(x, y, heading, test.path.cones, CAR_LENGTH, CAR_WIDTH)
        deviation = path_deviation(x, y, test.path)[0]
        peak = np.abs(run["lateral_acceleration"]).max()
        print(f"{label:<42}{hits:>10d}{deviation:>15.3f}{peak:>16.2f}")
        ax.plot(test.path.x, test.path.y, color="0.6", lw=1, ls="--", label="path")
        ax.plot(x, y, color="C0", lw=1.5, label="car (centre of gravity)")
        step = round(BODY_EVERY / (run.time[1] - run.time[0]))
        for k in range(0, x.size, step):
            outline = car_outline(x[k], y[k], heading[k])
            ax.plot(outline[:, 0], outline[:, 1], color="C0", lw=0.5, alpha=0.5)
        ax.plot(test.path.cones[:, 0], test.path.cones[:, 1], "^", color="C1", label="cones")
        ax.set_title(f"{label}: {hits} cones hit, peak a_y {peak:.1f} m/s²")
        ax.set_xlim(test.path.cones[:, 0].min() - 15, test.path.cones[:, 0].max() + 15)
        shown = (x > test.path.cones[:, 0].min() - 15) & (x < test.path.cones[:, 0].max() + 15)
        ax.set_ylim(min(test.path.cones[:, 1].min(), y[shown].min()) - 1.5,
                    max(test.path.cones[:, 1].max(), y[shown].max()) + 1.5)
        ax.set_aspect(STRETCH)
        ax.set_ylabel(f"y (stretched ×{STRETCH:g}) [m]")
        ax.set_xlabel("x [m]")
        ax.grid(True, alpha=0.3)
    axes[-1].legend(loc="upper center", bbox_to_anchor=(0.5, -0.35), ncol=3, fontsize=9)
    for path in save_figures({"cone_tests.png": figure}, arguments.out, dpi=100):
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
