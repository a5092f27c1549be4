"""Tyre evaluation speed: per-point Python calls vs one vectorised numpy call vs a CasADi
function mapped over the batch (the path plants use). Not a test: prints medians and ratios.

Run:  python benchmarks/bench_tires.py [--points N] [--repeats R]
"""

from __future__ import annotations

import argparse

import casadi as ca
import numpy as np
from timing import median_seconds

from vdc.tires import BrushTire, DugoffTire, MagicFormula, TMeasyTire


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=20_000)
    parser.add_argument("--repeats", type=int, default=7)
    arguments = parser.parse_args()
    rng = np.random.default_rng(0)
    n = arguments.points
    kappa = rng.uniform(-1, 1, n)
    alpha = rng.uniform(-0.3, 0.3, n)
    load = rng.uniform(1000, 8000, n)
    stacked = np.vstack([kappa, alpha, load])
    loop_points = min(n, 2000)
    print(f"{n} points, median of {arguments.repeats} runs (loop timed on {loop_points} points)")
    print(f"{'model':14s} {'loop [us/pt]':>13s} {'numpy [us/pt]':>14s} {'casadi map':>11s}"
          f" {'numpy/loop':>11s} {'casadi/loop':>12s}")
    for name, model in (("MagicFormula", MagicFormula()), ("Dugoff", DugoffTire()),
                        ("Brush", BrushTire()), ("TMeasy", TMeasyTire())):
        x = ca.SX.sym("x", 3)
        mapped = ca.Function("tire", [x], [ca.vertcat(*model.forces(x[0], x[1], x[2], 0.9))]
                             ).map(n, "serial")

        def loop(model=model):
            for i in range(loop_points):
                model.forces(float(kappa[i]), float(alpha[i]), float(load[i]), 0.9)

        loop_time = median_seconds(loop, max(3, arguments.repeats // 2)) / loop_points
        numpy_time = median_seconds(lambda m=model: m.forces(kappa, alpha, load, 0.9),
                                     arguments.repeats) / n
        casadi_time = median_seconds(lambda f=mapped: f(stacked), arguments.repeats) / n
        print(f"{name:14s} {loop_time * 1e6:13.2f} {numpy_time * 1e6:14.3f} "
              f"{casadi_time * 1e6:11.3f} {loop_time / numpy_time:10.0f}x "
              f"{loop_time / casadi_time:11.0f}x")


if __name__ == "__main__":
    main()
