"""A sweep on a real Dask cluster (two worker processes on loopback) gives the table of the
sweep run here, and loses no run when a worker dies in the middle of it."""

from __future__ import annotations

import os
import signal
import threading
import time

import pandas as pd
import pytest

from vdc.errors import ConfigError
from vdc.scenarios.sweep import sweep
from vdc.scenarios.sweep_samples import grid

distributed = pytest.importorskip("dask.distributed")  # in the test extra: runs in CI

SAMPLES = grid({"maneuver.speed_kph": [50, 60, 70, 80, 90, 100]})
KILL_TIMEOUT = 60.0
"""[s] How long the killer waits for a worker to be busy."""


def _kill_a_busy_worker(client, pids: dict, killed: list) -> None:
    """Kill (SIGKILL) the process of the first worker seen running a task."""
    deadline = time.monotonic() + KILL_TIMEOUT
    while time.monotonic() < deadline:
        busy = [address for address, tasks in client.processing().items() if tasks]
        if busy:
            os.kill(pids[busy[0]], signal.SIGKILL)
            killed.append(busy[0])
            return
        time.sleep(0.05)


def test_a_sweep_on_a_dask_cluster_loses_no_run_when_a_worker_dies():
    here = sweep("step_steer", SAMPLES)
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster, \
            distributed.Client(cluster.scheduler_address) as client:
        pids = client.run(os.getpid)
        killed: list = []
        killer = threading.Thread(target=_kill_a_busy_worker, args=(client, pids, killed))
        killer.start()
        remote = sweep("step_steer", SAMPLES, scheduler=cluster.scheduler_address)
        killer.join()
    assert killed, "no worker was killed during the sweep"
    assert list(remote.table["status"]) == ["ok"] * len(SAMPLES)  # every run, once
    pd.testing.assert_frame_equal(remote.table, here.table, check_exact=True)


def test_a_scheduler_that_does_not_answer_is_a_configuration_error(monkeypatch):
    monkeypatch.setattr("vdc.scenarios.sweep.DASK_CONNECT_TIMEOUT", 1.0)
    with pytest.raises(ConfigError, match="no Dask scheduler answers at 'tcp://127.0.0.1:9'"):
        sweep("step_steer", SAMPLES[:1], scheduler="tcp://127.0.0.1:9")


@pytest.mark.slow
def test_ctrl_c_during_a_dask_sweep_keeps_the_finished_runs_and_cancels_the_rest():
    from vdc.errors import RunInterrupted

    samples = grid({"maneuver.speed_kph": list(range(40, 125, 5))})  # 17 runs, ~0.5 s each
    here = sweep("step_steer", samples).table.set_index("maneuver.speed_kph")
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=True,
                                  host="127.0.0.1", dashboard_address=None) as cluster, \
            distributed.Client(cluster.scheduler_address) as client:
        client.run(lambda: __import__("vdc.scenarios"))  # warm workers: runs finish soon
        timer = threading.Timer(1.5, lambda: os.kill(os.getpid(), signal.SIGINT))
        timer.start()
        with pytest.raises(RunInterrupted, match="sweep interrupted after") as caught:
            sweep("step_steer", samples, scheduler=cluster.scheduler_address)
        interrupted = time.monotonic()
        while any(client.processing().values()) and time.monotonic() - interrupted < 10.0:
            time.sleep(0.05)
        assert not any(client.processing().values())  # the queued runs were cancelled
    partial = caught.value.result.table
    assert len(partial) < len(samples)
    for _, row in partial.iterrows():  # each kept run is the run made here
        assert row["status"] == "ok"
        assert row["yaw_rate_overshoot"] == here.loc[row["maneuver.speed_kph"],
                                                      "yaw_rate_overshoot"]
