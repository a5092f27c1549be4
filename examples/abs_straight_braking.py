"""ABS straight braking from 100 km/h on dry, wet, snow, ice and split μ: the rule-based ABS
(through the hydraulic modulator), the PI and the sliding-mode slip controllers, against
locked wheels. Prints stopping distances and saves speed, wheel-speed, slip and pressure plots.

Run:  python examples/abs_straight_braking.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np
from matplotlib.figure import Figure
from tqdm.auto import tqdm

from controllers.slip.abs_rule import RuleBasedABS
from controllers.slip.slip_control import SlipPI, SlipSlidingMode
from vdc import simulate
from vdc.conventions import WHEELS
from vdc.errors import MetricError
from vdc.maneuvers import Maneuver, maneuver
from vdc.maneuvers.driver import PreviewDriver
from vdc.maneuvers.paths import Path
from vdc.metrics import stopping_distance
from vdc.plants import HydraulicBrake, PlanarVehicle, series
from vdc.plants.actuators import BAR
from vdc.plots import braking_figure
from vdc.plots.axes import for_drawing
from vdc.plots.figures import label_time_axes, save_figures
from vdc.simulation import Standstill
from vdc.tires.peak_slip import peak_slip

SURFACES = {"dry": 0.9, "wet": 0.6, "snow": 0.35, "ice": 0.2}
SPLIT = {"fl": 0.9, "rl": 0.9, "fr": 0.2, "rr": 0.2}
BRAKE_START, PLANT_DT, SPEED = 0.2, 5e-4, 100 / 3.6


def pressure_test(mu: dict) -> Maneuver:
    signals = {f"brake_pressure_command_{w}": (
        lambda t: 150 * BAR * np.clip((t - BRAKE_START) / 0.15, 0, 1)) for w in WHEELS}
    return Maneuver("braking", signals, 25.0, SPEED, info={"brake_start": BRAKE_START},
                    road_friction=dict(mu))


def runs(car: PlanarVehicle, surface: dict) -> dict:
    """Every variant on one surface (μ per wheel)."""
    straight = Path(np.arange(-10.0, 400.0, 0.1), np.zeros(4100), np.zeros((0, 2)), "lane")
    driver = {"driver": PreviewDriver(straight)}
    torque_test = maneuver("straight_braking", speed_kph=100, duration=25.0)
    torque_test = Maneuver("braking", torque_test.signals, 25.0, SPEED,
                           info={"brake_start": BRAKE_START}, road_friction=dict(surface))
    low = min(surface.values())
    target = peak_slip(car.tire, car.vehicle.static_load_front / 2, low).braking_slip
    stop = [Standstill("speed")]  # a spinning car's v_x is not its speed
    split = len(set(surface.values())) > 1
    rule = RuleBasedABS(vehicle=car.vehicle, yaw_moment_delay=split, select_low_rear=split)
    return {
        "locked": simulate(car, driver, torque_test, stop=stop, plant_dt=PLANT_DT),
        "rule-based ABS": simulate(series(HydraulicBrake(), car), {"abs": rule, **driver},
                                   pressure_test(surface), stop=stop, plant_dt=PLANT_DT),
        "slip PI": simulate(car, {"abs": SlipPI(vehicle=car.vehicle, target=target), **driver},
                            torque_test, stop=stop, plant_dt=PLANT_DT),
        "sliding mode": simulate(car, {"abs": SlipSlidingMode(vehicle=car.vehicle,
                                                              target=target), **driver},
                                 torque_test, stop=stop, plant_dt=PLANT_DT),
    }


def comparison(results: dict, title: str) -> Figure:
    """The variants side by side: path speed, yaw rate, lateral drift and travelled distance
    (each variant's wheels: its standard braking figure, :func:`vdc.plots.braking_figure`)."""
    fig = Figure(figsize=(12, 8), layout="constrained")
    axes = fig.subplots(2, 2)
    for label, run in results.items():
        run = for_drawing(run)  # about 4000 points a line: the figure is 1200 pixels wide
        axes[0, 0].plot(run.time, run["speed"] * 3.6, label=label)
        axes[0, 1].plot(run.time, np.degrees(run["yaw_rate"]), label=label)
        axes[1, 0].plot(run.time, run["y_position"], label=label)
        travelled = np.concatenate([[0.0], np.cumsum(np.diff(run.time) * run["speed"][1:])])
        axes[1, 1].plot(run.time, travelled, label=label)
    label_time_axes(axes, ["speed [km/h]", "yaw rate [deg/s]", "lateral position y [m]",
                           "distance travelled [m]"],
                    ["path speed", "yaw rate", "drift from the lane centre",
                     "distance since the start"])
    fig.suptitle(title)
    return fig


def distance(run) -> str:
    """The stopping distance [m], or why there is none (a car still sliding at the end)."""
    try:
        return f"{stopping_distance(run):.1f}"
    except MetricError:
        return f"no stop ({run['speed'][-1] * 3.6:.0f} km/h)"


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder")
    parser.add_argument("--quick", action="store_true", help="dry and split μ only (tests)")
    arguments = parser.parse_args(argv)
    car = PlanarVehicle()
    cases = {name: dict.fromkeys(WHEELS, mu) for name, mu in SURFACES.items()}
    cases["split μ"] = SPLIT
    if arguments.quick:
        cases = {name: cases[name] for name in ("dry", "split μ")}
    figures = {}
    print(f"{'surface':<10}" + "".join(f"{v:>16}" for v in (
        "locked", "rule-based ABS", "slip PI", "sliding mode")) + "   stopping distance [m]")
    for name, surface in tqdm(cases.items(), desc="surfaces", disable=None, leave=False):
        results = runs(car, surface)
        print(f"{name:<10}" + "".join(f"{distance(r):>16}" for r in results.values()))
        stem = f"abs_{name.replace(' μ', '_mu')}"
        figures[f"{stem}.png"] = comparison(results, f"Braking from 100 km/h, {name}")
        low = min(surface.values())
        target = peak_slip(car.tire, car.vehicle.static_load_front / 2, low).braking_slip
        shown = {"rule-based ABS": results["rule-based ABS"]} if arguments.quick else results
        for label, run in shown.items():
            figures[f"{stem}_{label.replace(' ', '_').replace('-', '_')}.png"] = braking_figure(
                run, car.vehicle.wheel_radius, peak_slip=target, road_mu=low,
                title=f"{label}, braking from 100 km/h, {name}")
    for path in save_figures(figures, arguments.out, dpi=100):
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
