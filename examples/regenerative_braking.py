"""Regenerative braking blended in front of ABS: a hard stop on μ = 0.3 (ABS takes over from
the motors) and a gentle stop on a dry road (the motors do most of it). Saves one PNG and
prints the stopping distances and the energy returned.

Run:  python examples/regenerative_braking.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse

from matplotlib.figure import Figure

from controllers.chassis import RegenerativeBraking
from vdc import simulate
from vdc.maneuvers import pedal_braking
from vdc.maneuvers.fmvss126 import on_road
from vdc.metrics import regenerated_energy, stopping_distance
from vdc.plants import ElectricMotor, HydraulicBrake, PlanarVehicle, series
from vdc.plots.figures import label_time_axes, save_figures
from vdc.simulation import Standstill

STOPS = {"hard, μ = 0.3 (ABS)": (0.3, 150.0), "gentle, dry": (0.9, 25.0)}
"""Name → (road friction, driver's pressure [bar])."""
PLANT_DT = 5e-4


def stops_figure(runs: dict, gain: float) -> Figure:
    figure = Figure(figsize=(12, 8), layout="constrained")
    axes = figure.subplots(2, 2)
    for column, (name, run) in enumerate(runs.items()):
        top, bottom = axes[0, column], axes[1, column]
        top.plot(run.time, -run["motor_torque_fl"], label="motor (regeneration), front left")
        top.plot(run.time, gain * run["brake_pressure_fl"], label="friction, front left")
        top.plot(run.time, gain * run["brake_pressure_rl"], label="friction, rear left")
        bottom.plot(run.time, run["vx"] * 3.6, label="speed [km/h]")
        bottom.plot(run.time, 100 * run["braking_slip_fl"], label="braking slip fl [%]")
        top.set_title(name)
    label_time_axes(axes.ravel(), ["brake torque [N m]", "brake torque [N m]",
                                   "[km/h], [%]", "[km/h], [%]"])
    figure.suptitle("Regenerative and friction braking from 100 km/h")
    return figure


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out")
    parser.add_argument("--quick", action="store_true", help="a 1 ms plant step")
    arguments = parser.parse_args()
    car = PlanarVehicle()
    brake = HydraulicBrake()
    plant = series(ElectricMotor(), series(brake, car))
    kinetic = 0.5 * car.vehicle.mass * (100 / 3.6) ** 2
    runs = {}
    print(f"{'stop':<22}{'distance [m]':>14}{'returned [kJ]':>15}{'of ½ m v²':>11}")
    for name, (mu, pressure) in STOPS.items():
        test = on_road(pedal_braking(speed_kph=100.0, pressure_bar=pressure), mu)
        run = simulate(plant, {"brakes": RegenerativeBraking(vehicle=car.vehicle)}, test,
                       plant_dt=2 * PLANT_DT if arguments.quick else PLANT_DT,
                       stop=[Standstill("speed")])
        energy = regenerated_energy(run)
        print(f"{name:<22}{stopping_distance(run, test, signal='speed'):>14.1f}"
              f"{energy / 1e3:>15.1f}{energy / kinetic:>11.3f}")
        runs[name] = run
    for path in save_figures({"regenerative_braking.png": stops_figure(runs,
                                                                      brake.torque_gain)},
                             arguments.out):
        print(path)


if __name__ == "__main__":
    main()
