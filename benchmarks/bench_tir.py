"""Magic Formula 6.1 from a .tir file: evaluation of 10⁶ (κ, α, F_z, γ) points (F_x, F_y, M_z,
M_x, M_y) as a per-point Python loop (the naive baseline, timed on a sample), one vectorised
numpy call, a CasADi function mapped over the batch on the virtual machine, and the same
function compiled to C (when a compiler is present). The numpy call computes every output of
``evaluate`` (radii, contact patch, relaxation lengths too), the CasADi functions only the five.
Not a test: prints medians and ratios.

Run:  python benchmarks/bench_tir.py [--points N] [--repeats R] [--tir FILE]
"""

from __future__ import annotations

import argparse

import casadi as ca
import numpy as np
from report import Row, print_rows
from timing import median_seconds

from vdc.compiled import NativeFunction, compile_function
from vdc.tires import load_tir

OUTPUTS = ("Fx", "Fy", "Mz", "Mx", "My")
CHUNK = 10_000
"""Points per call of the mapped CasADi functions (the batch is a loop over chunks)."""
LOOP_POINTS = 2_000
"""Points of the per-point Python loop (its time is scaled per point)."""



def measure(points: int = 1_000_000, repeats: int = 5,
            tir: str = "MagicFormula61_Parameters") -> list[Row]:
    """ns per point of the .tir Magic Formula: numpy, CasADi VM and compiled C, as ratios to
    the per-point Python loop; raises if the compiled outputs leave numpy's by > 1e-12."""
    tire = load_tir(tir)
    n = max(CHUNK, points - points % CHUNK)
    rng = np.random.default_rng(0)
    kappa, alpha = rng.uniform(-0.5, 0.5, n), rng.uniform(-0.3, 0.3, n)
    load, camber = rng.uniform(1000.0, 9000.0, n), rng.uniform(-0.05, 0.05, n)
    stacked = np.vstack([kappa, alpha, load, camber])

    x = ca.SX.sym("x", 4)
    result = tire.evaluate(x[0], x[1], x[2], x[3])
    point = ca.Function("tir_point", [x], [ca.vertcat(*(result[name] for name in OUTPUTS))])
    mapped = point.map(CHUNK, "serial")
    compiled = compile_function(mapped)

    def over_chunks(function):
        for start in range(0, n, CHUNK):
            function(stacked[:, start:start + CHUNK])

    def loop():
        for i in range(LOOP_POINTS):
            tire.evaluate(float(kappa[i]), float(alpha[i]), float(load[i]), float(camber[i]))

    seconds = {
        "Python loop (per point)": median_seconds(loop, 3) / LOOP_POINTS,
        "numpy, one call": median_seconds(
            lambda: tire.evaluate(kappa, alpha, load, camber), repeats) / n,
        "CasADi VM, mapped": median_seconds(lambda: over_chunks(mapped), repeats) / n,
    }
    if isinstance(compiled, NativeFunction):
        seconds["compiled C, mapped"] = median_seconds(lambda: over_chunks(compiled.views),
                                                       repeats) / n
    check = np.asarray(compiled(stacked[:, :CHUNK])[0])
    numeric = tire.evaluate(kappa[:CHUNK], alpha[:CHUNK], load[:CHUNK], camber[:CHUNK])
    worst = max(np.max(np.abs(check[i] - numeric[name]) / (1 + np.abs(numeric[name])))
                for i, name in enumerate(OUTPUTS))
    if worst > 1e-12:
        raise RuntimeError(f"compiled and numpy Magic Formula differ by {worst:.3g}")
    baseline = seconds["Python loop (per point)"]
    group = f".tir MF {tire.version}: {', '.join(OUTPUTS)}, {n} points"
    return [Row(group, name, value * 1e9, "ns/point",
                ratio=None if value == baseline else value / baseline,
                versus="" if value == baseline else "Python loop")
            for name, value in seconds.items()]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=1_000_000)
    parser.add_argument("--repeats", type=int, default=5)
    parser.add_argument("--tir", default="MagicFormula61_Parameters")
    arguments = parser.parse_args()
    print_rows(measure(arguments.points, arguments.repeats, arguments.tir))


if __name__ == "__main__":
    main()
