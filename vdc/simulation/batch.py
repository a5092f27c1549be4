"""Many runs of one plant and one set of controllers, on every core.

A fused run (:mod:`vdc.simulation.fused_loop`) spends most of its time in one compiled call per 0.5
s segment. What differs between the runs of a batch is what that generated function takes as
inputs: the manoeuvre's schedules (road friction, the driver's demands), the initial state,
the stop conditions; so every run shares the one function, built and compiled by the first
run. Two ways to spread the runs over the cores:

- ``"processes"`` (where the operating system can fork: Linux, and the default there): the
  workers are forked after the first run and inherit the plant, the controllers, the
  manoeuvres (lambdas too) and the compiled function; each runs its share and sends the
  results back. Nothing in Python is shared, so two cores give nearly twice the throughput.
- ``"threads"``: ctypes releases the GIL during the compiled call, so threads overlap there
  (each thread has its own buffers: :class:`vdc.compiled.NativeFunction`), but a run's Python
  part (the checks of each segment, the log) holds it: less gain, no fork needed.

A batch over controller settings runs as a :func:`vdc.scenarios.sweep.sweep` instead (where
the settings differ only in numbers, its runs still share one function: the laws' numbers are
an input of it, :attr:`vdc.symbolic_law.SymbolicLaw.lifted`). Each run is
:func:`vdc.simulate` itself, so a batch and the same runs one by one give the same results
(tested to the last bit).
"""

from __future__ import annotations

import multiprocessing
import os
import pickle
from collections.abc import Mapping, Sequence
from concurrent.futures import ThreadPoolExecutor

from vdc.errors import ConfigError, ParameterError, SimulationError
from vdc.simulation.loop import simulate
from vdc.simulation.progress import ProgressBar
from vdc.simulation.results import SimResult
from vdc.validation import choice_argument

__all__ = ["BACKENDS", "simulate_batch"]

BACKENDS = ("auto", "processes", "threads")
"""How a batch spreads its runs: "auto" is processes where fork exists, else threads."""

_BATCH: tuple | None = None
"""(plant, controllers, inputs, initial states, options) of the batch being run: set before
the workers fork, so that they inherit it instead of receiving it pickled."""


def _run(index: int):
    """Run ``index`` of the batch; its result, or its error (never raised)."""
    plant, controllers, runs, starts, options = _BATCH
    try:
        return simulate(plant, controllers, runs[index], x0=starts[index], fused=True,
                        **options)
    except Exception as error:  # noqa: BLE001 - recorded per run
        return error


def _run_in_worker(index: int):
    """:func:`_run` in a worker process: an error that cannot be pickled comes back as a
    SimulationError with its text."""
    result = _run(index)
    if isinstance(result, Exception):
        try:
            pickle.dumps(result)
        except Exception:  # noqa: BLE001 - whatever made it unpicklable
            return index, SimulationError(f"{type(result).__name__}: {result}")
    return index, result


def simulate_batch(plant, controllers, inputs: Sequence, *, x0: Sequence | None = None,
                   workers: int | None = None, backend: str = "auto", progress: bool = False,
                   strict: bool = True, **options) -> list[SimResult | Exception]:
    """Run ``plant`` with ``controllers`` once per entry of ``inputs``, on ``workers`` cores.

    Parameters
    ----------
    plant : Plant
    controllers : mapping or sequence of controllers
        One set for every run; every controller must offer a ``symbolic_law`` (the runs are
        fused: no controller's Python ``step`` runs, so the set may be shared).
    inputs : sequence of Maneuver or schedule mappings
        One per run.
    x0 : sequence, optional
        An initial state per run (as :func:`vdc.simulate`'s ``x0``).
    workers : int, optional
        Processes or threads (default: the cores, at most the runs).
    backend : {"auto", "processes", "threads"}
        See the module text.
    progress : bool
        A progress bar over the runs.
    strict : bool
        Raise the first failing run's error (a ``SimulationError`` naming the run, from it);
        with ``False``, a failing run's place in the result holds its exception.
    **options
        :func:`vdc.simulate`'s keywords (``t_final``, ``plant_dt``, ``stop``, ``compiled``,
        ``log_every``, ``log``, ...), the same for every run. A large batch keeps memory and
        the transfer from the workers small with ``log=[...]`` or ``log_every``.

    Returns
    -------
    list
        One :class:`~vdc.simulation.results.SimResult` per run, in the order of ``inputs``.
    """
    global _BATCH
    runs = list(inputs)
    if not runs:
        raise ParameterError("inputs must hold at least one run")
    starts = [None] * len(runs) if x0 is None else list(x0)
    if len(starts) != len(runs):
        raise ParameterError(f"x0 must hold one initial state per run: {len(runs)} inputs, "
                             f"{len(starts)} initial states")
    if "fused" in options:
        raise ConfigError("a batch is always fused; leave out fused=")
    choice_argument("backend", backend, BACKENDS)
    if backend == "auto":
        fork = "fork" in multiprocessing.get_all_start_methods()
        backend = "processes" if fork else "threads"
    workers = min(len(runs), os.cpu_count() or 1) if workers is None else workers
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ParameterError(f"workers must be a whole number >= 1; got {workers!r}")
    named = dict(controllers) if isinstance(controllers, Mapping) else controllers
    _BATCH = (plant, named, runs, starts, options)
    bar = ProgressBar(len(runs), enabled=progress, label="batch", unit="runs")
    try:
        results = [_run(0)]  # alone: it builds and compiles the function the others share
        if isinstance(results[0], ConfigError):  # the set-up, not the run: all would fail
            raise results[0]
        bar.update(1)
        results += _the_others(len(runs), workers, backend, bar)
    finally:
        _BATCH = None
        bar.close()
    if strict:
        for index, result in enumerate(results):
            if isinstance(result, Exception):
                raise SimulationError(f"run {index} of the batch failed: {result}") from result
    return results


def _the_others(count: int, workers: int, backend: str, bar: ProgressBar) -> list:
    """Runs 1 … count − 1, in order."""
    rest = range(1, count)
    if workers == 1 or count == 1:
        results = []
        for index in rest:
            results.append(_run(index))
            bar.update(index + 1)
        return results
    if backend == "threads":
        results = []
        with ThreadPoolExecutor(workers) as pool:
            for done, result in enumerate(pool.map(_run, rest), start=2):
                results.append(result)
                bar.update(done)
        return results
    ordered: dict[int, object] = {}
    chunk = max(1, (count - 1) // (workers * 8))
    with multiprocessing.get_context("fork").Pool(workers) as pool:
        for index, result in pool.imap_unordered(_run_in_worker, rest, chunksize=chunk):
            ordered[index] = result
            bar.update(len(ordered) + 1)
    return [ordered[index] for index in rest]
