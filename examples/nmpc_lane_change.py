"""Nonlinear MPC steering the nonlinear bicycle (Magic Formula tyres) through a lane change.

The same NMPC (N = 20 at 50 ms, steer bound ±0.06 rad) solved three ways: real-time iteration
(one SQP step per sample), SQP to convergence and IPOPT. Prints the tracking error, the
difference to the converged closed loop and the median solve time of each; saves the lateral
position, the steer angle and the solve times.

Run:  python examples/nmpc_lane_change.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np
from matplotlib.figure import Figure
from tqdm.auto import tqdm

from controllers import NonlinearMPC
from vdc import simulate
from vdc.maneuvers import Maneuver
from vdc.plants import NonlinearBicycle
from vdc.plots.figures import save_figures

SPEED = 25.0
LANE = 3.5


def lane_change(times: np.ndarray) -> dict[str, np.ndarray]:
    """3.5 m to the left within 1.5 s from t = 0.3 s (a smoothstep)."""
    s = np.clip((times - 0.3) / 1.5, 0.0, 1.0)
    return {"y_position": LANE * s * s * (3 - 2 * s)}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder")
    parser.add_argument("--quick", action="store_true", help="RTI and SQP only (tests)")
    arguments = parser.parse_args(argv)
    plant = NonlinearBicycle()
    solvers = ("rti", "sqp") if arguments.quick else ("rti", "sqp", "ipopt")
    runs, logs = {}, {}
    for solver in tqdm(solvers, desc="solvers", disable=None, leave=False):
        mpc = NonlinearMPC(plant, 0.05, 20, ("steer_front",),
                           {"y_position": 1.0, "yaw_angle": 10.0, "vy": 0.1, "yaw_rate": 1.0},
                           {"steer_front": 1.0}, input_bounds={"steer_front": (-0.06, 0.06)},
                           solver=solver, reference_trajectory=lane_change)
        runs[solver] = simulate(plant, {"nmpc": mpc}, Maneuver("lane_change", {}, 3.0, SPEED))
        logs[solver] = mpc.log

    figure = Figure(figsize=(10, 7), layout="constrained")
    lateral, steer, timing = figure.subplots(3, 1)
    reference = lane_change(runs["sqp"].time)["y_position"]
    lateral.plot(runs["sqp"]["x_position"], reference, "k--", label="reference")
    for solver, run in runs.items():
        lateral.plot(run["x_position"], run["y_position"], label=solver)
        steer.plot(run.time, np.degrees(run["steer_front"]), label=solver)
        timing.plot([r.time for r in logs[solver]],
                    [r.solve_time * 1e3 for r in logs[solver]], ".", label=solver)
    lateral.set_xlabel("x [m]")
    lateral.set_ylabel("y [m]")
    steer.set_xlabel("time [s]")
    steer.set_ylabel("road-wheel steer [deg]")
    timing.set_xlabel("time [s]")
    timing.set_ylabel("solve time [ms]")
    timing.set_yscale("log")
    for axis in (lateral, steer, timing):
        axis.grid(True, alpha=0.3)
        axis.legend()

    print(f"{'solver':<8}{'max |y - y_ref| [m]':>21}{'max |Δy| to SQP [m]':>21}"
          f"{'median solve [ms]':>19}")
    for solver, run in runs.items():
        tracking = np.max(np.abs(run["y_position"] - lane_change(run.time)["y_position"]))
        difference = np.max(np.abs(run["y_position"] - runs["sqp"]["y_position"]))
        median = np.median([r.solve_time for r in logs[solver]]) * 1e3
        print(f"{solver:<8}{tracking:>21.3f}{difference:>21.2e}{median:>19.2f}")
    for path in save_figures({"nmpc_lane_change.png": figure}, arguments.out, dpi=110):
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
