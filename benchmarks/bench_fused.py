"""Benchmark: fused closed loops against the C-loop limit of the same plant.

Two closed loops on ``series(HydraulicBrake(), PlanarVehicle())`` (Magic Formula, 1 ms RK4),
each run compiled three ways, medians of repeated runs taken in turn:

- **fused** (``simulate(..., fused=True)``): plant and controller in one generated function
  per 0.5 s segment (:mod:`vdc.simulation.fused_loop`);
- **numeric** (``fused=False``): the controller's Python ``step`` once per period;
- **C-loop limit (plant and laws)** (:class:`c_loop_laws.ClosedCLoop`): a C loop around the
  plant's generated RK4 step and the controllers' generated laws, from the same schedules, so
  it computes the same run (checked) with no guard, no checks and no Python: the floor for
  this model, integrator and controllers, which the fused run is measured against (issue 32);
- **C-loop limit (plant only)** (:class:`c_loop.CLoop`): a C loop around the plant's RK4 step
  alone, fed the inputs the fused run applied (checked), for information: the laws' share.

Cases: rule-based ABS at 1 kHz braking from 100 km/h on μ = 0.8 down to 15 km/h (where ABS
judging ends); LQR ESC at 100 Hz through the 270° sine with dwell at 80 km/h.

Run:  python benchmarks/bench_fused.py [--repeats 5]
"""

from __future__ import annotations

import argparse

import numpy as np
from c_loop import CLoop
from c_loop_laws import ClosedCLoop
from report import Row, print_rows
from timing import interleaved_medians

from controllers.slip.abs_rule import RuleBasedABS
from controllers.yaw.esc import ESC
from vdc import simulate
from vdc.compiled import compiler
from vdc.conventions import WHEELS
from vdc.maneuvers import Maneuver
from vdc.maneuvers.fmvss126 import sine_with_dwell_test
from vdc.plants import HydraulicBrake, PlanarVehicle, series
from vdc.plants.actuators import BAR
from vdc.simulation import Standstill

PLANT_DT = 1e-3
CAR = PlanarVehicle()
PLANT = series(HydraulicBrake(), CAR)


def _abs_case():
    signals = {f"brake_pressure_command_{w}": (
        lambda t: 150 * BAR * np.clip((t - 0.1) / 0.15, 0, 1)) for w in WHEELS}
    signals.update({f"mu_{w}": 0.8 for w in WHEELS})
    test = Maneuver("pressure_braking", signals, 10.0, 100 / 3.6)
    return ("rule-based ABS 1 kHz, stop 100 to 15 km/h",
            lambda: {"abs": RuleBasedABS(CAR.vehicle, dt=PLANT_DT)}, test,
            {"stop": [Standstill(below=15 / 3.6)]})


def _esc_case():
    test = sine_with_dwell_test(CAR.vehicle, 270.0, 80.0, None)
    return ("LQR ESC 100 Hz, 270 deg sine with dwell",
            lambda: {"esc": ESC(CAR.bicycle_parameters(), upper="lqr")}, test, {})


def measure(repeats: int = 5) -> list[Row]:
    """Rows of the fused, numeric and C-loop runs of both cases."""
    if compiler() is None:
        return [Row("fused closed loop", "no C compiler: skipped", float("nan"), "x")]
    rows = []
    for label, controllers, test, options in (_abs_case(), _esc_case()):
        built = controllers()  # designed once: simulate resets them for every run

        def run(fused, guard=True, built=built, test=test, options=options):
            return simulate(PLANT, built, test, plant_dt=PLANT_DT, compiled=True,
                            fused=fused, stability_guard=guard, **options)

        fused_run = run(True)  # builds and caches the C code outside the timing
        run(False)
        loop = CLoop(PLANT, PLANT_DT)
        x0, applied = fused_run.states[0], fused_run.inputs
        states, _ = loop.run(x0, applied)
        gap = np.max(np.abs(states[:-1] - fused_run.states[1:]) / (1 + np.abs(states[:-1])))
        if gap > 1e-9:
            raise RuntimeError(f"the C loop does not reproduce the fused run ({gap:.3g})")
        simulated = fused_run.time[-1] + PLANT_DT
        closed = ClosedCLoop(PLANT, controllers(), test, PLANT_DT)
        ticks = fused_run.time.size // closed.period  # the whole ticks before the stop
        closed_states, _ = closed.run(ticks)
        steps = ticks * closed.period
        gap = np.max(np.abs(closed_states[:steps - 1] - fused_run.states[1:steps])
                     / (1 + np.abs(closed_states[:steps - 1])))
        if gap > 1e-9:
            raise RuntimeError(f"the closed C loop does not reproduce the fused run ({gap:.3g})")
        run(True, guard=False)
        medians = interleaved_medians({
            "closed limit": lambda closed=closed, ticks=ticks: closed.run(ticks),
            "limit": lambda loop=loop, x0=x0, u=applied: loop.run(x0, u),
            "fused": lambda run=run: run(True),
            "unguarded": lambda run=run: run(True, guard=False),
            "numeric": lambda run=run: run(False)}, repeats)
        limit, fused, unguarded, numeric = (medians[name] for name in (
            "limit", "fused", "unguarded", "numeric"))
        closed_limit = medians["closed limit"] * simulated / (steps * PLANT_DT)
        versus = "C-loop limit (plant and laws)"
        rows += [
            Row(label, versus, simulated / closed_limit, "x real time"),
            Row(label, "C-loop limit (plant only)", simulated / limit, "x real time",
                ratio=limit / closed_limit, versus=versus),
            Row(label, "fused, compiled", simulated / fused, "x real time",
                ratio=fused / closed_limit, versus=versus, target=1.3),
            Row(label, "fused, compiled, no RK4 guard", simulated / unguarded, "x real time",
                ratio=unguarded / closed_limit, versus=versus),
            Row(label, "numeric (Python controller), compiled", simulated / numeric,
                "x real time", ratio=numeric / closed_limit, versus=versus),
        ]
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5)
    print_rows(measure(parser.parse_args().repeats))


if __name__ == "__main__":
    main()
