"""Torque vectoring on the sedan: the FMVSS 126 sine with dwell at 270° without it and with
front- and rear-axle vectoring (yaw rate against the reference, the wheel torques, the moment
asked and achieved), and the ISO 4138 understeer balance moved to targets. Saves two PNGs and
prints the measured understeer gradients.

Run:  python examples/torque_vectoring.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np
from matplotlib.figure import Figure

from controllers.chassis import TorqueVectoring
from vdc import simulate
from vdc.maneuvers.fmvss126 import sine_with_dwell_test
from vdc.plants import PlanarVehicle
from vdc.plots.figures import label_time_axes, save_figures
from vdc.scenarios import Scenario
from vdc.scenarios import run as run_scenario
from vdc.scenarios.builtin_suite import BUILTIN_TABLES
from vdc.scenarios.spec import parse_spec

TARGETS = (0.5, 1.0, 2.5)
"""[deg/g] the understeer gradients aimed at in the constant-radius runs."""
SETTLED = 5.0
"""[s] the constant-radius car is on the circle after this (as the metric reads it)."""
AVERAGED = 1.0
"""[s] each point drawn is the mean over this long (the preview driver's steer ripples)."""


def sine_with_dwell_figure(runs: dict) -> Figure:
    figure = Figure(figsize=(12, 8), layout="constrained")
    axes = figure.subplots(2, 2, sharex=True)
    for name, run in runs.items():
        line, = axes[0, 0].plot(run.time, np.degrees(run["yaw_rate"]), label=name)
        if "tv_yaw_rate_reference" in run:
            axes[0, 0].plot(run.time, np.degrees(run["tv_yaw_rate_reference"]), linestyle="--",
                            color=line.get_color(), label=f"{name}: r_d")
            axes[1, 1].plot(run.time, run["tv_yaw_moment_request"] / 1000, linestyle="--",
                            color=line.get_color(), label=f"{name}: asked")
            axes[1, 1].plot(run.time, run["tv_yaw_moment"] / 1000, color=line.get_color(),
                            label=f"{name}: achieved")
        axes[0, 1].plot(run.time, np.degrees(run["side_slip"]), label=name)
        axle = "f" if "front" in name else "r"
        if "tv_yaw_moment" in run:
            axes[1, 0].plot(run.time, run[f"drive_torque_{axle}l"] / 1000, color=line.get_color(),
                            label=f"{name}: left")
            axes[1, 0].plot(run.time, run[f"drive_torque_{axle}r"] / 1000, linestyle=":",
                            color=line.get_color(), label=f"{name}: right")
    label_time_axes(axes, ["yaw rate [deg/s]", "side slip β [deg]", "wheel torque [kN m]",
                           "yaw moment [kN m]"],
                    ["yaw rate and the reference", "side slip", "the split (left, right)",
                     "the yaw moment asked and achieved"])
    figure.suptitle("FMVSS 126 sine with dwell at 270°, 80 km/h, no braking")
    return figure


def _block_means(values: np.ndarray, block: int) -> np.ndarray:
    """Means over consecutive blocks of ``block`` samples (the driver's ripple averaged)."""
    whole = values.size // block * block
    return values[:whole].reshape(-1, block).mean(axis=1)


def balance_figure(runs: dict, wheelbase: float) -> Figure:
    """δ − L/R against a_y: the slope is the understeer gradient."""
    figure = Figure(figsize=(8, 5.5), layout="constrained")
    axis = figure.subplots()
    for name, run in runs.items():
        settled = run.time >= SETTLED  # past the entry onto the circle
        excess = run["steer_front"] - wheelbase * run["yaw_rate"] / np.maximum(run["vx"], 1.0)
        block = round(AVERAGED / (run.time[1] - run.time[0]))
        ay, excess = (_block_means(signal[settled], block) for signal in (
            run["lateral_acceleration"], excess))
        axis.plot(ay / 9.81, np.degrees(excess), label=name)
    axis.set_xlabel("lateral acceleration [g]")
    axis.set_ylabel("steer beyond Ackermann δ − L r / v_x [deg]")
    axis.set_title("ISO 4138 constant radius 100 m: the understeer balance")
    axis.grid(True, alpha=0.3)
    axis.legend(fontsize="small")
    return figure


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out")
    parser.add_argument("--quick", action="store_true", help="one constant-radius target")
    arguments = parser.parse_args()
    car = PlanarVehicle()
    design = car.bicycle_parameters()
    test = sine_with_dwell_test(car.vehicle, 270.0, 80.0, None)
    runs = {"no control": simulate(car, None, test)}
    for axle in ("front", "rear"):
        runs[f"{axle}-axle vectoring"] = simulate(
            car, {"tv": TorqueVectoring(vehicle=design, axle=axle)}, test)
    circle = {"no control": run_scenario("constant_radius")}
    table = BUILTIN_TABLES["constant_radius_torque_vectoring"]
    for target in TARGETS[1:2] if arguments.quick else TARGETS:
        aimed = {**table, "controllers": {**table["controllers"], "tv": {
            **table["controllers"]["tv"], "understeer_gradient_deg_per_g": target}}}
        name = f"aiming at {target:g} deg/g"
        circle[name] = Scenario(parse_spec(aimed, "example")).run()
    print(f"{'constant radius':<24}{'understeer gradient [deg/g]':>30}")
    for name, result in circle.items():
        print(f"{name:<24}{result.values['understeer_gradient_deg_per_g']:>30.3f}")
    balance = {name: result.runs["run"] for name, result in circle.items()}
    paths = save_figures({"tv_sine_with_dwell.png": sine_with_dwell_figure(runs),
                          "tv_understeer_balance.png": balance_figure(balance,
                                                                      design.wheelbase)},
                         arguments.out)
    for path in paths:
        print(path)


if __name__ == "__main__":
    main()
