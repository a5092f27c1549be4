"""Active rear-wheel steering on the Magic Formula sedan: the ISO 7401 step steer at 80 km/h
without it, with rear steer alone and with the front-steer overlay, and the feed-forward's
speed schedule. Saves two PNGs and prints the peak side slip and the steady yaw rate of each.

Run:  python examples/rear_wheel_steering.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse
import math

import numpy as np
from matplotlib.figure import Figure

from controllers.chassis import RearWheelSteering, zero_side_slip_ratio
from vdc import simulate
from vdc.cornering import side_slip_gain
from vdc.maneuvers import step_steer
from vdc.plants import PlanarVehicle
from vdc.plots.figures import label_time_axes, save_figures

KPH = 1 / 3.6
SETTLED = 3.0
"""[s] the yaw rate has settled after this (the steer ramp ends at 0.56 s)."""
QUICK = (2.5, 2.0)
"""[s] with ``--quick``: the run's length and the time the yaw rate counts as settled from."""


def step_figure(runs: dict) -> Figure:
    figure = Figure(figsize=(12, 8), layout="constrained")
    axes = figure.subplots(2, 2, sharex=True)
    for name, run in runs.items():
        line, = axes[0, 0].plot(run.time, np.degrees(run["yaw_rate"]), label=name)
        if "rear_steer_yaw_rate_reference" in run:
            axes[0, 0].plot(run.time, np.degrees(run["rear_steer_yaw_rate_reference"]),
                            linestyle="--", color=line.get_color(), label=f"{name}: r_d")
        axes[0, 1].plot(run.time, np.degrees(run["side_slip"]), label=name)
        axes[1, 0].plot(run.time, np.degrees(run["steer_front"]), label=f"{name}: front")
        axes[1, 1].plot(run.time, np.degrees(run["steer_rear"]), label=f"{name}: rear")
    label_time_axes(axes, ["yaw rate [deg/s]", "side slip β [deg]", "front steer δ_f [deg]",
                           "rear steer δ_r [deg]"],
                    ["yaw rate and the reference", "side slip", "front steer (driver + overlay)",
                     "rear steer"])
    figure.suptitle("ISO 7401 step steer at 80 km/h, midsize sedan, Magic Formula tyres")
    return figure


def schedule_figure(vehicle) -> Figure:
    """k(v) = δ_r/δ_f for zero steady side slip and what it costs the yaw-rate gain."""
    speeds = np.linspace(1.0, 160.0, 320) * KPH
    ratio = np.array([zero_side_slip_ratio(vehicle, v) for v in speeds])
    passive_beta = np.array([side_slip_gain(vehicle, v) for v in speeds])
    figure = Figure(figsize=(9, 5.5), layout="constrained")
    axis = figure.subplots()
    axis.plot(speeds / KPH, ratio, label="k = δ_r / δ_f (zero steady β)")
    axis.plot(speeds / KPH, 1 - ratio, label="yaw-rate gain with rear steer alone / passive")
    axis.plot(speeds / KPH, passive_beta, label="passive β / δ_f")
    crossover = math.sqrt(vehicle.lr * vehicle.wheelbase * vehicle.cornering_stiffness_rear
                          / (vehicle.lf * vehicle.mass))
    axis.axvline(crossover / KPH, color="grey", linestyle=":",
                 label=f"counter-phase below {crossover / KPH:.0f} km/h, in phase above")
    axis.axhline(0.0, color="black", linewidth=0.6)
    axis.set_xlabel("forward speed [km/h]")
    axis.set_ylabel("[-]")
    axis.set_title("The feed-forward's speed schedule (linear bicycle with rear steer)")
    axis.grid(True, alpha=0.3)
    axis.legend(fontsize="small")
    return figure


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out")
    parser.add_argument("--quick", action="store_true", help="2.5 s runs instead of 4 s")
    arguments = parser.parse_args()
    duration, settled = QUICK if arguments.quick else (4.0, SETTLED)
    car = PlanarVehicle(rear_steer=True)
    design = car.bicycle_parameters()
    test = step_steer(25.0, speed_kph=80.0, duration=duration, vehicle=car.vehicle)
    runs = {
        "passive": simulate(car, None, test),
        "rear steer": simulate(car, {"rws": RearWheelSteering(vehicle=design)}, test),
        "rear steer + front overlay": simulate(
            car, {"rws": RearWheelSteering(vehicle=design, front_overlay=True)}, test),
    }
    peak = {name: float(np.abs(run["side_slip"]).max()) for name, run in runs.items()}
    steady = {name: float(np.mean(run["yaw_rate"][run.time >= settled]))
              for name, run in runs.items()}
    print(f"{'car':<28}{'peak |β| [deg]':>15}{'of passive':>12}{'yaw rate [deg/s]':>18}"
          f"{'of passive':>12}")
    for name in runs:
        print(f"{name:<28}{math.degrees(peak[name]):>15.3f}{peak[name] / peak['passive']:>12.2f}"
              f"{math.degrees(steady[name]):>18.2f}{steady[name] / steady['passive']:>12.3f}")
    print(f"k(80 km/h) = {zero_side_slip_ratio(design, 80 * KPH):.3f}: rear steer alone keeps "
          f"{1 - zero_side_slip_ratio(design, 80 * KPH):.2f} of the yaw-rate gain")
    paths = save_figures({"rws_step_steer.png": step_figure(runs),
                          "rws_speed_schedule.png": schedule_figure(design)}, arguments.out)
    for path in paths:
        print(path)


if __name__ == "__main__":
    main()
