"""Benchmark: per-step time of the linear MPC and per-solve time of the nonlinear MPC.

Linear MPC: lane keeping on the bicycle model in path-error coordinates at 80 km/h
(:func:`linear_models.path_error_bicycle`), N = 20 at 20 ms, steer bounds ±0.1 rad and a rate
bound of 0.01 rad per step, the path curvature as measured disturbance, closed around the
discrete model for ``--steps`` samples. Compared in the same run with

- cvxpy rebuilt each step (the naive baseline: a new Problem, canonicalised and solved by the
  same OSQP),
- cvxpy with Parameters (the problem canonicalised once, DPP), also on OSQP,

and each as a ratio to ours (both QP forms of ours: condensed and sparse). Nonlinear MPC: an
N = 20 lane change on the nonlinear bicycle with the Magic Formula tyre, per solve for IPOPT,
SQP (qrqp) and RTI (qrqp), warm started along a closed loop, with the NLP compiled to C and on
the CasADi virtual machine.

Targets (issue 5): linear MPC median ≤ 200 µs per step from Python, p99 ≤ 1 ms; NMPC RTI
≤ 2 ms. Medians and 99th percentiles, since the machines are shared and noisy.

Run:  python benchmarks/bench_mpc.py [--steps 400] [--cvxpy-steps 40]
(``pip install cvxpy`` for the comparison; without it those rows are skipped.)
"""

from __future__ import annotations

import argparse
import importlib.util
import time

import numpy as np
from report import Row, print_rows

from controllers.predictive.mpc import LinearMPC
from controllers.predictive.nmpc import NonlinearMPC
from linear_models import discretize, path_error_bicycle
from vdc import simulate
from vdc.maneuvers import Maneuver
from vdc.params import VehicleParams
from vdc.plants import NonlinearBicycle

SPEED = 80 / 3.6
DT = 0.02
HORIZON = 20
STEER_LIMIT = 0.1
STEER_RATE = 0.01
STATE_WEIGHTS = np.diag([1.0, 1.0, 0.01, 0.1])
STEER_WEIGHT = 10.0


def curvature(k: int) -> float:
    """A winding road: radius ±200 m, changing every 2 s."""
    return 1 / 200.0 * np.sign(np.sin(2 * np.pi * k * DT / 4.0))


def model():
    return discretize(path_error_bicycle(VehicleParams(), SPEED), DT)


def run_ours(steps: int, formulation: str) -> np.ndarray:
    plant = model()
    mpc = LinearMPC(plant, HORIZON, STATE_WEIGHTS, [[STEER_WEIGHT]], inputs=("steer_front",),
                    input_bounds={"steer_front": (-STEER_LIMIT, STEER_LIMIT)},
                    rate_bounds={"steer_front": (-STEER_RATE, STEER_RATE)},
                    formulation=formulation)
    a, b = np.asarray(plant.A), np.asarray(plant.B)
    x, times = np.array([0.5, 0.0, 0.0, 0.0]), []
    for k in range(steps):
        start = time.perf_counter()
        solution = mpc.solve(x, disturbance={"path_curvature": curvature(k)})
        times.append(time.perf_counter() - start)
        x = a @ x + b @ np.array([solution.applied[0], curvature(k)])
    statuses = {r.status for r in mpc.log}
    if statuses != {"solved"}:
        print(f"  (our MPC statuses: {statuses})")
    return np.array(times)


def _cvxpy_problem(cp, a, b):
    x0, kappa, previous = cp.Parameter(4), cp.Parameter(), cp.Parameter()
    x, u = cp.Variable((HORIZON + 1, 4)), cp.Variable(HORIZON)
    cost, constraints = 0, [x[0] == x0]
    for k in range(HORIZON):
        cost += cp.quad_form(x[k], STATE_WEIGHTS) + STEER_WEIGHT * cp.square(u[k])
        constraints += [x[k + 1] == a @ x[k] + b[:, 0] * u[k] + b[:, 1] * kappa,
                        cp.abs(u[k]) <= STEER_LIMIT,
                        cp.abs(u[k] - (previous if k == 0 else u[k - 1])) <= STEER_RATE]
    cost += cp.quad_form(x[HORIZON], STATE_WEIGHTS)
    return cp.Problem(cp.Minimize(cost), constraints), (x0, kappa, previous), u


def run_cvxpy(steps: int, rebuild: bool) -> np.ndarray:
    import cvxpy as cp

    plant = model()
    a, b = np.asarray(plant.A), np.asarray(plant.B)
    x, previous, times = np.array([0.5, 0.0, 0.0, 0.0]), 0.0, []
    problem, parameters, u = _cvxpy_problem(cp, a, b)
    for k in range(steps):
        start = time.perf_counter()
        if rebuild:
            problem, parameters, u = _cvxpy_problem(cp, a, b)
        parameters[0].value, parameters[1].value, parameters[2].value = x, curvature(k), previous
        problem.solve(solver=cp.OSQP, warm_start=not rebuild)
        times.append(time.perf_counter() - start)
        previous = float(u.value[0])
        x = a @ x + b @ np.array([previous, curvature(k)])
    return np.array(times)


def run_nmpc(solver: str, compile_: bool) -> np.ndarray:
    plant = NonlinearBicycle()

    def lane(times):
        s = np.clip((times - 0.3) / 1.5, 0.0, 1.0)
        return {"y_position": 3.5 * s * s * (3 - 2 * s)}

    mpc = NonlinearMPC(plant, 0.05, HORIZON, ("steer_front",),
                       {"y_position": 1.0, "yaw_angle": 10.0, "vy": 0.1, "yaw_rate": 1.0},
                       {"steer_front": 1.0}, input_bounds={"steer_front": (-0.06, 0.06)},
                       solver=solver, reference_trajectory=lane, compile=compile_)
    simulate(plant, {"nmpc": mpc}, Maneuver("lane_change", {}, 3.0, 25.0))
    return np.array([r.solve_time for r in mpc.log])


def median_rows(group: str, cases: list[tuple[str, np.ndarray]], reference: str,
                bound: float | None = None) -> list[Row]:
    """Median [µs] of each case (its 99th percentile in the name), the others as ratios to
    ``reference``, which carries the absolute ``bound`` [µs]."""
    medians = {label: float(np.median(times)) for label, times in cases}
    rows = []
    for label, times in cases:
        p99 = float(np.percentile(times, 99)) * 1e6
        own = label == reference
        rows.append(Row(group, f"{label} (p99 {p99:.0f} µs)", medians[label] * 1e6,
                        "µs median", ratio=None if own else medians[label] / medians[reference],
                        versus="" if own else reference, bound=bound if own else None))
    return rows


def measure(steps: int = 400, cvxpy_steps: int = 40) -> list[Row]:
    """Linear MPC per step (ours against cvxpy) and NMPC per solve; the bounds of issue 5 on
    ours: 200 µs per linear MPC step, 2 ms per RTI solve (medians)."""
    ours = "vdc LinearMPC, condensed (OSQP)"
    cases = [(ours, run_ours(steps, "condensed")),
             ("vdc LinearMPC, sparse (OSQP)", run_ours(steps, "sparse"))]
    if importlib.util.find_spec("cvxpy") is not None:
        cases += [("cvxpy with parameters (OSQP)", run_cvxpy(cvxpy_steps, False)),
                  ("cvxpy rebuilt each step (OSQP)", run_cvxpy(cvxpy_steps, True))]
    rows = median_rows("linear MPC, N = 20, per step", cases, ours, 200.0)
    rti = "RTI, compiled (qrqp)"
    nmpc = [(rti, run_nmpc("rti", True)),
            ("RTI, virtual machine (qrqp)", run_nmpc("rti", False)),
            ("SQP to convergence, compiled", run_nmpc("sqp", True)),
            ("IPOPT, compiled", run_nmpc("ipopt", True)),
            ("IPOPT, virtual machine", run_nmpc("ipopt", False))]
    return rows + median_rows("nonlinear MPC, N = 20, per solve", nmpc, rti, 2000.0)


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=400)
    parser.add_argument("--cvxpy-steps", type=int, default=40)
    arguments = parser.parse_args(argv)
    if importlib.util.find_spec("cvxpy") is None:
        print("cvxpy not installed: comparison skipped")
    print_rows(measure(arguments.steps, arguments.cvxpy_steps))
    print("targets: linear MPC median <= 200 µs, p99 <= 1000 µs; NMPC RTI <= 2000 µs")


if __name__ == "__main__":
    main()
