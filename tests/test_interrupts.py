"""Ctrl-C is honoured: a run interrupted keeps what it ran, a sweep exits 130 at once with the
runs that finished, also where the signal lands inside CasADi."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time

import numpy as np
import pandas as pd
import pytest

from vdc import simulate
from vdc.errors import RunInterrupted, SimulationError
from vdc.plants import PlanarVehicle
from vdc.scenarios.sweep import sweep

RUNS = 40
SWEEP = ["abs_ice", "--param", f"road.mu=0.1:0.3:{RUNS}"]
"""40 stops on ice, 0.1-0.3 s each on one core once their code is built: more than 1.5 s of
sweep on two workers (12 were once enough, before the runs got faster)."""
INTERRUPT_AFTER = 1.5  # [s] after the sweep started (its output folder made, its imports done)
STARTS_WITHIN = 60.0  # [s] for the command to import and make its output folder
EXIT_WITHIN = 2.0  # [s] from the signal to the exit
TRIES = 6  # per worker count: each try waits for the imports (2 s) and 1.5 s of sweep


def _interrupt_soon(delay: float) -> threading.Timer:
    timer = threading.Timer(delay, lambda: os.kill(os.getpid(), signal.SIGINT))
    timer.start()
    return timer


def test_ctrl_c_during_a_run_raises_with_the_run_so_far():
    _interrupt_soon(1.5)  # after the plant's functions are built: inside the loop
    start = time.monotonic()
    with pytest.raises(RunInterrupted, match=r"interrupted at t = \d+\.\d+ s") as caught:
        simulate(PlanarVehicle(), None, {"steer_front": 0.02}, t_final=600.0,
                 x0={"vx": 20.0}, compiled=False, fused=False)
    assert time.monotonic() - start < 1.5 + EXIT_WITHIN
    run = caught.value.result
    assert run.stop_reason == "interrupted" and 0.0 < run.time[-1] < 600.0
    assert np.all(np.isfinite(run["yaw_rate"])) and run["yaw_rate"][-1] > 0.0


class _RaisesAt:
    """A controller that raises a plain error of its own at t ≥ ``at``."""

    dt = 0.01
    output_names = ("yaw_moment",)

    def __init__(self, at: float) -> None:
        self.at = at

    def reset(self) -> None:
        pass

    def step(self, t, y, r):
        if t >= self.at:
            raise ZeroDivisionError("a bug in the controller")
        return {"yaw_moment": 0.0}


def test_a_controller_that_raises_is_named_with_its_time_and_the_run_so_far():
    with pytest.raises(SimulationError, match=r"controller 'mine' raised at t = 0\.3000 s: "
                                              r"ZeroDivisionError: a bug in the controller"
                       ) as caught:
        simulate(PlanarVehicle(), {"mine": _RaisesAt(0.3)}, {"steer_front": 0.02},
                 t_final=1.0, x0={"vx": 20.0})
    run = caught.value.result
    # every plant step before the sample that raised
    assert run.time[-1] == pytest.approx(0.299, abs=1e-9) and "error" in run.stop_reason


class _CommandsNothing(_RaisesAt):
    def step(self, t, y, r):
        return {}


def test_a_controller_that_never_sets_its_output_is_refused():
    with pytest.raises(Exception, match=r"controller 'quiet' returned no value for "
                                        r"\['yaw_moment'\] at its first sample"):
        simulate(PlanarVehicle(), {"quiet": _CommandsNothing(1.0)}, {}, t_final=0.1,
                 x0={"vx": 20.0})


@pytest.fixture(scope="module")
def reference():
    """The whole sweep, uninterrupted: what each finished run must equal."""
    from vdc.scenarios.sweep_samples import grid, parse_values

    table = sweep(SWEEP[0], grid({"road.mu": parse_values(f"0.1:0.3:{RUNS}")}), workers=2).table
    return table.set_index("road.mu")


def _interrupted_sweep(tmp_path, workers: int) -> tuple[int, float, pd.DataFrame]:
    """(exit status, seconds from SIGINT to exit, the table written)."""
    out = tmp_path / f"sweep_{workers}"
    command = [sys.executable, "-m", "vdc", "sweep", *SWEEP, "--workers", str(workers),
               "--out", str(out)]
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                               start_new_session=True)
    started = time.monotonic()
    while not out.exists() and time.monotonic() - started < STARTS_WITHIN:
        time.sleep(0.05)  # a loaded machine may take seconds just to import
    time.sleep(INTERRUPT_AFTER)
    signalled = time.monotonic()
    os.killpg(process.pid, signal.SIGINT)  # Ctrl-C in a terminal: the whole process group
    _, error = process.communicate(timeout=30)
    elapsed = time.monotonic() - signalled
    table = pd.read_parquet(out / "sweep.parquet") if (out / "sweep.parquet").exists() else None
    return process.returncode, elapsed, table, error.decode()


@pytest.mark.slow
@pytest.mark.parametrize("workers", [1, 2])
def test_ctrl_c_during_a_sweep_exits_130_at_once_with_the_finished_runs(
        tmp_path, reference, workers):
    for attempt in range(TRIES):
        status, elapsed, table, error = _interrupted_sweep(tmp_path / str(attempt), workers)
        assert status == 130, (attempt, error)
        assert elapsed < EXIT_WITHIN, (attempt, elapsed)
        assert table is not None and len(table) < RUNS, attempt
        assert "Traceback" not in error
        assert f"the {len(table)} runs that finished are in" in error
        for _, row in table.iterrows():  # each kept run is the uninterrupted run itself
            expected = reference.loc[row["road.mu"]]
            assert row["status"] == "ok"
            assert row["stopping_distance_m"] == expected["stopping_distance_m"] or (
                np.isnan(row["stopping_distance_m"])
                and np.isnan(expected["stopping_distance_m"]))
