"""Benchmark: 1000 ABS stops of 3 s, one by one and as a batch on every core.

Rule-based ABS at 1 kHz on ``series(HydraulicBrake(), PlanarVehicle())`` (Magic Formula, 1 ms
RK4), braking from 60 to 120 km/h on μ from 0.2 to 1.0 (a 25 × 40 grid), each run 3 s or
until 15 km/h. Timed in the same run:

- **batch on threads** (:func:`vdc.simulation.batch.simulate_batch`, ``backend="threads"``):
  one process, the runs on a thread per core sharing one compiled function, which releases
  the GIL while it runs (deliverable 5 of issue 32: a batch that scales without a process pool);
- **batch on processes** (the default where the system can fork): one forked process per core;
- **one by one**: the same fused, compiled runs in a plain loop;
- **plain-Python RK4** (the naive baseline): a Python loop of RK4 steps over the plant's
  numeric derivative, open loop (no controller at all), 0.5 s of one run, scaled.

The four run in turn, three times (rounds); each ratio is the median of the rounds' (this
shared machine's speed drifts by tens of percent over minutes).
Targets (issue 32): a batch at least 1.85x the throughput of one by one on 2 cores, and at
least 100x that of the plain-Python RK4 loop (time ratios 0.54 and 0.01).

Run:  python benchmarks/bench_batch.py [--runs 1000]
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np
from report import Row, print_rows

from controllers.slip.abs_rule import RuleBasedABS
from vdc import simulate
from vdc.conventions import WHEELS
from vdc.maneuvers import Maneuver
from vdc.plants import HydraulicBrake, PlanarVehicle, series
from vdc.plants.actuators import BAR
from vdc.simulation import Standstill
from vdc.simulation.batch import simulate_batch

PLANT_DT = 1e-3
DURATION = 3.0
PYTHON_SECONDS = 0.5
"""[s] of the run the plain-Python RK4 loop simulates in each round (scaled to a run)."""
CAR = PlanarVehicle()
PLANT = series(HydraulicBrake(), CAR)
LOGGED = ("vx", "x_position", *(f"{kind}_{w}" for kind in ("wheel_speed", "brake_pressure")
                                for w in WHEELS))
"""What each run keeps (a large batch keeps what its metrics need, not every signal)."""


def stops(runs: int) -> list[Maneuver]:
    """``runs`` braking manoeuvres over a grid of friction and speed."""
    frictions = np.linspace(0.2, 1.0, 25)
    speeds = np.linspace(60.0, 120.0, max(1, -(-runs // len(frictions))))
    tests = []
    for speed in speeds:
        for mu in frictions:
            signals = {f"brake_pressure_command_{w}": (
                lambda t: 150 * BAR * np.clip((t - 0.1) / 0.15, 0, 1)) for w in WHEELS}
            signals.update({f"mu_{w}": float(mu) for w in WHEELS})
            tests.append(Maneuver("pressure_braking", signals, DURATION, speed / 3.6))
    return tests[:runs]


def python_rk4(duration: float) -> None:
    """One open-loop run as a Python loop of RK4 steps (no controller)."""
    x, u = PLANT.initial_state(100 / 3.6), PLANT.input_vector()
    for _ in range(round(duration / PLANT_DT)):
        k1 = PLANT.derivative(0, x, u)
        k2 = PLANT.derivative(0, x + PLANT_DT / 2 * k1, u)
        k3 = PLANT.derivative(0, x + PLANT_DT / 2 * k2, u)
        k4 = PLANT.derivative(0, x + PLANT_DT * k3, u)
        x = x + PLANT_DT / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def measure(runs: int = 1000, rounds: int = 3) -> list[Row]:
    """Seconds per run of the batches, one by one, and the plain-Python RK4, as rows."""
    controllers = {"abs": RuleBasedABS(CAR.vehicle, dt=PLANT_DT)}
    options = {"plant_dt": PLANT_DT, "stop": [Standstill(below=15 / 3.6)], "compiled": True,
               "log": LOGGED}
    tests = stops(runs)
    simulate(PLANT, controllers, tests[0], **options)  # builds and compiles outside the timing
    alone = [simulate(PLANT, controllers, test, **options) for test in tests]

    def one_by_one():
        for test in tests:
            simulate(PLANT, controllers, test, **options)

    def batch(backend):
        def run():
            for a, b in zip(alone, simulate_batch(PLANT, controllers, tests, backend=backend,
                                                  **options), strict=True):
                if not np.array_equal(a.outputs, b.outputs):
                    raise RuntimeError(f"a batch run on {backend} differs from the run alone")
        return run

    ways = {"python": lambda: python_rk4(PYTHON_SECONDS), "one by one": one_by_one,
            "threads": batch("threads"), "processes": batch("processes")}
    per = {"python": PYTHON_SECONDS / DURATION}  # the Python loop runs a part of one run
    seconds = {name: [] for name in ways}
    for _ in range(rounds):
        for name, run in ways.items():
            start = time.perf_counter()
            run()
            seconds[name].append((time.perf_counter() - start) / per.get(name, runs))
    python = float(np.median(seconds["python"]))
    simulated = float(np.mean([run.time[-1] + PLANT_DT for run in alone]))
    group = f"{runs} ABS stops x 3 s, 1 kHz, {os.cpu_count()} cores"
    def ratio(name: str, baseline: str) -> float:
        """The median over the rounds of ``name``'s time over ``baseline``'s."""
        return float(np.median([b / a for a, b in zip(seconds[baseline], seconds[name],
                                                      strict=True)]))

    single = float(np.median(seconds["one by one"]))
    rows = [
        Row(group, "plain-Python RK4, open loop (per run, scaled)", python * 1e3, "ms/run"),
        Row(group, "fused compiled, one by one", single * 1e3, "ms/run",
            ratio=ratio("one by one", "python"), versus="plain-Python RK4"),
    ]
    for name in ("threads", "processes"):
        batched = float(np.median(seconds[name]))
        label = f"fused compiled, batch on {os.cpu_count()} {name}"
        rows += [
            Row(group, f"{label} (median of {rounds} rounds)", batched * 1e3, "ms/run",
                ratio=ratio(name, "one by one"), versus="one by one", target=1 / 1.85),
            Row(group, f"{label}, against plain-Python RK4", batched * 1e3, "ms/run",
                ratio=ratio(name, "python"), versus="plain-Python RK4", target=0.01),
        ]
    return rows + [Row(group, "simulated per run (mean)", simulated, "s")]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=1000)
    print_rows(measure(parser.parse_args().runs))


if __name__ == "__main__":
    main()
