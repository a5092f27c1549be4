"""Tyre evaluation speed: per-point Python calls vs one vectorised numpy call vs a CasADi
function mapped over the batch (the path plants use). Not a test: prints medians and ratios.

Run:  python benchmarks/bench_tires.py [--points N] [--repeats R]
"""

from __future__ import annotations

import argparse

import casadi as ca
import numpy as np
from report import Row, print_rows
from timing import median_seconds

from vdc.tires import BrushTire, DugoffTire, MagicFormula, TMeasyTire


def measure(points: int = 20_000, repeats: int = 7) -> list[Row]:
    """µs per point of each tyre model: vectorised numpy and a mapped CasADi function, as
    ratios to a per-point Python loop (timed on at most 2000 points)."""
    rng = np.random.default_rng(0)
    kappa = rng.uniform(-1, 1, points)
    alpha = rng.uniform(-0.3, 0.3, points)
    load = rng.uniform(1000, 8000, points)
    stacked = np.vstack([kappa, alpha, load])
    loop_points = min(points, 2000)
    rows = []
    for name, model in (("MagicFormula", MagicFormula()), ("Dugoff", DugoffTire()),
                        ("Brush", BrushTire()), ("TMeasy", TMeasyTire())):
        x = ca.SX.sym("x", 3)
        mapped = ca.Function("tire", [x], [ca.vertcat(*model.forces(x[0], x[1], x[2], 0.9))]
                             ).map(points, "serial")

        def loop(model=model):
            for i in range(loop_points):
                model.forces(float(kappa[i]), float(alpha[i]), float(load[i]), 0.9)

        loop_time = median_seconds(loop, max(3, repeats // 2)) / loop_points
        numpy_time = median_seconds(lambda m=model: m.forces(kappa, alpha, load, 0.9),
                                    repeats) / points
        casadi_time = median_seconds(lambda f=mapped: f(stacked), repeats) / points
        group = f"tyre forces, {points} points"
        rows += [Row(group, f"{name}, Python loop per point", loop_time * 1e6, "µs/point"),
                 Row(group, f"{name}, numpy vectorised", numpy_time * 1e6, "µs/point",
                     ratio=numpy_time / loop_time, versus="Python loop"),
                 Row(group, f"{name}, CasADi map", casadi_time * 1e6, "µs/point",
                     ratio=casadi_time / loop_time, versus="Python loop")]
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=20_000)
    parser.add_argument("--repeats", type=int, default=7)
    arguments = parser.parse_args()
    print_rows(measure(arguments.points, arguments.repeats))


if __name__ == "__main__":
    main()
