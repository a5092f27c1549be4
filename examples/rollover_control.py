"""Rollover stability control on the tall SUV: the NHTSA fishhook at 80 km/h without it, with
it (the outer front wheel braked on the predicted load-transfer ratio) and with it beside the
active anti-roll bars. Saves one PNG and prints wheel lift, peak ratio, braking and speed.

Run:  python examples/rollover_control.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np
from matplotlib.figure import Figure

from controllers.chassis import RolloverStabilityControl
from controllers.ride.active_anti_roll_bar import ActiveAntiRollBar
from vdc import simulate
from vdc.maneuvers.nhtsa_fishhook import nhtsa_fishhook
from vdc.metrics import peak_load_transfer_ratio, two_wheel_lift_time, wheel_lift_time
from vdc.params import preset
from vdc.plants import HydraulicBrake, PlanarVehicle, series
from vdc.plots.figures import label_time_axes, save_figures

WHEELS = ("fl", "fr", "rl", "rr")
BASE_AMPLITUDE_DEG = 25.49
"""[deg] the SUV's 0.3 g handwheel angle at 50 mph, as :func:`nhtsa_fishhook` measures it:
``--quick`` uses it instead of measuring it again."""


def fishhook_figure(runs: dict, control: RolloverStabilityControl) -> Figure:
    figure = Figure(figsize=(12, 8), layout="constrained")
    axes = figure.subplots(2, 2, sharex=True)
    for name, run in runs.items():
        axes[0, 0].plot(run.time, run["load_transfer_ratio"], label=name)
        axes[0, 1].plot(run.time, np.degrees(run["roll_angle"]), label=name)
        torque = run["rollover_brake_torque"] if "rollover_brake_torque" in run else np.zeros(
            run.time.size)
        axes[1, 0].plot(run.time, torque / 1000, label=name)
        axes[1, 1].plot(run.time, run["speed"] * 3.6, label=name)
    for sign in (-1, 1):
        axes[0, 0].axhline(sign * control.ltr_on, color="grey", linestyle="--", linewidth=0.8,
                           label="ltr_on" if sign > 0 else None)
        axes[0, 0].axhline(sign * 1.0, color="red", linestyle=":", linewidth=0.8,
                           label="wheel lift" if sign > 0 else None)
    label_time_axes(axes, ["load-transfer ratio [-]", "roll angle [deg]",
                           "outer front brake torque [kN m]", "speed [km/h]"],
                    ["load transfer", "roll", "rollover control's braking", "speed"])
    figure.suptitle("Tall vehicle (high_cg_suv) in the NHTSA fishhook at 80 km/h")
    return figure


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out")
    parser.add_argument("--quick", action="store_true",
                        help="take the SUV's base amplitude as known instead of measuring it")
    arguments = parser.parse_args()
    vehicle = preset("high_cg_suv")
    car = PlanarVehicle(vehicle=vehicle, roll=True)
    plant = series(HydraulicBrake(), car)
    test = nhtsa_fishhook(car, vehicle, entry_speed_kph=80.0,
                          base_amplitude_deg=BASE_AMPLITUDE_DEG if arguments.quick else None)
    control = RolloverStabilityControl()
    runs = {
        "passive": simulate(plant, None, test),
        "rollover control": simulate(plant, {"rsc": control}, test),
        "rollover control + active bars": simulate(plant, {
            "rsc": control, "bar": ActiveAntiRollBar(vehicle=vehicle, front_share=0.6)}, test),
    }
    print(f"{'car':<32}{'wheel lift [s]':>15}{'two-wheel [s]':>15}{'peak |LTR|':>12}"
          f"{'brake [kN m s]':>16}{'v end [km/h]':>14}")
    for name, run in runs.items():
        loads = np.column_stack([run[f"normal_load_{w}"] for w in WHEELS])
        effort = (float(np.sum(run["rollover_brake_torque"])) * (run.time[1] - run.time[0])
                  if "rollover_brake_torque" in run else 0.0)
        print(f"{name:<32}{wheel_lift_time(run.time, loads):>15.3f}"
              f"{two_wheel_lift_time(run.time, loads):>15.3f}"
              f"{peak_load_transfer_ratio(run):>12.3f}{effort / 1000:>16.2f}"
              f"{run['speed'][-1] * 3.6:>14.1f}")
    for path in save_figures({"rollover_control_fishhook.png": fishhook_figure(runs, control)},
                             arguments.out):
        print(path)


if __name__ == "__main__":
    main()
