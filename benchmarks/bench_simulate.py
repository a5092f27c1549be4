"""Benchmark: 10 s of PlanarVehicle with the Magic Formula tyre at a 1 ms plant step.

Prints real-time factors (simulated time / wall time, medians of several repeats) for

- plain-Python RK4: a Python loop over plant steps calling the plant's numeric derivative four
  times per step (the naive baseline, same model, same step);
- open loop on the CasADi virtual machine and compiled to C;
- closed loop with a Python controller at 100 Hz (a yaw-rate P controller commanding the yaw
  moment), virtual machine and compiled,

and each as a ratio to the baseline; each loop once more without the RK4 stability
guard (``stability_guard=False``), for the guard's cost. Targets (issue 4): open loop >= 100x
real time on the virtual machine and >= 500x compiled; closed loop at 100 Hz >= 100x.

Run:  python benchmarks/bench_simulate.py [--repeats 3] [--duration 10]
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass

import numpy as np
from timing import median_seconds

from vdc import simulate
from vdc.compiled import compiler
from vdc.plants import PlanarVehicle

PLANT_DT = 1e-3
SPEED = 80 / 3.6
STEER = {"steer_front": lambda t: 0.03 * np.sin(2 * np.pi * 0.5 * t)}


@dataclass
class YawDamper:
    """A 100 Hz Python controller: M_z = −k r."""

    gain: float = 2000.0
    dt: float = 0.01
    output_names: tuple[str, ...] = ("yaw_moment",)

    def reset(self) -> None:
        pass

    def step(self, t, y, r):
        return {"yaw_moment": -self.gain * y["yaw_rate"]}


def python_rk4(plant: PlanarVehicle, duration: float) -> None:
    """The naive baseline: one Python iteration (four derivative calls) per plant step."""
    x = plant.initial_state(SPEED)
    u = plant.input_vector()
    steer = plant.input_names.index("steer_front")
    for k in range(round(duration / PLANT_DT)):
        u[steer] = STEER["steer_front"](k * PLANT_DT + PLANT_DT / 2)
        k1 = plant.derivative(0, x, u)
        k2 = plant.derivative(0, x + PLANT_DT / 2 * k1, u)
        k3 = plant.derivative(0, x + PLANT_DT / 2 * k2, u)
        k4 = plant.derivative(0, x + PLANT_DT * k3, u)
        x = x + PLANT_DT / 6 * (k1 + 2 * k2 + 2 * k3 + k4)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--duration", type=float, default=10.0, help="simulated time [s]")
    arguments = parser.parse_args()
    duration, repeats = arguments.duration, arguments.repeats
    plant = PlanarVehicle()
    x0 = plant.initial_state(SPEED)

    def open_loop(compiled, guard=True):
        return lambda: simulate(plant, None, STEER, duration, x0=x0, compiled=compiled,
                                stability_guard=guard)

    def closed_loop(compiled, guard=True):
        return lambda: simulate(plant, [YawDamper()], STEER, duration, x0=x0, compiled=compiled,
                                stability_guard=guard)

    has_compiler = compiler() is not None
    if has_compiler:  # build and cache the libraries outside the timing
        for guard in (True, False):
            open_loop(True, guard)()
            closed_loop(True, guard)()
    baseline_duration = min(duration, 1.0)  # the naive loop is slow: time 1 s, scale
    baseline = median_seconds(lambda: python_rk4(plant, baseline_duration), repeats)
    baseline_factor = baseline_duration / baseline
    rows = [("plain-Python RK4 (baseline)", baseline_factor)]
    cases = [("open loop, CasADi VM", open_loop(False)),
             ("closed loop 100 Hz, CasADi VM", closed_loop(False))]
    if has_compiler:
        cases += [("open loop, compiled", open_loop(True)),
                  ("closed loop 100 Hz, compiled", closed_loop(True))]
    cases += [("open loop, VM, no RK4 guard", open_loop(False, guard=False)),
              ("closed loop 100 Hz, VM, no RK4 guard", closed_loop(False, guard=False))]
    if has_compiler:
        cases += [("open loop, compiled, no guard", open_loop(True, guard=False)),
                  ("closed loop 100 Hz, compiled, no guard", closed_loop(True, guard=False))]
    for label, run in cases:
        rows.append((label, duration / median_seconds(run, repeats)))
    print(f"PlanarVehicle + MagicFormula, plant step {PLANT_DT * 1e3:g} ms, {duration:g} s "
          f"simulated, median of {repeats}")
    print(f"{'case':<40}{'x real time':>12}{'vs baseline':>13}")
    for label, factor in rows:
        print(f"{label:<40}{factor:>12.1f}{factor / baseline_factor:>12.1f}x")
    if not has_compiler:
        print("no C compiler found: compiled cases skipped")


if __name__ == "__main__":
    main()
