"""Sweeps: one scenario run over many values of its parameters, one table row per run.

``sweep(scenario, samples)`` runs the scenario once per sample (a mapping of parameter paths
such as ``"road.mu"`` to values, from :mod:`vdc.scenarios.sweep_samples`), each on a fresh
copy of the scenario's tables, and gathers a tidy table: the parameters, every metric, the
verdict, and a status. A run that raises (a value the scenario refuses, a rollover, a solver
failure) is recorded with its error and never stops the sweep. Runs go to a process pool of
``workers`` processes (each run is independent and deterministic, so the table is the same as
one by one, bit for bit; runs lost with a broken pool are run again here), or to a Dask
cluster (``scheduler``: its address or a
``dask.distributed.Client``; ``pip install "vdc[distributed]"``), where a run on a worker that
dies is run again on another, with a progress bar.

The sweep itself is checked before any run: a parameter path that no sample can set is an
error naming it.
"""

from __future__ import annotations

import copy
import logging
import pickle
import signal
import threading
from collections.abc import Mapping, Sequence
from concurrent.futures import ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from pathlib import Path
from typing import TYPE_CHECKING

from vdc.errors import ConfigError, RunInterrupted
from vdc.scenarios import ScenarioTables, scenario_tables
from vdc.scenarios.table_files import NO_UNIT, parameter_unit, write_table
from vdc.simulation import interrupts
from vdc.simulation.progress import ProgressBar

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["SweepResult", "sweep"]

logger = logging.getLogger(__name__)

STATUS_OK, STATUS_ERROR = "ok", "error"
"""The status of a run: it ran (whatever its verdict), or it raised."""


def scenario_source(scenario) -> ScenarioTables:
    """The tables of ``scenario``: a mapping as given (named by its ``name``), else the file or
    built-in scenario it names, read."""
    if isinstance(scenario, Mapping):
        return ScenarioTables(str(scenario.get("name", "scenario")), dict(scenario), "a table",
                              None)
    return scenario_tables(scenario)


def with_values(tables: Mapping, values: Mapping[str, object]) -> dict:
    """A deep copy of the scenario ``tables`` with each ``"a.b.c"`` path set to its value
    (missing tables created; a path through a value that is no table is a ConfigError)."""
    tables = copy.deepcopy(dict(tables))
    for path, value in values.items():
        *parents, key = path.split(".")
        table = tables
        for part in parents:
            table = table.setdefault(part, {})
            if not isinstance(table, dict):
                raise ConfigError(f"parameter {path!r}: {part!r} is a value in the scenario, "
                                  "not a table")
        table[key] = value
    return tables


def _is_number(value) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _same_code(samples: Sequence[Mapping]) -> list[bool]:
    """Per sample, whether it differs from the first only in numbers: a different text (a tyre
    file, a controller, an integrator) or flag is other code."""
    def code_settings(sample):
        return {path: value for path, value in sample.items() if not _is_number(value)}

    first = code_settings(samples[0])
    return [code_settings(sample) == first for sample in samples]


def _batch(samples: Sequence[Mapping]) -> int:
    """The runs of the sweep that differ from the first only in numbers (:func:`_same_code`),
    for the compile policy (:func:`vdc.simulation.wiring.batch_of`): their plants and fused
    loops have the same generated code up to its numbers (:func:`vdc.compiled.lift_constants`),
    so what the first compiles the others load. The whole sweep's count, whatever the workers:
    every process then decides alike, so a sweep on a pool is the sweep one by one, bit for
    bit."""
    return sum(_same_code(samples))


def _templates(samples: Sequence[Mapping]) -> list[Mapping | None]:
    """Per sample, the sample whose plant is the template of its own (:func:`_run_one`): the
    sweep's first where both differ only in numbers (:func:`_same_code`) and the sweep has more
    than one such run, else ``None``. The same for every run, whichever worker runs it, so a
    sweep on a pool is the sweep one by one, bit for bit."""
    same = _same_code(samples)
    if sum(same) < 2:
        return [None] * len(samples)
    return [samples[0] if alike else None for alike in same]


_TEMPLATE_SPECS: dict[bytes, object] = {}
"""The template scenarios parsed in this process, by their source and sample."""


def _template_spec(source: ScenarioTables, template: Mapping | None):
    """``template``'s scenario, parsed once per process (``None`` for no template)."""
    from vdc.scenarios.spec import parse_spec

    if template is None:
        return None
    key = pickle.dumps((source.source, source.tables, dict(template)))
    if key not in _TEMPLATE_SPECS:
        if len(_TEMPLATE_SPECS) >= KEPT_TEMPLATES:
            _TEMPLATE_SPECS.clear()
        _TEMPLATE_SPECS[key] = parse_spec(with_values(source.tables, template), source.source,
                                          source.folder)
    return _TEMPLATE_SPECS[key]


KEPT_TEMPLATES = 8
"""Template scenarios kept per process (a tune's cases and a sweep's few)."""


def _run_one(source: ScenarioTables, values: Mapping[str, object], batch: int = 1,
             template: Mapping | None = None) -> dict:
    """One run of the sweep: its metrics and verdict, or the error it raised. ``batch``: the
    runs of the sweep whose code is this one's (:func:`_batch`); ``template``: the sample
    whose plant's family this run's joins, the numbers in which they differ inputs of one set
    of expressions (:func:`vdc.scenarios.assembly.numbers_from`), or ``None``."""
    from vdc.scenarios import Scenario
    from vdc.scenarios.assembly import numbers_from
    from vdc.scenarios.spec import parse_spec
    from vdc.simulation.wiring import batch_of

    try:
        with interrupts.watching(), batch_of(batch), \
                numbers_from(_template_spec(source, template)):
            spec = parse_spec(with_values(source.tables, values), source.source,
                              source.folder)
            result = Scenario(spec).run()
    except Exception as error:  # noqa: BLE001 - a sweep records every failure of a run
        if interrupts.interrupted(error):  # Ctrl-C that CasADi turned into an error
            raise KeyboardInterrupt from error
        return {"status": STATUS_ERROR, "error": f"{type(error).__name__}: {error}"}
    unjudged = "; ".join(f"{name} could not judge: {reason}"
                         for name, reason in result.unjudged.items())
    return {"status": STATUS_OK, "error": unjudged, "passed": bool(result.passed),
            "metrics": {name: float(m.value) for name, m in result.metrics.items()},
            "units": {name: m.unit for name, m in result.metrics.items()}}


def _check(source: ScenarioTables, samples: Sequence[Mapping]) -> None:
    """Raise if no sample makes a scenario the parser accepts (a misspelt path, say)."""
    from vdc.scenarios.spec import parse_spec

    first_error = None
    for values in samples:
        try:
            parse_spec(with_values(source.tables, values), source.source, source.folder)
            return
        except ConfigError as error:
            first_error = first_error or error
    raise ConfigError(f"no sample of the sweep gives a valid scenario; the first says: "
                      f"{first_error}")


@dataclass(frozen=True)
class SweepResult:
    """The runs of a sweep: one row per sample, in the order of the samples.

    Parameters
    ----------
    scenario : str
        The scenario.
    parameters : tuple of str
        The paths varied.
    metrics : tuple of str
        The metrics.
    """

    scenario: str
    parameters: tuple[str, ...]
    metrics: tuple[str, ...]
    units: dict[str, str]
    """Column → unit: each parameter's (its setting's; empty where unknown) and each
    metric's; ``-`` for the verdict, status and error columns. Also
    ``table.attrs["units"]``."""
    table: pd.DataFrame
    """Columns: the parameters, the metrics, ``passed``, ``status`` and ``error``."""

    @property
    def failed_runs(self) -> pd.DataFrame:
        """The rows of runs that raised."""
        return self.table[self.table["status"] == STATUS_ERROR]

    def save(self, path: str | Path) -> Path:
        """Write the table with a unit per column (:mod:`vdc.scenarios.table_files`):
        ``.parquet`` (pyarrow, ``pip install "vdc[parquet]"``; units in the fields' metadata)
        or ``.csv`` (a row of units under the names). :func:`~vdc.scenarios.table_files.read_table`
        reads it back.

        Parameters
        ----------
        path : str or path
            The file.
        """
        return write_table(self.table, self.units, path)


def sweep(scenario, samples: Sequence[Mapping[str, object]], *, workers: int = 1,
          progress: bool = False, scheduler=None) -> SweepResult:
    """Run ``scenario`` once per sample and tabulate the metrics.

    Parameters
    ----------
    scenario : str, path or mapping
        A built-in scenario name, a scenario file, or a scenario's tables.
    samples : sequence of mappings
        Parameter path → value per run (:mod:`vdc.scenarios.sweep_samples`).
    workers : int
        Processes to run on (1: in this process, one by one).
    progress : bool
        A progress bar on standard error.
    scheduler : str or dask.distributed.Client, optional
        Run on this Dask cluster (``"tcp://HOST:PORT"``) instead of local processes.

    Returns
    -------
    SweepResult
    """

    samples = [dict(s) for s in samples]
    if not samples:
        raise ConfigError("a sweep needs at least one sample")
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ConfigError(f"workers must be a whole number >= 1; got {workers!r}")
    source = scenario_source(scenario)
    _check(source, samples)
    parameters = tuple(dict.fromkeys(name for s in samples for name in s))
    try:
        if scheduler is not None:
            records = _execute_on_dask(source, samples, scheduler, progress)
        else:
            records = _execute(source, samples, workers, progress)
    except _Interrupted as interrupt:
        done = [(values, record) for values, record in zip(samples, interrupt.records,
                                                            strict=True) if record is not None]
        partial = _table(source, parameters, [v for v, _ in done], [r for _, r in done])
        raise RunInterrupted(f"sweep interrupted after {len(done)} of {len(samples)} runs; "
                             f"the finished ones are in .result", partial) from None
    return _table(source, parameters, samples, records)


class _Interrupted(KeyboardInterrupt):
    """Ctrl-C during the runs; ``records`` has the finished ones (None for the others)."""

    def __init__(self, records: list) -> None:
        super().__init__()
        self.records = records


def _table(source: ScenarioTables, parameters: tuple[str, ...], samples: list[dict],
           records: list[dict]) -> SweepResult:
    """The sweep's result: a row per sample and its record."""
    import pandas as pd

    metrics = tuple(dict.fromkeys(n for r in records for n in r.get("metrics", {})))
    units = {n: u for r in records for n, u in r.get("units", {}).items()}
    rows = []
    for values, record in zip(samples, records, strict=True):
        row = {name: values.get(name) for name in parameters}
        row.update({name: record.get("metrics", {}).get(name, float("nan"))
                    for name in metrics})
        row.update(passed=record.get("passed"), status=record["status"],
                   error=record["error"])
        rows.append(row)
    columns = [*parameters, *metrics, "passed", "status", "error"]
    units = {**{name: parameter_unit(name) for name in parameters}, **units,
             **dict.fromkeys(("passed", "status", "error"), NO_UNIT)}
    units = {name: units.get(name) or "" for name in columns}
    frame = pd.DataFrame(rows, columns=columns)
    frame.attrs["units"] = dict(units)
    return SweepResult(source.name, parameters, metrics, units, frame)


def _execute(source: ScenarioTables, samples: list[dict], workers: int,
             progress: bool) -> list[dict]:
    bar = ProgressBar(len(samples), progress, f"sweep {source.name}", "runs")
    records: list[dict | None] = [None] * len(samples)
    try:
        with interrupts.watching():
            if workers == 1:
                batch, templates = _batch(samples), _templates(samples)
                for index, values in enumerate(samples):
                    records[index] = _run_one(source, values, batch, templates[index])
                    bar.update(index + 1)
            else:
                _execute_in_processes(source, samples, workers, records, bar)
    except KeyboardInterrupt:
        bar.close()
        raise _Interrupted(records) from None
    bar.close()
    return records


def _ignore_interrupts() -> None:
    """A worker's initializer: Ctrl-C is the parent's to handle (it stops the workers)."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def _submitted_deaf(pool: ProcessPoolExecutor, source: ScenarioTables,
                    samples: list[dict]) -> list:
    """Every run submitted to ``pool``, its workers started with Ctrl-C ignored: a process
    inherits an ignored SIGINT, so a Ctrl-C while a worker still imports (before its
    initializer runs) cannot print that worker's traceback. The parent ignores it only while
    the submits start the workers (a few milliseconds; a Ctrl-C in them is lost), and only in
    the main thread, the one that handles signals."""
    deaf = threading.current_thread() is threading.main_thread()
    previous = signal.signal(signal.SIGINT, signal.SIG_IGN) if deaf else None
    batch, templates = _batch(samples), _templates(samples)
    try:
        return [pool.submit(_run_one, source, values, batch, template)
                for values, template in zip(samples, templates, strict=True)]
    finally:
        if deaf:
            signal.signal(signal.SIGINT, previous)


def _execute_in_processes(source: ScenarioTables, samples: list[dict], workers: int,
                          records: list, bar: ProgressBar) -> None:
    """The runs on ``workers`` processes into ``records``; on Ctrl-C the workers are stopped
    at once (their queued runs would go on for seconds) and the finished runs kept."""
    import multiprocessing

    context = multiprocessing.get_context("spawn")  # no fork of a process holding CasADi
    lost, futures = [], []
    pool = ProcessPoolExecutor(max_workers=workers, mp_context=context,
                               initializer=_ignore_interrupts)
    try:
        futures = _submitted_deaf(pool, source, samples)
        for done, (index, future) in enumerate(enumerate(futures), start=1):
            try:
                records[index] = future.result()
            except BrokenProcessPool:
                lost.append(index)
            bar.update(done)
    except KeyboardInterrupt:
        for index, future in enumerate(futures):
            if future.done() and not future.cancelled() and future.exception() is None:
                records[index] = future.result()
        for process in list((getattr(pool, "_processes", None) or {}).values()):
            process.terminate()
        pool.shutdown(wait=True, cancel_futures=True)  # the stopped workers: at once
        raise
    pool.shutdown()
    if lost:  # a worker died, or the pool could not start: the runs are not lost
        logger.warning("the process pool of the sweep broke; %d runs run again here, one "
                       "by one", len(lost))
        batch, templates = _batch(samples), _templates(samples)
        for index in lost:
            records[index] = _run_one(source, samples[index], batch, templates[index])


DASK_RETRIES = 2
"""Times Dask runs a task again on another worker after the worker it ran on died."""
DASK_CONNECT_TIMEOUT = 30.0
"""[s] How long to wait for a Dask scheduler to answer."""


def _execute_on_dask(source: ScenarioTables, samples: list[dict], scheduler,
                     progress: bool) -> list[dict]:
    """The runs on a Dask cluster, in the order of the samples."""
    try:
        from dask.distributed import Client, as_completed
    except ImportError:
        raise ConfigError("a Dask scheduler needs dask.distributed: pip install "
                          "\"vdc[distributed]\"") from None
    own = not isinstance(scheduler, Client)
    try:
        client = Client(scheduler, timeout=DASK_CONNECT_TIMEOUT) if own else scheduler
    except (OSError, TimeoutError) as error:
        raise ConfigError(f"no Dask scheduler answers at {scheduler!r}: {error}") from None
    bar = ProgressBar(len(samples), progress, f"sweep {source.name}", "runs")
    records: list[dict | None] = [None] * len(samples)
    futures = []
    try:
        with interrupts.watching():
            batch = _batch(samples)
            futures = client.map(_run_one, [source] * len(samples), samples,
                                 [batch] * len(samples), _templates(samples),
                                 pure=False, retries=DASK_RETRIES)
            index = {future.key: position for position, future in enumerate(futures)}
            for done, future in enumerate(as_completed(futures), start=1):
                try:
                    records[index[future.key]] = future.result()
                except Exception as error:  # noqa: BLE001 - a lost worker, recorded as its run's
                    records[index[future.key]] = {"status": STATUS_ERROR,
                                                  "error": f"{type(error).__name__}: {error}"}
                bar.update(done)
    except KeyboardInterrupt:  # Ctrl-C: the cluster's queued runs cancelled, the done kept
        client.cancel([future for future in futures if not future.done()])
        raise _Interrupted(records) from None
    finally:
        bar.close()
        if own:
            client.close()
    return records
