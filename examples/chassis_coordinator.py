"""The chassis coordinator in the FMVSS 126 sine with dwell at 270°: the yaw rate against its
reference and each actuator's share of the yaw moment over time (vectoring on weak motors,
rear steer, brakes), and what each was commanded. Saves one PNG and prints the shares.

Run:  python examples/chassis_coordinator.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np
from matplotlib.figure import Figure

from controllers.chassis import ChassisCoordinator
from vdc import simulate
from vdc.maneuvers.fmvss126 import sine_with_dwell_test
from vdc.plants import HydraulicBrake, PlanarVehicle, series
from vdc.plots.figures import label_time_axes, save_figures

WEAK_MOTORS = 300.0
"""[N m] at the wheel: too weak to hold the manoeuvre alone, so the brakes help."""
QUICK_END = 3.5
"""[s] where ``--quick`` stops (the steer has ended at 2.3 s)."""
SHARES = {"coordinator_moment_vectoring": "vectoring",
          "coordinator_moment_rear_steer": "rear steer",
          "coordinator_moment_brakes": "brakes"}


def coordinator_figure(run) -> Figure:
    figure = Figure(figsize=(12, 8), layout="constrained")
    axes = figure.subplots(2, 2, sharex=True)
    axes[0, 0].plot(run.time, np.degrees(run["yaw_rate"]), label="yaw rate")
    axes[0, 0].plot(run.time, np.degrees(run["coordinator_yaw_rate_reference"]),
                    linestyle="--", label="reference r_d")
    axes[0, 1].plot(run.time, run["coordinator_yaw_moment"] / 1000, color="black",
                    linewidth=0.8, label="wanted")
    axes[0, 1].stackplot(run.time, *(run[name] / 1000 for name in SHARES),
                         labels=list(SHARES.values()), alpha=0.7)
    for wheel in ("fl", "fr"):
        axes[1, 0].plot(run.time, run[f"drive_torque_{wheel}"], label=f"motor {wheel}")
    axes[1, 0].plot(run.time, np.degrees(run["steer_rear"]) * 100, label="rear steer × 100 [deg]")
    for wheel in ("fl", "fr", "rl", "rr"):
        axes[1, 1].plot(run.time, run[f"brake_pressure_{wheel}"] / 1e5, label=wheel)
    label_time_axes(axes, ["yaw rate [deg/s]", "yaw moment [kN m]", "[N m], [deg × 100]",
                           "brake pressure [bar]"],
                    ["yaw rate", "each actuator's share of the yaw moment",
                     "vectoring and rear steer", "brakes"])
    figure.suptitle(f"FMVSS 126 sine with dwell at 270°, 80 km/h: the coordinator on "
                    f"{WEAK_MOTORS:g} N m motors")
    return figure


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out")
    parser.add_argument("--quick", action="store_true",
                        help=f"stop at {QUICK_END:g} s, the yaw rate settled")
    arguments = parser.parse_args()
    car = PlanarVehicle(rear_steer=True)
    plant = series(HydraulicBrake(), car)
    test = sine_with_dwell_test(car.vehicle, 270.0, 80.0, None)
    coordinator = ChassisCoordinator(vehicle=car.bicycle_parameters(),
                                     max_motor_torque=WEAK_MOTORS)
    run = simulate(plant, {"coordinator": coordinator}, test,
                   t_final=QUICK_END if arguments.quick else None)
    step = run.time[1] - run.time[0]
    print(f"{'actuator':<12}{'∫|M_z| dt [kN m s]':>20}{'peak |M_z| [kN m]':>20}")
    for name, label in SHARES.items():
        print(f"{label:<12}{np.sum(np.abs(run[name])) * step / 1000:>20.2f}"
              f"{np.abs(run[name]).max() / 1000:>20.2f}")
    for path in save_figures({"coordinator_sine_with_dwell.png": coordinator_figure(run)},
                             arguments.out):
        print(path)


if __name__ == "__main__":
    main()
