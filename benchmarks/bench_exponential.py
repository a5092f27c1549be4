"""Benchmark: the exponential step against RK4 at equal accuracy, open loop.

PlanarVehicle + MF, 10 s from 80 km/h: a sine steer (0.04 rad, 0.5 Hz) with two smooth
braking pulses (C¹ inputs, 600 N m peak, front 1.3 : rear 0.7). Every case is compiled and
guarded (the stability guard on, as a user runs it), and its accuracy is measured in the same
run against RK4 at 0.05 ms: the largest gap of v_x, v_y and yaw rate (of each one's peak) and of
ωR (of the start speed). The baseline is the fastest RK4 step that meets the 1e-3 bound, picked
in the run from 1, 2, 2.5 and 4 ms (the guard substeps RK4 wherever the wheels pass its limit,
which makes 2 ms and up slower than 1 ms here). Target (issue 32): ETDRK4 at its default step
(10 ms) ≥ 3x faster than that, i.e. a time ratio ≤ 1/3.

Run:  python benchmarks/bench_exponential.py [--repeats 5]
"""

from __future__ import annotations

import argparse
import math

import numpy as np
from report import Row, print_rows
from timing import interleaved_medians

from vdc import simulate
from vdc.conventions import WHEELS
from vdc.plants import PlanarVehicle

DURATION = 10.0
"""[s]"""
SPEED = 80 / 3.6
"""[m/s]"""
BOUND = 1e-3
"""Accuracy asked of every case (fraction of each signal's peak; ωR of the start speed)."""
REFERENCE_STEP = 5e-5
"""[s]"""
RK4_STEPS = (1e-3, 2e-3, 2.5e-3, 4e-3)
"""[s] The RK4 steps from which the baseline is picked."""
GROUP = "open loop at equal accuracy, PlanarVehicle + MF, 10 s sine steer + braking"


def inputs() -> dict:
    """The manoeuvre's schedules by input name."""
    pulses = lambda t: 600 * (0.5 - 0.5 * np.cos(2 * np.pi * t / 2.0)) * (t < 4.0)  # noqa: E731
    schedules = {"steer_front": lambda t: 0.04 * np.sin(2 * np.pi * 0.5 * t)}
    for wheel in WHEELS:
        share = 1.3 if wheel.startswith("f") else 0.7
        schedules[f"brake_torque_{wheel}"] = lambda t, s=share: s * pulses(t)
    return schedules


def worst_gap(run, reference, radius: float) -> float:
    """The largest gap from the reference (fractions, as :data:`BOUND`)."""
    gaps = [np.max(np.abs(run[n] - np.interp(run.time, reference.time, reference[n])))
            / np.max(np.abs(reference[n])) for n in ("vx", "vy", "yaw_rate")]
    gaps += [np.max(np.abs(run[f"wheel_speed_{w}"] - np.interp(
        run.time, reference.time, reference[f"wheel_speed_{w}"]))) * radius / SPEED
        for w in WHEELS]
    return float(max(gaps))


def measure(repeats: int = 5) -> list[Row]:
    """The rows: every case's milliseconds per run, its accuracy in its label, its ratio to
    the fastest RK4 within the bound."""
    plant = PlanarVehicle()
    x0 = plant.initial_state(SPEED)

    def case(**options):
        return lambda: simulate(plant, None, inputs(), DURATION, x0=x0, compiled=True,
                                **options)

    reference = case(plant_dt=REFERENCE_STEP)()
    radius = plant.vehicle.wheel_radius
    cases = {f"RK4 {1e3 * h:g} ms, guarded": case(plant_dt=h) for h in RK4_STEPS}
    cases["ETDRK4 10 ms (default), guarded"] = case(integrator="etdrk4")
    cases["ETDRK4 5 ms, guarded"] = case(integrator="etdrk4", plant_dt=5e-3)
    gaps = {label: worst_gap(run(), reference, radius) for label, run in cases.items()}
    seconds = interleaved_medians(cases, repeats)
    within = [label for label in cases if label.startswith("RK4") and gaps[label] < BOUND]
    baseline = min(within, key=seconds.get)
    rows = []
    for label, time_taken in seconds.items():
        ratio = None if label == baseline else time_taken / seconds[baseline]
        target = 1 / 3 if label.startswith("ETDRK4 10 ms") else None
        if target is not None and not gaps[label] < BOUND:
            ratio = math.inf  # off the bound: no speed counts

        rows.append(Row(GROUP, f"{label} (worst gap {gaps[label]:.1e})", 1e3 * time_taken,
                        "ms/run", ratio=ratio, versus="" if ratio is None else baseline,
                        target=target))
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    print_rows(measure(parser.parse_args().repeats))


if __name__ == "__main__":
    main()
