"""ESC on the nonlinear PlanarVehicle through the FMVSS 126 sine-with-dwell series at 80 km/h.

Runs the series without ESC and with the LQR, MPC and sliding-mode yaw-moment laws (brake
allocation: single-wheel rule, QP for the MPC), prints the worst ratios and displacements per
variant, and saves the ratios against amplitude and, at the largest amplitude, the yaw rate
and the four brake pressures.

Run:  python examples/esc_sine_with_dwell.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np
from matplotlib.figure import Figure

from controllers import ESC
from vdc.conventions import WHEELS
from vdc.maneuvers.fmvss126 import base_amplitude, sine_with_dwell_run, sine_with_dwell_series
from vdc.metrics import FMVSS126_RATIO_LIMITS
from vdc.plants import HydraulicBrake, PlanarVehicle, series
from vdc.plots import sine_with_dwell_figure
from vdc.plots.figures import save_figures

VARIANTS = {"no ESC": None, "LQR": ("lqr", "single_wheel"), "MPC": ("mpc", "qp"),
            "sliding mode": ("sliding_mode", "single_wheel")}


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder")
    parser.add_argument("--quick", action="store_true", help="three amplitudes, two variants")
    arguments = parser.parse_args(argv)
    car = PlanarVehicle()
    plant = series(HydraulicBrake(), car)
    design = car.bicycle_parameters()  # the bicycle model of these tyres
    base = base_amplitude(plant, car.vehicle)
    variants = dict(list(VARIANTS.items())[:2]) if arguments.quick else VARIANTS
    subset = (1.5 * base, 6.5 * base, 270.0) if arguments.quick else None
    results = {}
    for label, choice in variants.items():
        make = None if choice is None else (
            lambda c=choice: {"esc": ESC(design, upper=c[0], allocation=c[1])})
        results[label] = sine_with_dwell_series(plant, car.vehicle, make, base=base,
                                                amplitudes=subset, progress=True)

    ratios = Figure(figsize=(10, 4.5), layout="constrained")
    axes = ratios.subplots(1, 2, sharey=True)
    for axis, (key, delay) in zip(axes, (("ratio_at_1_00", 1.00), ("ratio_at_1_75", 1.75)),
                                  strict=True):
        for label, result in results.items():
            axis.plot(result.amplitudes, [getattr(r, key) for r in result.results], "o-",
                      markersize=3, label=label)
        axis.axhline(FMVSS126_RATIO_LIMITS[delay], color="red", linestyle="--", linewidth=0.8)
        axis.set_title(f"yaw-rate ratio at COS + {delay:.2f} s")
        axis.set_xlabel("handwheel amplitude [deg]")
        axis.grid(True, alpha=0.3)
    axes[0].set_ylabel("ratio [-]")
    axes[0].legend()

    largest = max(results["no ESC"].amplitudes)
    traces = Figure(figsize=(10, 6), layout="constrained")
    yaw_axis, pressure_axis = traces.subplots(2, 1, sharex=True)
    standard = {}  # each variant's run in the standard figure: reference, activation, limits
    for label, choice in variants.items():
        controllers = None if choice is None else {
            "esc": ESC(design, upper=choice[0], allocation=choice[1])}
        _, run = sine_with_dwell_run(plant, car.vehicle, largest, controllers)
        standard[f"esc_swd_{label.replace(' ', '_')}.png"] = sine_with_dwell_figure(
            run, title=f"{label}: sine with dwell at {largest:.0f}°, 80 km/h")
        yaw_axis.plot(run.time, np.degrees(run["yaw_rate"]), label=label)
        if label == "LQR":
            for wheel in WHEELS:
                pressure_axis.plot(run.time, run[f"brake_pressure_{wheel}"] / 1e5, label=wheel)
    yaw_axis.set_ylabel("yaw rate [deg/s]")
    yaw_axis.set_title(f"sine with dwell at {largest:.0f}°, 80 km/h")
    yaw_axis.legend()
    pressure_axis.set_ylabel("LQR ESC brake pressure [bar]")
    pressure_axis.set_xlabel("time [s]")
    pressure_axis.legend(ncol=4)
    for axis in (yaw_axis, pressure_axis):
        axis.grid(True, alpha=0.3)

    count = len(results["no ESC"].amplitudes)
    print(f"handwheel angle at 0.3 g: A = {base:.1f} deg; {count} amplitudes")
    print(f"{'variant':<14}{'max ratio 1.00':>16}{'max ratio 1.75':>16}{'min y(1.07) [m]':>17}"
          f"{'passes':>8}")
    for label, result in results.items():
        worst = result.worst()
        print(f"{label:<14}{worst['ratio_at_1_00']:>16.3f}{worst['ratio_at_1_75']:>16.3f}"
              f"{worst['lateral_displacement']:>17.2f}{'yes' if result.passed else 'NO':>8}")
    for path in save_figures({"esc_swd_ratios.png": ratios, "esc_swd_traces.png": traces,
                              **standard}, arguments.out, dpi=110):
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
