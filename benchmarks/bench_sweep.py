"""Benchmark: a sweep of the built-in ``abs_dry`` scenario against its stop run at the engine's
speed.

The engine's speed: the same stop (rule-based ABS at 500 Hz, 0.5 ms RK4, from 100 km/h to
standstill) fused and compiled, run one by one on one plant object after a warm-up — what a
run costs when nothing but the run is paid, read between every :data:`CHUNK` runs of a sweep
(and before and after the tune), each chunk's per-run time over the engine's around it, the
ratio the median of the chunks'. Against it, per run, with one worker:

- ``sweep("abs_dry", ...)`` over ``road.mu`` (the friction is an input of the plant: the runs
  share one plant object and, with the same controllers, one compiled fused loop);
- ``sweep`` over ``vehicle.mass`` (every mass is another plant, built and checked anew, and
  run as a member of the family of the sweep's first plant: the mass is an input of one set of
  expressions, compiled once, :mod:`vdc.plants.parametric`);
- ``sweep`` over the ABS's ``deceleration_threshold``, what a tune of its thresholds runs (one
  plant; the law's threshold is a number of the fused loop's code, lifted likewise);
- ``tune`` of the ABS's deceleration threshold and slip release on the stopping distance, about
  100 runs (differential evolution: 20 candidates a generation, 4 generations, the shipped
  ABS and the best one run again), per run.

Target (issue 32): each within 2x of the engine's per-run time (time ratio ≤ 2). Each chunk
is a sweep of its own, so its first run builds its family (the code is that of the chunk
before, with other numbers: loaded, not compiled).

Run:  python benchmarks/bench_sweep.py [--runs 200] [--mass-runs 200]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
from report import Row, print_rows
from timing import median_seconds

from vdc import simulate
from vdc.scenarios import builtin
from vdc.scenarios.sweep import sweep
from vdc.scenarios.tuning import Tunable, tune
from vdc.simulation import Standstill

GROUP = "sweep of abs_dry, 1 worker, per run"


def engine_seconds(repeats: int) -> float:
    """[s] The stop fused and compiled, one plant, one by one (median after a warm-up)."""
    scenario = builtin("abs_dry").assemble()
    spec = scenario.spec

    def run():
        simulate(scenario.plant, scenario.make_controllers(), scenario.maneuver,
                 plant_dt=spec.plant_step, stop=[Standstill("speed")], compiled=True,
                 fused=True)

    run()
    return median_seconds(run, repeats)


CHUNK = 20
"""Runs of a sweep timed between two readings of the engine: this shared machine's speed
drifts by tens of percent over minutes, so each chunk is compared with the engine around it
and the ratio is the median of the chunks'."""


def sweep_seconds(parameter: str, values) -> tuple[float, int]:
    """([s] per run of a sweep of ``values``, its runs that failed)."""
    start = time.perf_counter()
    result = sweep("abs_dry", [{parameter: float(v)} for v in values])
    failed = int((result.table["status"] != "ok").sum())
    return (time.perf_counter() - start) / len(values), failed


def tune_seconds(generations: int) -> tuple[float, int]:
    """([s] per run of a tune of the ABS's thresholds, its runs)."""
    start = time.perf_counter()
    result = tune("abs_dry", [Tunable("controllers.abs.deceleration_threshold", 12.0, 24.0),
                              Tunable("controllers.abs.slip_release", 0.04, 0.12)],
                  "stopping_distance_m", generations=generations, population=10, seed=1)
    return (time.perf_counter() - start) / result.runs, result.runs


def chunked_ratio(parameter: str, values, engines: list[float],
                  repeats: int) -> tuple[float, float, int]:
    """([s] per run over the whole sweep, the median over its chunks of the per-run time over
    the engine's around the chunk, the runs that failed); the engine's readings are added to
    ``engines``. The chunks are sweeps of :data:`CHUNK` runs each, as a user's sweep of that
    size would run."""
    total, ratios, failed = 0.0, [], 0
    engines.append(engine_seconds(repeats))
    for first in range(0, len(values), CHUNK):
        chunk = values[first:first + CHUNK]
        seconds, lost = sweep_seconds(parameter, chunk)
        engines.append(engine_seconds(repeats))
        ratios.append(seconds / ((engines[-2] + engines[-1]) / 2))
        total, failed = total + seconds * len(chunk), failed + lost
    return total / len(values), float(np.median(ratios)), failed


def measure(runs: int = 200, mass_runs: int = 200, repeats: int = 3) -> list[Row]:
    """The rows: the engine's per-run time and each sweep's, as a ratio to it."""
    # masses this run has not seen: their plants are built anew (their code, up to its numbers,
    # is the engine's, so they load its library, as a user's sweep would)
    masses = np.linspace(1420.0, 1580.0, mass_runs) + np.random.default_rng().uniform(0, 1)
    thresholds = np.linspace(14.0, 22.0, mass_runs)  # [m/s²] what a tune of the ABS tries
    versus = "engine: the stop fused and compiled, one plant"
    rows, engines = [], []
    for parameter, values in (("road.mu", np.linspace(0.4, 1.0, runs)),
                              ("vehicle.mass", masses),
                              ("controllers.abs.deceleration_threshold", thresholds)):
        seconds, ratio, failed = chunked_ratio(parameter, values, engines, repeats)
        failures = f", {failed} failed" if failed else ""
        rows.append(Row(GROUP, f"sweep over {parameter} ({len(values)} runs{failures})",
                        1e3 * seconds, "ms/run", ratio=ratio, versus=versus, target=2.0))
    engines.append(engine_seconds(repeats))
    seconds, tuned = tune_seconds(4 if mass_runs >= 100 else 1)
    engines.append(engine_seconds(repeats))
    rows.append(Row(GROUP, f"tune of the ABS thresholds ({tuned} runs)", 1e3 * seconds,
                    "ms/run", ratio=seconds / ((engines[-2] + engines[-1]) / 2), versus=versus,
                    target=2.0))
    return [Row(GROUP, versus, 1e3 * float(np.median(engines)), "ms/run")] + rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=200)
    parser.add_argument("--mass-runs", type=int, default=200,
                        help="runs of the mass and of the threshold sweeps")
    arguments = parser.parse_args()
    print_rows(measure(arguments.runs, arguments.mass_runs))


if __name__ == "__main__":
    main()
