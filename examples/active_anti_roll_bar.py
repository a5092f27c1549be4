"""Active anti-roll bars on a tall vehicle: the NHTSA fishhook with and without them, and the
understeer balance the front/rear split of their moment sets. Saves two PNGs and prints the
rollover metrics and the understeer gradients.

Run:  python examples/active_anti_roll_bar.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np
from matplotlib.figure import Figure

from controllers.ride.active_anti_roll_bar import ActiveAntiRollBar
from vdc import simulate
from vdc.maneuvers import maneuver
from vdc.maneuvers.nhtsa_fishhook import nhtsa_fishhook
from vdc.metrics import (
    peak_load_transfer_ratio,
    rollover_index,
    understeer_gradient_at,
    wheel_lift_time,
)
from vdc.params import preset
from vdc.plants import PlanarVehicle
from vdc.plots.figures import label_time_axes, save_figures

WHEELS = ("fl", "fr", "rl", "rr")
FRONT_SHARES = (0.3, 0.6, 0.8)


def fishhook_figure(runs: dict, vehicle) -> Figure:
    figure = Figure(figsize=(12, 8), layout="constrained")
    axes = figure.subplots(2, 2, sharex=True)
    for name, run in runs.items():
        axes[0, 0].plot(run.time, np.degrees(run["steer_front"]) * vehicle.steering_ratio,
                        label=name)
        axes[0, 1].plot(run.time, np.degrees(run["roll_angle"]), label=name)
        axes[1, 0].plot(run.time, run["load_transfer_ratio"], label=name)
        lightest = np.min(np.column_stack([run[f"normal_load_{w}"] for w in WHEELS]), axis=1)
        axes[1, 1].plot(run.time, lightest / 1000, label=name)
    for limit in (-1.0, 1.0):
        axes[1, 0].axhline(limit, color="red", linestyle=":", linewidth=0.8)
    axes[1, 1].axhline(0.0, color="red", linestyle=":", linewidth=0.8, label="wheel lift")
    label_time_axes(axes, ["handwheel angle [deg]", "roll angle [deg]",
                           "load-transfer ratio [-]", "lightest wheel load [kN]"],
                    ["NHTSA fishhook", "roll", "load transfer", "wheel lift"])
    figure.suptitle("Tall vehicle (high_cg_suv) in the NHTSA fishhook at 80 km/h")
    return figure


def balance_figure(runs: dict, vehicle) -> Figure:
    """δ − δ_A against a_y: the slope is the understeer gradient."""
    figure = Figure(figsize=(8, 5.5), layout="constrained")
    axis = figure.subplots()
    for name, run in runs.items():
        ay = run["lateral_acceleration"]
        past_limit = np.maximum.accumulate(ay) - ay > 0.2  # a_y falling: beyond the limit
        rising = np.arange(ay.size) < (np.argmax(past_limit) if past_limit.any() else ay.size)
        excess = run["steer_front"] - vehicle.wheelbase * run["yaw_rate"] / run["vx"]
        axis.plot(ay[rising], np.degrees(excess[rising]), label=name)
    axis.axvline(4.0, color="grey", linestyle=":", linewidth=0.8)
    axis.set_xlabel("lateral acceleration a_y [m/s²]")
    axis.set_ylabel("steer beyond Ackermann δ − L r / v_x [deg]")
    axis.set_title("Understeer balance in a slowly increasing steer at 80 km/h")
    axis.grid(True, alpha=0.3)
    axis.legend(fontsize="small")
    return figure


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out")
    parser.add_argument("--quick", action="store_true", help="fewer bar splits")
    arguments = parser.parse_args()
    vehicle = preset("high_cg_suv")
    plant = PlanarVehicle(vehicle=vehicle, roll=True)
    test = nhtsa_fishhook(plant, vehicle, entry_speed_kph=80.0)
    fishhook = {"passive": simulate(plant, None, test),
                "active bars, 60 % front": simulate(
                    plant, {"bar": ActiveAntiRollBar(vehicle=vehicle, front_share=0.6)}, test)}
    print(f"fishhook at 6.5 × {test.info['base_amplitude_deg']:.1f}° = "
          f"{test.info['amplitude_deg']:.0f}° handwheel, 80 km/h")
    print(f"{'':24s} {'roll [deg]':>10s} {'LTR':>6s} {'RI':>6s} {'wheel lift [s]':>14s}")
    for name, run in fishhook.items():
        loads = np.column_stack([run[f"normal_load_{w}"] for w in WHEELS])
        print(f"{name:24s} {np.degrees(np.abs(run['roll_angle']).max()):10.2f} "
              f"{peak_load_transfer_ratio(run):6.3f} {rollover_index(run, vehicle):6.3f} "
              f"{wheel_lift_time(run.time, loads):14.3f}")
    ramp = maneuver("ramp_steer", rate_deg_s=13.5, duration=12.0, vehicle=vehicle,
                    speed_kph=80.0)
    shares = FRONT_SHARES[::2] if arguments.quick else FRONT_SHARES
    balance = {"passive": simulate(plant, None, ramp)}
    for share in shares:
        balance[f"active, {share:.0%} front"] = simulate(
            plant, {"bar": ActiveAntiRollBar(vehicle=vehicle, front_share=share)}, ramp)
    print("understeer gradient at 4 m/s² [deg/g]:")
    for name, run in balance.items():
        gradient = understeer_gradient_at(run, wheelbase=vehicle.wheelbase)
        print(f"  {name:24s} {np.degrees(gradient) * 9.81:6.2f}")
    for path in save_figures({"active_anti_roll_bar_fishhook.png": fishhook_figure(fishhook,
                                                                                 vehicle),
                              "active_anti_roll_bar_balance.png": balance_figure(balance,
                                                                                 vehicle)},
                             arguments.out):
        print(path)


if __name__ == "__main__":
    main()
