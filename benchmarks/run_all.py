"""Every benchmark of the project in one run: a JSON file and a Markdown table of ratios.

Each benchmark measures its cases and the baselines they are compared with in the same run
(the C-loop limit of the plant, the plain-Python RK4, the same runs one by one for a batch,
cvxpy for the MPC, a per-point Python loop for the tyres), so the ratios hold on any machine
while the absolute figures move with it. Shared machines are noisy: every time is a median
of repeats.

Run:  python benchmarks/run_all.py [--quick] [--out benchmarks/results]
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from pathlib import Path

import bench_batch
import bench_cli
import bench_exponential
import bench_fused
import bench_mpc
import bench_ride
import bench_sensors
import bench_simulate
import bench_sweep
import bench_tir
import bench_tires
import readme_table
from report import markdown_table

HERE = Path(__file__).resolve().parent


def benchmarks(quick: bool) -> dict:
    """Name → a function measuring that benchmark's rows (smaller sizes with ``quick``)."""
    repeats = 3 if quick else 7
    return {
        "simulate": lambda: bench_simulate.measure(repeats, 2.0 if quick else 10.0),
        "exponential": lambda: bench_exponential.measure(3 if quick else 5),
        "fused": lambda: bench_fused.measure(repeats),
        "sensors": lambda: bench_sensors.measure(repeats),
        "batch": lambda: bench_batch.measure(100 if quick else 1000),
        "sweep": lambda: bench_sweep.measure(40 if quick else 200, 5 if quick else 200),
        "mpc": lambda: bench_mpc.measure(100 if quick else 400, 20 if quick else 40),
        "ride": lambda: bench_ride.measure(1 if quick else 3),
        "tires": lambda: bench_tires.measure(5_000 if quick else 20_000, repeats),
        "tir": lambda: bench_tir.measure(100_000 if quick else 1_000_000, repeats),
        "cli": lambda: bench_cli.measure(repeats),
    }


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller sizes, 3 repeats")
    parser.add_argument("--out", type=Path, default=HERE / "results")
    parser.add_argument("--only", nargs="*", help="run only these benchmarks")
    arguments = parser.parse_args(argv)
    selected = benchmarks(arguments.quick)
    if arguments.only:
        unknown = sorted(set(arguments.only) - set(selected))
        if unknown:
            parser.error(f"unknown benchmark {unknown[0]!r}; choose from {sorted(selected)}")
        selected = {name: selected[name] for name in arguments.only}
    rows, seconds = [], {}
    for name, measure in selected.items():
        print(f"[{name}] ...", file=sys.stderr, flush=True)
        start = time.perf_counter()
        rows += measure()
        seconds[name] = round(time.perf_counter() - start, 1)
    arguments.out.mkdir(parents=True, exist_ok=True)
    header = {"date": time.strftime("%Y-%m-%d %H:%M"), "python": platform.python_version(),
              "machine": platform.machine(), "processor": platform.processor(),
              "quick": arguments.quick, "seconds_per_benchmark": seconds}
    (arguments.out / "results.json").write_text(json.dumps(
        {**header, "rows": [row.to_dict() for row in rows]}, indent=1))
    table = markdown_table(rows)
    (arguments.out / "results.md").write_text(
        f"# Benchmarks ({header['date']}, Python {header['python']}, {header['machine']}"
        f"{', quick' if arguments.quick else ''})\n\nTime ratio: this case's time over "
        "the baseline's (< 1 is faster), measured in the same run; medians.\n\n" + table)
    print(table)
    print(f"written to {arguments.out}", file=sys.stderr)
    if not arguments.quick and not arguments.only and arguments.out == HERE / "results":
        readme_table.rewrite()  # the README quotes the last full run, never an older one
        print(f"and the table of {readme_table.README}", file=sys.stderr)


if __name__ == "__main__":
    main()
