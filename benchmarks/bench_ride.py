"""Benchmark: one step of the predictive active suspension with road preview (N = 30, quarter
car, OSQP) beside one step of the H2 state feedback, timed inside closed loops over the bump
that drives a 2 kN LQR into its bump stop (the scenario bump_mpc_preview), median and p99.

Run:  python benchmarks/bench_ride.py [--repeats 3]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from bench_mpc import median_rows
from report import Row, print_rows

from controllers.ride.h2_suspension import h2_suspension
from controllers.ride.road_preview import RoadPreview
from controllers.ride.suspension_mpc import suspension_mpc
from vdc import simulate
from vdc.maneuvers.roads import RoadProfile, bump, wheel_road_inputs
from vdc.params import QuarterCarParams
from vdc.plants import QuarterCar

SPEED, DT, HORIZON, DURATION = 10.0, 0.005, 30, 1.5


class Timed:
    """Wraps a controller and records the wall time of each ``step``."""

    def __init__(self, controller) -> None:
        self.controller, self.times = controller, []
        self.dt, self.output_names = controller.dt, controller.output_names
        self.published_names = getattr(controller, "published_names", ())

    def reset(self) -> None:
        self.controller.reset()

    def step(self, t, y, r):
        start = time.perf_counter()
        values = self.controller.step(t, y, r)
        self.times.append(time.perf_counter() - start)
        return values


def _road() -> RoadProfile:
    shape = bump(height=0.08, length=2.0, position=5.0)
    return RoadProfile(np.concatenate([[0.0], shape.distance, [60.0]]),
                       np.concatenate([[0.0], shape.height, [0.0]]))


def step_times(make, repeats: int) -> np.ndarray:
    """Per-step wall times [s] of ``make()`` over ``repeats`` closed-loop runs over the bump."""
    road = _road()
    inputs = wheel_road_inputs(road, SPEED, 0.0, corners=("",))
    plant, times = QuarterCar(params=QuarterCarParams()), []
    for _ in range(repeats):
        timed = Timed(make(road))
        simulate(plant, {"active": timed}, inputs, DURATION, fused=False)
        times += timed.times[5:]  # the first steps build OSQP's factorisation
    return np.array(times)


def measure(repeats: int = 3) -> list[Row]:
    params = QuarterCarParams()
    cases = {
        "MPC with preview, N = 30 (OSQP, condensed)": lambda road: suspension_mpc(
            params, dt=DT, horizon=HORIZON, preview=RoadPreview(road, SPEED, DT, HORIZON * DT)),
        "MPC without preview, N = 30": lambda road: suspension_mpc(params, dt=DT,
                                                                   horizon=HORIZON),
        "H2 state feedback (Python step)": lambda road: h2_suspension(params).controller(
            dt=DT, max_force=2000.0),
    }
    return median_rows("active suspension, quarter car, per controller step",
                       [(label, step_times(make, repeats)) for label, make in cases.items()],
                       next(iter(cases)))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    print_rows(measure(parser.parse_args().repeats))


if __name__ == "__main__":
    main()
