"""Tuning: a scenario's parameters optimised on its metrics, over a set of cases, with
constraints, and trade-off fronts.

A **candidate** sets each tunable parameter (a path into the scenario's tables, as a sweep
names it: ``controllers.abs.slip_release``) to a value inside its bounds (searched on a log
scale where asked). It is judged over every **case** (a robustness set: ``road.mu`` at 0.9,
0.6, 0.35 and 0.2, several speeds or loads), each case one run of the scenario:

- the objective is one metric aggregated over the cases (mean or worst), minimised or
  maximised;
- the candidate is **feasible** when every run met the scenario's own requirements (its
  ``at_most`` / ``at_least``) and every extra constraint (``Bound``) on every case.

The search is scipy's differential evolution (global, derivative-free, seeded), each
generation's candidates × cases run as one batch through :func:`vdc.scenarios.sweep.sweep`
(processes or a Dask cluster). An infeasible candidate scores ``INFEASIBLE`` plus its
summed relative violations of the scenario's requirements and the extra bounds on every case
(a run that raised, or a metric that is not finite, counts 1), so any feasible one beats it
and among infeasible ones the one closer to its limits scores less (Deb's rule as a penalty);
the history names what failed. The scenario as shipped is a candidate too: a search that
finds nothing better says so (``TuneResult.improved``). Every run's metrics are kept in a
cache (a JSON-lines file with ``cache=``), keyed by everything that sets the run: the
scenario's full tables, the case, the candidate and the vdc version. A search run again with
the same seed replays the same candidates and finds them there (resumable after an
interruption, and reproducible); a changed scenario in the same cache makes new runs.

:func:`pareto_front` samples the parameters (Latin hypercube) and keeps the runs no other
beats in both of two objectives.

References
----------
Storn & Price, "Differential evolution — a simple and efficient heuristic for global
optimization over continuous spaces", J. Global Optimization 11, 1997. Deb, "An efficient
constraint handling method for genetic algorithms", Comput. Methods Appl. Mech. Eng. 186,
2000.
"""

from __future__ import annotations

import hashlib
import json
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from vdc.errors import (
    ConfigError,
    ParameterError,
    RunInterrupted,
    SimulationError,
    did_you_mean,
)
from vdc.files import write_atomically
from vdc.scenarios.sweep import STATUS_OK, scenario_source, sweep, with_values
from vdc.scenarios.sweep_samples import latin_hypercube
from vdc.scenarios.table_files import NO_UNIT, parameter_unit
from vdc.simulation.progress import ProgressBar
from vdc.validation import choice_argument

__all__ = ["AGGREGATES", "Bound", "ParetoFront", "Tunable", "TuneResult", "metric_unit",
           "pareto_front", "tune", "tuned_tables"]

AGGREGATES = ("mean", "max")
"""How the objective combines the cases: their mean, or the worst (largest)."""
INFEASIBLE = 1e12
"""Score of an infeasible candidate before its violations are added."""
CACHE_DIGITS = 12
"""Significant digits of a parameter value in the cache key."""


@dataclass(frozen=True)
class Tunable:
    """A tunable parameter: its path in the scenario, its bounds [its unit], log scale.

    Parameters
    ----------
    path : str
        The parameter's path in the scenario (``controllers.abs.slip_release``).
    low, high : float
        Its bounds, in its unit.
    log : bool
        Search on a logarithmic scale (``low > 0``).
    """

    path: str
    low: float
    high: float
    log: bool = False

    def __post_init__(self) -> None:
        if not (math.isfinite(self.low) and math.isfinite(self.high)) or self.low >= self.high:
            raise ParameterError(f"parameter {self.path!r}: bounds must be finite with low < "
                                 f"high; got ({self.low:g}, {self.high:g})")
        if self.log and self.low <= 0:
            raise ParameterError(f"parameter {self.path!r}: a log scale needs low > 0; got "
                                 f"{self.low:g}")

    @property
    def search_bounds(self) -> tuple[float, float]:
        """Bounds in the search's coordinate (log10 of the value on a log scale)."""
        if self.log:
            return math.log10(self.low), math.log10(self.high)
        return self.low, self.high

    def value(self, coordinate: float) -> float:
        """The parameter's value at a search coordinate.

        Parameters
        ----------
        coordinate : float
            The search coordinate, 0 at ``low`` and 1 at ``high``.
        """
        return float(10.0**coordinate) if self.log else float(coordinate)


@dataclass(frozen=True)
class Bound:
    """A constraint on one metric, on every case: ``at_most`` and/or ``at_least``.

    Parameters
    ----------
    metric : str
        A metric of the scenario.
    at_most, at_least : float, optional
        The bound's upper and lower limits, in the metric's unit.
    """

    metric: str
    at_most: float | None = None
    at_least: float | None = None

    def __post_init__(self) -> None:
        if self.at_most is None and self.at_least is None:
            raise ParameterError(f"constraint on {self.metric!r} needs at_most or at_least")
        if (self.at_most is not None and self.at_least is not None
                and self.at_least > self.at_most):
            raise ParameterError(f"constraint on {self.metric!r}: at_least {self.at_least:g} "
                                 f"exceeds at_most {self.at_most:g}")

    def violation(self, value: float) -> float:
        """Relative amount by which ``value`` breaks the bound (0 when it holds).

        Parameters
        ----------
        value : float
            The metric's value on one case.
        """
        excess = 0.0
        if self.at_most is not None and value > self.at_most:
            excess += (value - self.at_most) / max(abs(self.at_most), 1e-12)
        if self.at_least is not None and value < self.at_least:
            excess += (self.at_least - value) / max(abs(self.at_least), 1e-12)
        return excess


@dataclass
class TuneResult:
    """The outcome of :func:`tune`.

    Parameters
    ----------
    scenario : str
        The scenario tuned.
    objective_metric : str
        The metric optimised.
    cases : list of dict
        The cases, path → value.

    Attributes
    ----------
    best : dict
        Parameter path → the best candidate's value.
    objective : float
        Its aggregated objective (in the metric's unit, minimised or maximised as asked).
    feasible : bool
        Whether it met every requirement and constraint on every case.
    baseline : dict
        The scenario as given (its shipped settings) on the same cases: ``objective``,
        ``feasible`` and ``per_case`` metric values.
    per_case : list of dict
        The best candidate's metrics on each case.
    history : pandas.DataFrame
        One row per candidate evaluated: generation, parameters, objective, feasible, score;
        ``history.attrs["units"]`` gives each column's unit.
    convergence : list of float
        The best feasible objective after each generation, the initial population first (NaN
        while none is feasible).
    runs : int
        Scenario runs made (cache hits not counted).
    improved : bool
        Whether the best candidate scores better than the scenario as shipped (feasible where
        the shipped one is not, or a better objective); when not, ``best`` is no tuning.

    """

    best: dict[str, float]
    objective: float
    feasible: bool
    baseline: dict
    per_case: list[dict]
    history: object
    convergence: list[float]
    runs: int
    scenario: str = ""
    objective_metric: str = ""
    cases: list[dict] = field(default_factory=list)
    improved: bool = True


class _Evaluator:
    """Runs candidates × cases as batches, caches every run, scores candidates."""

    def __init__(self, scenario, parameters, objective, aggregate, maximize, constraints,
                 cases, workers, scheduler, cache: Path | None, progress: bool,
                 requirements: bool = True, *, fingerprint: str = "",
                 requirement_bounds: Sequence[Bound] = ()) -> None:
        self.requirements, self.requirement_bounds = requirements, list(requirement_bounds)
        self.fingerprint = fingerprint
        self.scenario, self.parameters, self.objective = scenario, parameters, objective
        self.aggregate, self.sign = aggregate, -1.0 if maximize else 1.0
        self.constraints, self.cases = constraints, cases
        self.workers, self.scheduler, self.progress = workers, scheduler, progress
        self.cache_file, self.records, self.runs = cache, {}, 0
        self.history: list[dict] = []
        self.convergence: list[float] = []
        """The best feasible objective after each generation (0: the initial population)."""
        self.any_ran = False
        """Whether any run of this search gave metrics (a search whose every run raised
        has no result)."""
        if cache is not None and cache.exists():
            self._read_cache(cache)

    def _read_cache(self, cache: Path) -> None:
        """The cache's records; a last line cut by an interruption is dropped (the file
        rewritten without it), any other unreadable line refused."""
        lines = cache.read_text().splitlines()
        for number, line in enumerate(lines, start=1):
            try:
                entry = json.loads(line)
                self.records[entry["key"]] = entry["record"]
            except (ValueError, KeyError, TypeError):
                if number < len(lines):
                    raise ConfigError(f"{cache}: line {number} is no cache record; remove "
                                      f"the file to start afresh") from None
                write_atomically(cache, "".join(f"{kept}\n" for kept in lines[:-1]))

    def _key(self, values: Mapping[str, float], case: Mapping) -> str:
        rounded = {k: float(f"{v:.{CACHE_DIGITS}g}") for k, v in sorted(values.items())}
        return json.dumps([self.fingerprint, rounded, {k: case[k] for k in sorted(case)}],
                          sort_keys=True)

    def values(self, coordinates) -> dict[str, float]:
        return {p.path: p.value(c) for p, c in zip(self.parameters, coordinates, strict=True)}

    def run(self, candidates: Sequence[Mapping[str, float]]) -> list[list[dict]]:
        """Every candidate on every case, as one batch of the runs not yet cached."""
        wanted, samples = [], []
        for values in candidates:
            for case in self.cases:
                key = self._key(values, case)
                if key not in self.records and key not in wanted:
                    wanted.append(key)
                    samples.append({**case, **values})
        if samples:
            try:
                result = sweep(self.scenario, samples, workers=self.workers,
                               scheduler=self.scheduler, progress=self.progress)
            except RunInterrupted as interrupt:  # Ctrl-C: the finished runs are cached
                done = interrupt.result.table.to_dict("records")
                self._keep([wanted[_sample_index(row, samples)] for row in done], done,
                           interrupt.result.metrics)
                raise
            self._keep(wanted, result.table.to_dict("records"), result.metrics)
            self.runs += len(samples)
        records = [[self.records[self._key(values, case)] for case in self.cases]
                   for values in candidates]
        self.any_ran = self.any_ran or any(r["status"] == STATUS_OK
                                           for runs in records for r in runs)
        return records

    def _keep(self, keys: list[str], rows: list[dict], metrics: Sequence[str]) -> None:
        """Record the runs of ``rows`` under ``keys`` (in order) and append them to the cache."""
        lines = []
        for key, row in zip(keys, rows, strict=True):
            record = {"status": row["status"], "error": row["error"],
                      "passed": bool(row["passed"]) if row["status"] == STATUS_OK else False,
                      "metrics": {m: float(row[m]) for m in metrics}}
            self.records[key] = record
            lines.append(json.dumps({"key": key, "record": record}))
        if self.cache_file is not None:
            with self.cache_file.open("a") as handle:
                handle.write("".join(line + "\n" for line in lines))

    def judge(self, records: list[dict], metric: str | None = None
              ) -> tuple[float, bool, float]:
        """(aggregated objective — or ``metric`` — feasible, summed relative violation) of
        one candidate."""
        objective, feasible, violation, _ = self.judged(records, metric)
        return objective, feasible, violation

    def judged(self, records: list[dict], metric: str | None = None
               ) -> tuple[float, bool, float, list[str]]:
        """:meth:`judge` and what failed: ``"<metric> (case <i>)"`` for each broken
        requirement or bound, ``"raised (case <i>)"`` for a run that raised."""
        metric = metric or self.objective
        violation, values, failed = 0.0, [], []
        bounds = [*self.constraints, *(self.requirement_bounds if self.requirements else ())]
        for case, record in enumerate(records):
            if record["status"] != STATUS_OK:
                violation += 1.0
                failed.append(f"raised (case {case})")
                continue
            metrics = record["metrics"]
            values.append(metrics[metric])
            broken = False
            for bound in bounds:
                value = metrics[bound.metric]
                excess = bound.violation(value) if math.isfinite(value) else 1.0
                if excess > 0.0:
                    violation, broken = violation + excess, True
                    failed.append(f"{bound.metric} (case {case})")
            if self.requirements and not record["passed"] and not broken:
                violation += 1.0  # failed a requirement no bound describes (a verdict)
                failed.append(f"passed (case {case})")
        if not values:
            return math.nan, False, violation, failed
        objective = float(np.mean(values) if self.aggregate == "mean" else
                          (np.max(values) if self.sign > 0 else np.min(values)))
        return (objective, violation == 0.0 and len(values) == len(records), violation,
                failed)

    def record_history(self, generation: int, values: Mapping[str, float],
                       records: list[dict]) -> float:
        """Add one candidate to the history; its score."""
        objective, feasible, violation, failed = self.judged(records)
        score = self.score(objective, feasible, violation)
        self.history.append({"generation": generation, **values, "objective": objective,
                             "feasible": feasible, "score": score,
                             "failed": "; ".join(failed)})
        return score

    def score(self, objective: float, feasible: bool, violation: float) -> float:
        if feasible:
            return self.sign * objective
        return INFEASIBLE + violation

    def map(self, function, population) -> list[float]:
        """scipy's ``workers`` hook: the whole generation at once."""
        population = [np.asarray(x, dtype=float) for x in population]
        candidates = [self.values(x) for x in population]
        generation, scores = len(self.convergence), []
        for values, records in zip(candidates, self.run(candidates), strict=True):
            scores.append(self.record_history(generation, values, records))
        feasible = [row["objective"] for row in self.history
                    if row["feasible"] and row["generation"] != SHIPPED_GENERATION]
        self.convergence.append(math.nan if not feasible else float(
            max(feasible) if self.sign < 0 else min(feasible)))
        return scores


def _sample_index(row: Mapping, samples: Sequence[Mapping]) -> int:
    """The sample a sweep table's row ran (its parameter columns hold the sample's values)."""
    return next(i for i, sample in enumerate(samples)
                if all(row.get(path) == value for path, value in sample.items()))


def _checked(source, parameters, objectives: Sequence[str], constraints, cases) -> None:
    """Every path, metric and case checked before any run (ConfigError naming the first)."""
    from vdc.scenarios.spec import parse_spec

    if not parameters:
        raise ConfigError("tune needs at least one parameter")
    paths = [p.path for p in parameters]
    if len(set(paths)) != len(paths):
        raise ConfigError(f"a parameter is named twice in {paths}")
    middle = {p.path: p.value(sum(p.search_bounds) / 2) for p in parameters}
    for case in cases:
        clash = set(case) & set(paths)
        if clash:
            raise ConfigError(f"{sorted(clash)} are both tuned and set by a case")
        spec = parse_spec(with_values(source.tables, {**case, **middle}), source.source,
                          source.folder)
    metrics = tuple(m.name for m in spec.metrics)
    for name in (*objectives, *(b.metric for b in constraints)):
        if name not in metrics:
            raise ConfigError(f"scenario {source.name!r} has no metric {name!r}; it has "
                              f"{metrics}.{did_you_mean(name, metrics)}")
    return [Bound(m.name, m.at_most, m.at_least) for m in spec.metrics
            if m.at_most is not None or m.at_least is not None]


def _fingerprint(source) -> str:
    """What sets a run besides the case and the candidate: the scenario's full tables and
    the vdc version (a cache key part)."""
    from vdc._version import __version__

    text = json.dumps({"tables": source.tables, "vdc": __version__}, sort_keys=True,
                      default=repr)
    return hashlib.sha256(text.encode()).hexdigest()[:20]


def metric_unit(scenario, metric: str) -> str:
    """The unit of a scenario's metric, as its measure gives it with the scenario's options
    (:data:`~vdc.scenarios.table_files.NO_UNIT` for a dimensionless one).

    Parameters
    ----------
    scenario : str, path or mapping
        A built-in scenario, a scenario file or its tables.
    metric : str
        The metric's name in the scenario.
    """
    from vdc.scenarios.measures import get_measure

    table = scenario_source(scenario).tables.get("metrics", {}).get(metric, {})
    measure = get_measure(table.get("compute", metric))
    return measure.unit_for({k: v for k, v in table.items() if k in measure.options}) or \
        NO_UNIT


def _shipped_values(source, parameters: Sequence[Tunable]) -> dict[str, float]:
    """Each tuned path's value in the scenario as shipped (NaN where the file leaves it to
    its default)."""
    values = {}
    for parameter in parameters:
        node = source.tables
        for part in parameter.path.split("."):
            node = node.get(part) if isinstance(node, Mapping) else None
        number = isinstance(node, int | float) and not isinstance(node, bool)
        values[parameter.path] = float(node) if number else math.nan
    return values


SHIPPED_GENERATION = -1
"""The history's generation of the scenario as shipped (evaluated before the search)."""


def tune(scenario, parameters: Sequence[Tunable], objective: str, *,
         cases: Sequence[Mapping[str, object]] = ({},), aggregate: str = "mean",
         maximize: bool = False, constraints: Sequence[Bound] = (), generations: int = 10,
         population: int = 8, seed: int = 0, workers: int = 1, scheduler=None,
         cache: str | Path | None = None, requirements: bool = True,
         progress: bool = False) -> TuneResult:
    """Optimise ``parameters`` of ``scenario`` on ``objective`` over ``cases`` (module text).

    Parameters
    ----------
    scenario : str, path or mapping
        A built-in scenario, a scenario file or its tables.
    parameters : sequence of Tunable
        The paths to tune, with their bounds.
    objective : str
        A metric of the scenario.
    cases : sequence of mappings
        Path → value of each case (default one case: the scenario as it is).
    aggregate : {"mean", "max"}
        The objective over the cases: the mean or the worst.
    maximize : bool
        Maximise instead of minimise.
    constraints : sequence of Bound
        Extra bounds on metrics, on every case (the scenario's requirements hold too).
    generations, population : int
        Differential evolution's generations, and its candidates per parameter in each
        (scipy keeps at least 5 in all).
    seed : int
        The search's seed: the same seed gives the same result.
    workers, scheduler :
        The batches' processes, or a Dask cluster (as :func:`vdc.scenarios.sweep.sweep`).
    cache : path, optional
        A JSON-lines file of every run: a search run again reuses it (resumable).
    requirements : bool
        Whether the scenario's own requirements must hold on every case (else only
        ``constraints``).
    progress : bool
        A progress bar over the generations.

    Raises
    ------
    ConfigError
        A parameter the scenario does not have (with the nearest name), a metric it does not
        measure, a case that sets a tuned parameter: all before any run.
    ParameterError
        Bounds reversed or not finite, a log scale through zero.
    """
    import pandas as pd
    import scipy.optimize

    choice_argument("aggregate", aggregate, AGGREGATES)
    for name, value in (("generations", generations), ("population", population)):
        if isinstance(value, bool) or not isinstance(value, int) or value < 1:
            raise ConfigError(f"{name} must be a whole number >= 1; got {value!r}")
    source = scenario_source(scenario)
    cases = [dict(c) for c in cases] or [{}]
    requirement_bounds = _checked(source, parameters, (objective,), constraints, cases)
    evaluator = _Evaluator(scenario, list(parameters), objective, aggregate, maximize,
                           list(constraints), cases, workers, scheduler,
                           None if cache is None else Path(cache), False, requirements,
                           fingerprint=_fingerprint(source),
                           requirement_bounds=requirement_bounds)
    baseline_records = evaluator.run([{}])[0]
    shipped_score = evaluator.record_history(SHIPPED_GENERATION,
                                             _shipped_values(source, parameters),
                                             baseline_records)
    shipped = evaluator.history[-1]
    bar = ProgressBar(generations, progress, f"tune {source.name}", "generations")

    def after_generation(*_args, **_kwargs) -> bool:
        bar.update(len(evaluator.convergence) - 1)
        return False

    scipy.optimize.differential_evolution(  # the history holds every candidate it tried
        lambda x: 0.0, [p.search_bounds for p in parameters], maxiter=generations,
        popsize=population, seed=seed, workers=evaluator.map, updating="deferred",
        polish=False, init="latinhypercube", callback=after_generation, tol=0.0)
    bar.close()
    history = pd.DataFrame(evaluator.history)
    history.attrs["units"] = {
        "generation": NO_UNIT, **{p.path: parameter_unit(p.path) for p in parameters},
        "objective": metric_unit(scenario, objective), "feasible": NO_UNIT,
        "score": NO_UNIT, "failed": NO_UNIT}
    searched = history[history["generation"] != SHIPPED_GENERATION]
    if not evaluator.any_ran:
        raise SimulationError(f"every run of the tune of {source.name!r} raised; the first: "
                              f"{baseline_records[0]['error']}")
    best_row = searched.loc[searched["score"].idxmin()]
    best = {p.path: float(best_row[p.path]) for p in parameters}
    per_case = evaluator.run([best])[0]
    return TuneResult(
        best, float(best_row["objective"]), bool(best_row["feasible"]),
        {"objective": shipped["objective"], "feasible": shipped["feasible"],
         "per_case": [r.get("metrics", {}) for r in baseline_records]},
        [r.get("metrics", {}) for r in per_case], history, evaluator.convergence, evaluator.runs,
        source.name, objective, cases, improved=bool(best_row["score"] < shipped_score))


def tuned_tables(scenario, result: TuneResult) -> dict:
    """The scenario's tables with the tuned values set (what ``vdc tune`` writes as a file).

    Parameters
    ----------
    scenario : str, path or mapping
        The scenario as given to :func:`tune`.
    result : TuneResult
        The search's outcome.
    """
    source = scenario_source(scenario)
    tables = with_values(source.tables, result.best)
    tables["name"] = f"{source.name}_tuned"
    tables["description"] = (f"{source.name} tuned on {result.objective_metric} over "
                             f"{len(result.cases)} cases: " + ", ".join(
                                 f"{k} = {v:.6g}" for k, v in result.best.items()))
    return tables


@dataclass
class ParetoFront:
    """The runs of :func:`pareto_front`: every sample and the non-dominated ones.

    Parameters
    ----------
    objectives : tuple of str
        The two metrics traded, both minimised.
    samples : pandas.DataFrame
        Every sample run: parameters, both objectives, feasible.
    """

    objectives: tuple[str, str]
    samples: object
    """pandas.DataFrame: the parameters, both objectives (aggregated), feasible, on_front;
    ``samples.attrs["units"]`` gives each column's unit."""

    @property
    def front(self):
        """The non-dominated feasible samples, sorted by the first objective."""
        front = self.samples[self.samples["on_front"]]
        return front.sort_values(self.objectives[0]).reset_index(drop=True)


def pareto_front(scenario, parameters: Sequence[Tunable], objectives: tuple[str, str], *,
                 samples: int = 32, cases: Sequence[Mapping[str, object]] = ({},),
                 aggregate: str = "mean", constraints: Sequence[Bound] = (), seed: int = 0,
                 workers: int = 1, scheduler=None, cache: str | Path | None = None,
                 requirements: bool = False, progress: bool = False) -> ParetoFront:
    """The trade-off of two metrics (both minimised) over ``samples`` Latin-hypercube points
    of ``parameters``: every feasible point that no other beats in both (arguments as
    :func:`tune`; the scenario's own requirements, usually bounds on the very metrics traded,
    count only with ``requirements=True``).

    Parameters
    ----------
    scenario : str, path or mapping
        A built-in scenario, a scenario file or its tables.
    parameters : sequence of Tunable
        The paths to vary, with their bounds.
    objectives : tuple of str
        The two metrics traded, both minimised.
    samples : int
        Latin-hypercube samples.
    cases : sequence of mappings
        Path → value of each case.
    aggregate : {"mean", "max"}
        Each objective over the cases: the mean or the worst.
    constraints : sequence of Bound
        Bounds on metrics, on every case.
    seed : int
        The samples' seed.
    workers : int
        Processes of the batches.
    scheduler : str or distributed.Client, optional
        A Dask cluster instead (as :func:`vdc.scenarios.sweep.sweep`).
    cache : path, optional
        A JSON-lines file of every run, reused when run again.
    requirements : bool
        Whether the scenario's own requirements must hold on every case.
    progress : bool
        A progress bar over the samples.
    """
    import pandas as pd

    choice_argument("aggregate", aggregate, AGGREGATES)
    if len(objectives) != 2:
        raise ConfigError(f"a front needs two objectives; got {tuple(objectives)}")
    source = scenario_source(scenario)
    cases = [dict(c) for c in cases] or [{}]
    requirement_bounds = _checked(source, parameters, objectives, constraints, cases)
    ranges = {p.path: p.search_bounds for p in parameters}
    points = latin_hypercube(ranges, samples, seed)
    evaluator = _Evaluator(scenario, list(parameters), objectives[0], aggregate, False,
                           list(constraints), cases, workers, scheduler,
                           None if cache is None else Path(cache), progress, requirements,
                           fingerprint=_fingerprint(source),
                           requirement_bounds=requirement_bounds)
    candidates = [evaluator.values([point[p.path] for p in parameters]) for point in points]
    rows = []
    for values, runs in zip(candidates, evaluator.run(candidates), strict=True):
        one, feasible, _ = evaluator.judge(runs)
        two, _, _ = evaluator.judge(runs, objectives[1])
        rows.append({**values, objectives[0]: one, objectives[1]: two, "feasible": feasible})
    table = pd.DataFrame(rows)
    a, b = table[objectives[0]].to_numpy(), table[objectives[1]].to_numpy()
    ok = table["feasible"].to_numpy() & np.isfinite(a) & np.isfinite(b)
    on_front = np.zeros(len(table), dtype=bool)
    for i in np.flatnonzero(ok):
        dominated = ok & (a <= a[i]) & (b <= b[i]) & ((a < a[i]) | (b < b[i]))
        on_front[i] = not dominated.any()
    table["on_front"] = on_front
    table.attrs["units"] = {**{p.path: parameter_unit(p.path) for p in parameters},
                            **{name: metric_unit(scenario, name) for name in objectives},
                            "feasible": NO_UNIT, "on_front": NO_UNIT}
    return ParetoFront(tuple(objectives), table)
