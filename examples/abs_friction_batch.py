"""Rule-based ABS stopping distance over road friction and speed: one batch of fused runs on
every core (``vdc.simulate_batch``), against the ideal stop v² / (2 μ_peak g).

Every run is the same plant and the same ABS; only the road friction and the initial speed
differ, so all of them share one generated, compiled closed loop. Prints a table of stopping
distances and saves ``abs_stopping_distance_over_friction.png``.

Run:  python examples/abs_friction_batch.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from matplotlib.figure import Figure

from controllers.slip.abs_rule import RuleBasedABS
from vdc import simulate_batch
from vdc.conventions import GRAVITY, WHEELS
from vdc.maneuvers import Maneuver
from vdc.metrics import ideal_stopping_distance, stopping_distance
from vdc.plants import HydraulicBrake, PlanarVehicle, series
from vdc.plants.actuators import BAR
from vdc.plots.figures import save_figures
from vdc.simulation import Standstill
from vdc.tires.peak_slip import peak_slip

BRAKE_START = 0.2
"""[s] The driver's brake onset; the pressure rises to 150 bar in 0.15 s."""


def braking(mu: float, speed_kph: float) -> Maneuver:
    """Full braking from ``speed_kph`` on a road of friction ``mu``."""
    signals = {f"brake_pressure_command_{w}": (
        lambda t: 150 * BAR * np.clip((t - BRAKE_START) / 0.15, 0, 1)) for w in WHEELS}
    return Maneuver("braking", signals, 30.0, speed_kph / 3.6,
                    info={"brake_start": BRAKE_START}, road_friction=mu)


def peak_friction(car: PlanarVehicle, mu: float) -> float:
    """The tyre's peak braking force over load at the static wheel loads, axle mean [-]."""
    loads = (car.vehicle.static_load_front / 2, car.vehicle.static_load_rear / 2)
    return float(np.mean([abs(peak_slip(car.tire, load, mu).force) / load for load in loads]))


def figure(frictions, speeds, distances, ideal) -> Figure:
    """Stopping distance over friction per speed, and its ratio to the ideal stop."""
    fig = Figure(figsize=(10, 4.2), layout="constrained")
    left, right = fig.subplots(1, 2)
    for speed, row, best in zip(speeds, distances, ideal, strict=True):
        line = left.plot(frictions, row, "o-", label=f"{speed:.0f} km/h")[0]
        left.plot(frictions, best, "--", color=line.get_color(), alpha=0.6)
        right.plot(frictions, 100 * best / row, "o-", color=line.get_color(),
                   label=f"{speed:.0f} km/h")
    left.set(xlabel="road friction μ [-]", ylabel="stopping distance [m]",
             title="Rule-based ABS (dashed: v²/(2 μ_peak g))")
    right.set(xlabel="road friction μ [-]", ylabel="ideal / achieved distance [%]",
              title="Braking efficiency")
    for axis in (left, right):
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize="small")
    return fig


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder")
    parser.add_argument("--quick", action="store_true",
                        help="a 3 × 2 grid on the CasADi virtual machine (tests)")
    arguments = parser.parse_args(argv)
    car = PlanarVehicle()
    plant = series(HydraulicBrake(), car)
    frictions = np.linspace(0.3, 1.0, 3 if arguments.quick else 15)
    speeds = (60.0, 100.0) if arguments.quick else (60.0, 80.0, 100.0, 120.0)
    tests = [braking(float(mu), speed) for speed in speeds for mu in frictions]
    start = time.perf_counter()
    runs = simulate_batch(plant, {"abs": RuleBasedABS(car.vehicle)}, tests,
                          stop=[Standstill("speed")], log=["speed"],
                          compiled=not arguments.quick, progress=True)
    seconds = time.perf_counter() - start
    distances = np.array([stopping_distance(run, test) for run, test in
                          zip(runs, tests, strict=True)]).reshape(len(speeds), len(frictions))
    ideal = np.array([[ideal_stopping_distance(speed / 3.6, peak_friction(car, float(mu)))
                       for mu in frictions] for speed in speeds])
    simulated = sum(run.time[-1] for run in runs)
    print(f"{len(runs)} stops, {simulated:.0f} s simulated in {seconds:.1f} s "
          f"({simulated / seconds:.0f}x real time on the batch)")
    print(f"{'μ':>6}" + "".join(f"{s:>10.0f} km/h" for s in speeds) + "   stopping distance [m]")
    for j, mu in enumerate(frictions):
        print(f"{mu:>6.2f}" + "".join(f"{distances[i, j]:>15.1f}" for i in range(len(speeds))))
    efficiency = ideal / distances
    print(f"ideal / achieved: {efficiency.min():.1%} to {efficiency.max():.1%} "
          f"(ideal: v²/(2 μ_peak g), g = {GRAVITY} m/s², no brake build-up)")
    figures = {"abs_stopping_distance_over_friction.png": figure(frictions, speeds, distances,
                                                                 ideal)}
    for path in save_figures(figures, arguments.out, dpi=100):
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
