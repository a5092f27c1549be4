"""Benchmark: 10 s of PlanarVehicle with the Magic Formula tyre at a 1 ms plant step.

Real-time factors (simulated time / wall time, medians of several repeats) for

- the C-loop limit (:mod:`c_loop`): a C loop around the plant's generated RK4 step, fed the
  inputs of the open-loop run, the floor for this model and integrator;
- plain-Python RK4: a Python loop over plant steps calling the plant's numeric derivative four
  times per step (the naive baseline, same model, same step);
- open loop on the CasADi virtual machine and compiled to C;
- closed loop with a Python controller at 100 Hz (a yaw-rate P controller commanding the yaw
  moment), virtual machine and compiled,

each loop once more without the RK4 stability guard (``stability_guard=False``), for the
guard's cost. Time ratios (issue 18): open loop compiled within 1.2x of the C-loop limit; the
100 Hz Python-controller loop within 1.8x of the open loop compiled; the others against the
plain-Python RK4.

Run:  python benchmarks/bench_simulate.py [--repeats 3] [--duration 10]
"""

from __future__ import annotations

import argparse
from dataclasses import dataclass

import numpy as np
from c_loop import CLoop
from report import Row, print_rows
from timing import interleaved_medians, median_seconds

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


def measure(repeats: int = 3, duration: float = 10.0) -> list[Row]:
    """Real-time factors of the open and closed loops and the baselines of the same run: the
    C-loop limit of this plant (:mod:`c_loop`) and the plain-Python RK4."""
    plant = PlanarVehicle()
    x0 = plant.initial_state(SPEED)

    def open_loop(compiled, guard=True):
        return lambda: simulate(plant, None, STEER, duration, x0=x0, compiled=compiled,
                                stability_guard=guard)

    def closed_loop(compiled, guard=True):
        return lambda: simulate(plant, [YawDamper()], STEER, duration, x0=x0, compiled=compiled,
                                stability_guard=guard)

    group = f"PlanarVehicle + MF, 1 ms RK4, {duration:g} s"
    has_compiler = compiler() is not None
    baseline_duration = min(duration, 1.0)  # the naive loop is slow: time 1 s, scale
    python = median_seconds(lambda: python_rk4(plant, baseline_duration),
                            repeats) * duration / baseline_duration
    seconds = {"plain-Python RK4": python}
    cases = [("open loop, CasADi VM", open_loop(False)),
             ("closed loop 100 Hz, CasADi VM", closed_loop(False)),
             ("open loop, VM, no RK4 guard", open_loop(False, guard=False))]
    if has_compiler:
        for guard in (True, False):  # build and cache the libraries outside the timing
            open_loop(True, guard)()
            closed_loop(True, guard)()
        applied = open_loop(True)().inputs
        limit = CLoop(plant, PLANT_DT)
        cases += [("C-loop limit", lambda: limit.run(x0, applied)),
                  ("open loop, compiled", open_loop(True)),
                  ("closed loop 100 Hz, compiled", closed_loop(True)),
                  ("open loop, compiled, no guard", open_loop(True, guard=False)),
                  ("closed loop 100 Hz, compiled, no guard", closed_loop(True, guard=False))]
    seconds.update(interleaved_medians(dict(cases), repeats))
    targets = {("open loop, compiled", "C-loop limit"): 1.2,
               ("closed loop 100 Hz, compiled", "open loop, compiled"): 1.8}
    rows = []
    for label, time_taken in seconds.items():
        versus = "plain-Python RK4"
        for (case, other), _ in targets.items():
            if case == label:
                versus = other
        ratio = None if label == versus else time_taken / seconds[versus]
        rows.append(Row(group, label, duration / time_taken, "x real time", ratio=ratio,
                        versus="" if ratio is None else versus,
                        target=targets.get((label, versus))))
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=3)
    parser.add_argument("--duration", type=float, default=10.0, help="simulated time [s]")
    arguments = parser.parse_args()
    if compiler() is None:
        print("no C compiler found: compiled cases skipped")
    print_rows(measure(arguments.repeats, arguments.duration))


if __name__ == "__main__":
    main()
