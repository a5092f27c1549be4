"""FMVSS 126 sine with dwell on the nonlinear PlanarVehicle without ESC: the 0.3 g handwheel
angle from the slowly increasing steer, then the amplitude series at 80 km/h, judged by the
yaw-rate ratios at COS + 1.00 s / 1.75 s and the lateral displacement at BOS + 1.07 s.
Prints the table and saves yaw-rate traces and the ratios against amplitude as PNGs.

Run:  python examples/sine_with_dwell.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse

import numpy as np
from matplotlib.figure import Figure
from tqdm.auto import tqdm

from vdc import simulate
from vdc.maneuvers import fmvss126_amplitudes, maneuver
from vdc.maneuvers.fmvss126 import base_amplitude
from vdc.metrics import FMVSS126_RATIO_LIMITS, sine_with_dwell_metrics
from vdc.plants import PlanarVehicle
from vdc.plots.figures import save_figures


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder")
    parser.add_argument("--quick", action="store_true", help="three amplitudes only (tests)")
    arguments = parser.parse_args(argv)
    plant = PlanarVehicle()
    amplitude = base_amplitude(plant, plant.vehicle)
    series = fmvss126_amplitudes(amplitude)
    if arguments.quick:
        series = [series[0], series[len(series) // 2], series[-1]]
    traces = Figure(figsize=(10, 4.5), layout="constrained")
    trace_axis = traces.subplots()
    rows = []
    for value in tqdm(series, desc="amplitudes", disable=None, leave=False):
        test = maneuver("sine_with_dwell", amplitude_deg=value, vehicle=plant.vehicle)
        run = simulate(plant, None, test)
        result = sine_with_dwell_metrics(run, test)
        rows.append((value, result))
        trace_axis.plot(run.time, np.degrees(run["yaw_rate"]), label=f"{value:.0f}°")
    trace_axis.set_xlabel("time [s]")
    trace_axis.set_ylabel("yaw rate [deg/s]")
    trace_axis.set_title("Sine with dwell at 80 km/h, no ESC")
    trace_axis.grid(True, alpha=0.3)
    trace_axis.legend(ncol=4, fontsize="small")

    ratios = Figure(figsize=(8, 4.5), layout="constrained")
    axis = ratios.subplots()
    values = [v for v, _ in rows]
    axis.plot(values, [r.ratio_at_1_00 for _, r in rows], "o-", label="COS + 1.00 s")
    axis.plot(values, [r.ratio_at_1_75 for _, r in rows], "s-", label="COS + 1.75 s")
    for delay, limit in FMVSS126_RATIO_LIMITS.items():
        axis.axhline(limit, linestyle="--", linewidth=0.8, color="red")
        axis.annotate(f"limit at COS + {delay:.2f} s", (values[0], limit), fontsize=8)
    axis.set_xlabel("handwheel amplitude [deg]")
    axis.set_ylabel("yaw-rate ratio [-]")
    axis.grid(True, alpha=0.3)
    axis.legend()

    print(f"handwheel angle at 0.3 g: A = {amplitude:.1f} deg")
    print(f"{'amplitude':>10}{'ratio 1.00':>12}{'ratio 1.75':>12}{'y(1.07) [m]':>13}{'stable':>8}")
    for value, result in rows:
        print(f"{value:>10.1f}{result.ratio_at_1_00:>12.3f}{result.ratio_at_1_75:>12.3f}"
              f"{result.lateral_displacement:>13.2f}{'yes' if result.stable else 'NO':>8}")
    for path in save_figures({"swd_yaw_rate.png": traces, "swd_ratios.png": ratios},
                             arguments.out, dpi=110):
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
