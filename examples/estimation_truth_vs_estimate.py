"""Truth against estimate: ABS on split μ and ESC through a sine with dwell on ice, on sensors.

Both controllers read only sensors and estimators (``vdc.sensors``,
``controllers.estimation``): the ABS a speed estimate from the four wheel-speed sensors and
the accelerometer, ESC estimates of v_x, β, v_y, the wheel loads and μ. The figures put each
estimate over the plant's true signal: the speed, a wheel's speed reading and the friction
estimates through an ABS stop from 100 km/h on split μ (0.9 left / 0.2 right, the driver
holding the lane); β, the yaw rate and μ through a 180° sine with dwell at 80 km/h on ice
(μ = 0.2). It prints the largest errors.

Run:  python examples/estimation_truth_vs_estimate.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np
from matplotlib.figure import Figure

from controllers.estimation.measured_abs import abs_on_measurements
from controllers.estimation.measured_esc import esc_on_measurements
from controllers.estimation.road_friction import RoadFrictionEstimator
from controllers.estimation.wheel_loads import WheelLoadEstimator
from vdc import simulate
from vdc.conventions import WHEELS
from vdc.maneuvers import Maneuver
from vdc.maneuvers.driver import PreviewDriver
from vdc.maneuvers.fmvss126 import sine_with_dwell_run
from vdc.maneuvers.paths import Path
from vdc.plants import HydraulicBrake, PlanarVehicle, series
from vdc.plants.actuators import BAR
from vdc.plots.figures import save_figures
from vdc.simulation import Standstill

KPH = 1 / 3.6
SPLIT = {"fl": 0.9, "rl": 0.9, "fr": 0.2, "rr": 0.2}
ICE = 0.2


def split_mu_stop(car: PlanarVehicle, duration: float):
    """ABS (select-low rear, yaw-moment delay) on sensors from 100 km/h on split μ, with a
    driver holding the lane and the road friction estimated per wheel."""
    plant = series(HydraulicBrake(), car)
    signals = {f"brake_pressure_command_{w}": (
        lambda t: 150 * BAR * np.clip((t - 0.2) / 0.15, 0, 1)) for w in WHEELS}
    test = Maneuver("split_mu_braking", signals, duration, 100 * KPH, road_friction=SPLIT)
    controllers = abs_on_measurements(car.vehicle, select_low_rear=True,
                                      yaw_moment_delay=True)
    abs_controller = controllers.pop("abs")
    controllers["wheel_loads"] = WheelLoadEstimator(vehicle=car.vehicle, dt=0.002)
    controllers["friction"] = RoadFrictionEstimator(vehicle=car.vehicle, tire=car.tire,
                                                    dt=0.002)
    controllers["abs"] = abs_controller
    straight = Path(np.arange(-10.0, 400.0, 0.1), np.zeros(4100), np.zeros((0, 2)),
                    "straight")
    controllers["driver"] = PreviewDriver(straight)
    return simulate(plant, controllers, test, stop=[Standstill()], plant_dt=5e-4)


def _finished(figure: Figure, title: str) -> Figure:
    """Grid and legend on every axis, time under the last, the title on top."""
    for axis in figure.axes:
        axis.grid(True, alpha=0.3)
        axis.legend(loc="upper right")
    figure.axes[-1].set_xlabel("time [s]")
    figure.suptitle(title)
    return figure


def abs_figure(run) -> Figure:
    figure = Figure(figsize=(10, 9), layout="constrained")
    speed, wheel, friction = figure.subplots(3, 1, sharex=True)
    speed.plot(run.time, run["vx"] / KPH, label="true v_x")
    speed.plot(run.time, run["vx_estimate"] / KPH, "--", label="estimate")
    speed.set_ylabel("v_x [km/h]")
    radius = PlanarVehicle().vehicle.wheel_radius
    wheel.plot(run.time, run["wheel_speed_fr"] * radius / KPH, label="true, front right")
    wheel.plot(run.time, run["wheel_speed_measured_fr"] * radius / KPH, "--",
               label="sensor reading")
    wheel.set_ylabel("R ω [km/h]")
    for side, colour in (("fl", "tab:blue"), ("fr", "tab:orange")):
        friction.plot(run.time, run[f"mu_estimate_{side}"], color=colour,
                      label=f"estimate {side}")
        friction.axhline(SPLIT[side], color=colour, linestyle=":", label=f"road {side}")
    friction.set_ylabel("μ [-]")
    return _finished(figure, "ABS on split μ (0.9 left / 0.2 right) on sensors and estimates")


def esc_figure(run) -> Figure:
    figure = Figure(figsize=(10, 9), layout="constrained")
    slip, rate, friction = figure.subplots(3, 1, sharex=True)
    slip.plot(run.time, np.degrees(run["side_slip"]), label="true β")
    slip.plot(run.time, np.degrees(run["side_slip_estimate"]), "--", label="estimate")
    slip.set_ylabel("β [deg]")
    rate.plot(run.time, np.degrees(run["yaw_rate"]), label="true r")
    rate.plot(run.time, np.degrees(run["yaw_rate_measured"]), "--", label="gyro reading")
    rate.plot(run.time, np.degrees(run["yaw_rate_reference"]), ":", label="ESC reference")
    rate.set_ylabel("yaw rate [deg/s]")
    friction.plot(run.time, run["mu_estimate"], label="estimate (fused)")
    friction.plot(run.time, run["mu_lateral_confidence"], ":", label="filter's confidence")
    friction.axhline(ICE, color="black", linestyle="--", linewidth=0.8, label="road")
    friction.set_ylabel("μ, confidence [-]")
    return _finished(figure, "ESC told nothing: 180° sine with dwell at 80 km/h on ice (μ = 0.2)")


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder")
    parser.add_argument("--quick", action="store_true", help="the first 4 s of the stop only")
    arguments = parser.parse_args(argv)
    car = PlanarVehicle()
    stop = split_mu_stop(car, 4.0 if arguments.quick else 25.0)
    metrics, swd = sine_with_dwell_run(series(HydraulicBrake(), car), car.vehicle, 180.0,
                                       esc_on_measurements(car), mu=ICE)
    moving = stop["vx"] > 15 * KPH
    speed_error = np.max(np.abs(stop["vx_estimate"] - stop["vx"])[moving])
    yaw_rate = np.degrees(np.max(np.abs(stop["yaw_rate"][moving])))
    print(f"ABS split μ: largest |v̂ − v| above 15 km/h {speed_error:.2f} m/s, largest |r| "
          f"{yaw_rate:.1f} deg/s")
    error = np.degrees(swd["side_slip_estimate"] - swd["side_slip"])
    print(f"ESC on ice: {'stable' if metrics.stable else 'UNSTABLE'}, β error RMS "
          f"{np.sqrt(np.mean(error**2)):.2f} deg (largest {np.max(np.abs(error)):.2f} deg), "
          f"μ estimate at the end {swd['mu_estimate'][-1]:.2f} for a road of {ICE}")
    for path in save_figures({"estimation_abs_split_mu.png": abs_figure(stop),
                              "estimation_esc_ice.png": esc_figure(swd)}, arguments.out):
        print(path)


if __name__ == "__main__":
    main()
