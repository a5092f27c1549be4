"""Command line: ``vdc suite``, ``vdc regress``, ``vdc baseline``, ``vdc run``, ``vdc scenarios``,
``vdc sweep``, ``vdc tune``, ``vdc export-fmu``, ``vdc tires``.

Exit status: 0 every requirement holds and (``regress``) nothing moved from the baseline; 1 a
requirement failed or a metric moved; 2 a usage or configuration error, reported on one line
before anything runs (also ``vdc`` without a command); 130 interrupted; 141 the reader of the
output closed it (``vdc run abs_dry | head -1``), as for a program ended by SIGPIPE.

Parsing the arguments imports nothing of the physics: ``vdc --help``, ``vdc COMMAND --help``
and ``vdc scenarios`` answer from the package's own tables; each handler imports what it runs.
"""

from __future__ import annotations

import argparse
import os
import signal
import sys
import tempfile
import threading
import time
from collections.abc import Sequence
from pathlib import Path

from vdc._version import __version__
from vdc.errors import (
    ConfigError,
    MetricError,
    ParameterError,
    RunInterrupted,
    SimulationError,
    SolverError,
    TirFormatError,
)

__all__ = ["main"]

OK, FAILED, USAGE, INTERRUPTED, CLOSED_PIPE = 0, 1, 2, 130, 141
METRICS_COMMANDS = ("suite", "run", "regress", "baseline")
"""The commands that write the suite's metrics (only after every scenario ran)."""
METRICS_NAME = "metrics.json"
"""The suite's metrics in the output folder (the baseline format)."""


class UsageError(Exception):
    """A command-line error found before anything ran."""


def _one_line(error: BaseException) -> str:
    """An error's message on one line."""
    return " ".join(str(error).split())


def _positive_float(text: str) -> float:
    """argparse type: a number > 0."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number; got {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be > 0; got {text}")
    return value


def _writable_folder(path: str, option: str) -> Path:
    """Create ``path`` if needed and prove it writable, or raise UsageError naming ``option``."""
    folder = Path(path)
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.TemporaryFile(dir=folder):
            pass
    except OSError as error:
        raise UsageError(f"{option} {path}: cannot write there ({error.strerror or error})"
                         ) from None
    return folder


def _names(text: str) -> list[str]:
    """argparse type of ``--only``: one name or several separated by commas."""
    names = [name.strip() for name in text.split(",")]
    if not all(names):
        raise argparse.ArgumentTypeError(f"expected NAME or NAME,NAME,...; got {text!r}")
    return names


def _scenarios(arguments: argparse.Namespace):
    from vdc.scenarios import collect

    return collect(arguments.sources, getattr(arguments, "only", None))


def _results_table(results) -> str:
    from vdc.scenarios.baseline import name_width

    width = name_width(results)
    rows = [f"{'scenario':<{width}}{'metric':<30}{'value':>12} {'unit':<7} requirement  result"]
    for name, result in results.items():
        for metric, value in result.metrics.items():
            checks = result.checks_of(metric)
            verdict = ("pass" if all(c.passed for c in checks) else "FAIL") if checks else ""
            if value.reason:
                verdict = f"FAIL: could not judge: {_one_line(value.reason)}"
            rows.append(f"{name:<{width}}{metric:<30}{value.value:>12.4g} {value.unit:<7} "
                        f"{result.requirement_text(metric):<12} {verdict}")
    return "\n".join(rows)


def _run_suite(arguments, scenarios, figures: bool):
    """Run with everything checked first; writes metrics, figures and the report."""
    from vdc.scenarios import run_suite, write_baseline

    out = _writable_folder(arguments.out, "--out")
    report = _writable_folder(arguments.report, "--report") if arguments.report else None
    stale = out / METRICS_NAME
    stale.unlink(missing_ok=True)  # an interrupted run must not leave an older file behind
    junit = getattr(arguments, "junit", None)
    if junit:
        _writable_folder(str(Path(junit).parent), "--junit")
        Path(junit).unlink(missing_ok=True)  # nor an older report
    started: dict[str, float] = {}
    results = run_suite(scenarios, progress=True,
                        on_start=lambda name: started.setdefault(name, time.perf_counter()))
    arguments.seconds = _durations(started, time.perf_counter())
    write_baseline(results, stale)
    sys.stdout.write(_results_table(results) + "\n")
    if figures:
        from vdc.scenarios.figures import save_scenario_figures

        for result in results.values():
            for path in save_scenario_figures(result, out):
                sys.stdout.write(f"{path}\n")
    failed = [name for name, result in results.items() if not result.passed]
    sys.stdout.write(f"{len(results) - len(failed)}/{len(results)} scenarios meet their "
                     f"requirements; metrics in {stale}\n")
    return results, failed, report


def _durations(started: dict[str, float], end: float) -> dict[str, float]:
    """Each scenario's run time [s] from the instants the runs started."""
    instants = [*started.values(), end]
    return {name: instants[i + 1] - instants[i] for i, name in enumerate(started)}


def _write_junit(arguments, results, comparison=None) -> None:
    if getattr(arguments, "junit", None):
        from vdc.scenarios.junit import write_junit

        path = write_junit(arguments.junit, results, comparison, arguments.seconds)
        sys.stdout.write(f"JUnit report: {path}\n")


def _write_report(results, report, comparison=None) -> None:
    if report is not None:
        from vdc.scenarios.report import write_report

        sys.stdout.write(f"report: {write_report(results, report, comparison)}\n")


def _suite(arguments: argparse.Namespace) -> int:
    results, failed, report = _run_suite(arguments, _scenarios(arguments), arguments.figures)
    _write_report(results, report)
    _write_junit(arguments, results)
    return FAILED if failed else OK


def _run(arguments: argparse.Namespace) -> int:
    from vdc.scenarios import collect

    arguments.sources = [arguments.scenario]
    results, failed, report = _run_suite(arguments, collect(arguments.sources), True)
    _write_report(results, report)
    return FAILED if failed else OK


def regress_baseline(sources: Sequence[str], baseline: str | None) -> Path:
    """The baseline ``vdc regress`` compares with: ``baseline`` when given; else the
    ``baseline.json`` in the one folder given as source, when it has one; else the built-in
    suite's.

    Parameters
    ----------
    sources : sequence of str
        The scenario sources of the command line.
    baseline : str or None
        The ``--baseline`` option.
    """
    from vdc.scenarios import BASELINE_FILE

    if baseline is not None:
        return Path(baseline)
    beside = {Path(source) / BASELINE_FILE.name for source in sources if Path(source).is_dir()}
    found = [path for path in beside if path.is_file()]
    if len(found) > 1:
        raise UsageError(f"each of {sorted(map(str, found))} has a baseline; name one with "
                         "--baseline")
    if found:
        return found[0]
    return BASELINE_FILE


def _regress(arguments: argparse.Namespace) -> int:
    from vdc.scenarios import compare, read_baseline

    baseline = regress_baseline(arguments.sources, arguments.baseline)
    scenarios = _scenarios(arguments)
    read_baseline(baseline)  # a missing or malformed baseline fails before the runs
    sys.stdout.write(f"comparing with the baseline {baseline}\n")
    results, failed, report = _run_suite(arguments, scenarios, False)
    comparison = compare(results, baseline, only=arguments.only)
    sys.stdout.write(comparison.table() + "\n")
    _write_report(results, report, comparison)
    _write_junit(arguments, results, comparison)
    sys.stdout.write(f"{len(comparison.failures)} differences from {baseline}; "
                     f"{len(failed)} scenarios fail their requirements\n")
    return FAILED if failed or not comparison.passed else OK


def _baseline(arguments: argparse.Namespace) -> int:
    from vdc.scenarios import run_suite, write_baseline

    scenarios = _scenarios(arguments)
    target = Path(arguments.write)
    _writable_folder(str(target.parent), "--write")
    results = run_suite(scenarios, progress=True)
    sys.stdout.write(_results_table(results) + "\n")
    sys.stdout.write(f"recorded {len(results)} scenarios in {write_baseline(results, target)}\n")
    return OK


def _list(arguments: argparse.Namespace) -> int:
    from vdc.scenarios.baseline import name_width

    if arguments.export:
        from vdc.params.toml_io import toml_text
        from vdc.scenarios.baseline import write_atomically
        from vdc.scenarios.builtin_suite import BUILTIN_TABLES
        from vdc.scenarios.setting_units import unit_comment

        folder = _writable_folder(arguments.export, "--export")
        for name, table in BUILTIN_TABLES.items():
            text = toml_text(table, f"vdc built-in scenario {name} (written by `vdc scenarios "
                                    "--export`); format: docs/scenarios.md",
                             unit_of=unit_comment)
            sys.stdout.write(f"{write_atomically(folder / f'{name}.toml', text)}\n")
        return OK
    if arguments.sources:
        from vdc.scenarios import collect

        listed = {s.name: s.description for s in collect(arguments.sources)}
    else:  # the built-in suite's own tables, checked by its tests: nothing to parse
        from vdc.scenarios.builtin_suite import BUILTIN_TABLES

        listed = {name: table["description"] for name, table in BUILTIN_TABLES.items()}
    width = name_width(listed)
    for name, description in listed.items():
        sys.stdout.write(f"{name:<{width}}{description.splitlines()[0]}\n")
    return OK


def _sweep(arguments: argparse.Namespace) -> int:
    from vdc.plots.figures import save_figures
    from vdc.scenarios.sweep import sweep
    from vdc.scenarios.sweep_figures import metric_figure, pass_fail_figure
    from vdc.scenarios.sweep_samples import grid, latin_hypercube, monte_carlo, parse_values

    values = {}
    for item in arguments.param:
        name, separator, text = item.partition("=")
        if not separator or not name:
            raise UsageError(f"--param takes PATH=VALUES such as road.mu=0.2:0.9:8; got "
                             f"{item!r}")
        values[name] = parse_values(text)
    if arguments.method == "grid":
        samples = grid(values)
    else:
        ranges = {name: (min(v), max(v)) for name, v in values.items()}
        design = latin_hypercube if arguments.method == "lhs" else monte_carlo
        samples = design(ranges, arguments.samples, arguments.seed)
    out = _writable_folder(arguments.out, "--out")
    for stale in ("sweep.parquet", "sweep.csv"):  # an older sweep's table must not stay
        (out / stale).unlink(missing_ok=True)
    try:
        result = sweep(arguments.scenario, samples, workers=arguments.workers, progress=True,
                       scheduler=arguments.scheduler)
    except RunInterrupted as interrupt:
        table = _save_sweep_table(interrupt.result, out)
        sys.stderr.write(f"vdc sweep: interrupted; the {len(interrupt.result.table)} runs "
                         f"that finished are in {table}\n")
        return INTERRUPTED
    sys.stdout.write(result.table.to_string(index=False) + "\n")
    table = _save_sweep_table(result, out)
    sys.stdout.write(f"{table}\n")
    figures = {f"sweep_{metric}.png": metric_figure(result, metric, result.parameters[0])
               for metric in result.metrics}
    if len(result.parameters) >= 2:
        figures["sweep_pass_fail.png"] = pass_fail_figure(result, *result.parameters[:2])
    for path in save_figures(figures, out):
        sys.stdout.write(f"{path}\n")
    errors = len(result.failed_runs)
    failed = int((result.table["passed"] == False).sum())  # noqa: E712 - None for errors
    sys.stdout.write(f"{len(samples)} runs: {len(samples) - failed - errors} pass, {failed} "
                     f"fail their requirements, {errors} raised\n")
    if errors == len(samples):
        sys.stderr.write(f"vdc sweep: run failed: every run raised; the first: "
                         f"{_one_line(result.failed_runs['error'].iloc[0])}\n")
        return FAILED
    return OK


def _save_sweep_table(result, out: Path) -> Path:
    """The sweep's table as Parquet (as text where pyarrow is missing), written atomically."""
    try:
        return result.save(out / "sweep.parquet")
    except ConfigError:  # no pyarrow: the same table as text
        return result.save(out / "sweep.csv")


def _tunable(item: str):
    """``PATH=LOW:HIGH`` or ``PATH=LOW:HIGH:log``."""
    from vdc.scenarios.tuning import Tunable

    name, separator, text = item.partition("=")
    parts = text.split(":")
    if not separator or not name or len(parts) not in (2, 3) or (
            len(parts) == 3 and parts[2] != "log"):
        raise UsageError(f"--param takes PATH=LOW:HIGH or PATH=LOW:HIGH:log; got {item!r}")
    try:
        low, high = float(parts[0]), float(parts[1])
    except ValueError:
        raise UsageError(f"--param {item!r}: LOW and HIGH must be numbers") from None
    return Tunable(name, low, high, log=len(parts) == 3)


def _bound(item: str):
    """``METRIC<=VALUE`` or ``METRIC>=VALUE``."""
    from vdc.scenarios.tuning import Bound

    for operator, key in (("<=", "at_most"), (">=", "at_least")):
        name, separator, text = item.partition(operator)
        if separator:
            try:
                return Bound(name.strip(), **{key: float(text)})
            except ValueError:
                break
    raise UsageError(f"--constraint takes METRIC<=VALUE or METRIC>=VALUE; got {item!r}")


def _cases(items: list[str] | None) -> list[dict]:
    """``--case PATH=V1,V2,...`` (repeatable): every combination is a case."""
    from vdc.scenarios.sweep_samples import grid, parse_values

    values = {}
    for item in items or []:
        name, separator, text = item.partition("=")
        if not separator or not name:
            raise UsageError(f"--case takes PATH=VALUES such as road.mu=0.9,0.2; got {item!r}")
        values[name] = parse_values(text)
    return grid(values) if values else [{}]


def _tune(arguments: argparse.Namespace) -> int:
    from vdc.params.toml_io import toml_text
    from vdc.plots.figures import save_figures
    from vdc.scenarios.baseline import write_atomically
    from vdc.scenarios.table_files import write_table
    from vdc.scenarios.tuning import pareto_front, tune, tuned_tables
    from vdc.scenarios.tuning_figures import comparison_figure, convergence_figure, front_figure

    parameters = [_tunable(item) for item in arguments.param]
    constraints = [_bound(item) for item in arguments.constraint or []]
    cases = _cases(arguments.case)
    out = _writable_folder(arguments.out, "--out")
    options = {"cases": cases, "constraints": constraints, "seed": arguments.seed,
               "workers": arguments.workers, "scheduler": arguments.scheduler,
               "cache": out / "tune_cache.jsonl", "progress": True}
    if len(arguments.objective) == 2:
        front = pareto_front(arguments.scenario, parameters, tuple(arguments.objective),
                             samples=arguments.samples, aggregate=arguments.aggregate,
                             **options)
        sys.stdout.write(front.front.to_string(index=False) + "\n")
        write_table(front.samples, front.samples.attrs["units"], out / "front.csv")
        paths = save_figures({"tune_front.png": front_figure(front, ("-", "-"))}, out)
        sys.stdout.write("".join(f"{path}\n" for path in [out / "front.csv", *paths]))
        return OK
    if len(arguments.objective) != 1:
        raise UsageError("--objective takes one metric (tuning) or two (a trade-off front)")
    result = tune(arguments.scenario, parameters, arguments.objective[0],
                  aggregate=arguments.aggregate, maximize=arguments.maximize,
                  generations=arguments.generations, population=arguments.population,
                  **options)
    sys.stdout.write(f"{'':14s}{result.objective_metric:>24s}  feasible\n")
    sys.stdout.write(f"{'as shipped':14s}{result.baseline['objective']:24.6g}  "
                     f"{result.baseline['feasible']}\n")
    sys.stdout.write(f"{'tuned':14s}{result.objective:24.6g}  {result.feasible}\n")
    for name, value in result.best.items():
        sys.stdout.write(f"  {name} = {value:.6g}\n")
    sys.stdout.write(f"{result.runs} runs\n")
    written = []
    if result.improved:
        tables = tuned_tables(arguments.scenario, result)
        written.append(write_atomically(out / f"{tables['name']}.toml",
                                        toml_text(tables, "written by `vdc tune`")))
    else:
        stale = out / f"{result.scenario}_tuned.toml"
        stale.unlink(missing_ok=True)  # an older search's file must not look like this one's
        sys.stdout.write("no candidate beats the scenario as shipped: no tuned file written\n")
    unit = result.history.attrs["units"]["objective"]
    written.append(write_table(result.history, result.history.attrs["units"],
                               out / "tune_history.csv"))
    paths = save_figures({"tune_convergence.png": convergence_figure(result, unit),
                          "tune_comparison.png": comparison_figure(result, unit)}, out)
    sys.stdout.write("".join(f"{path}\n" for path in [*written, *paths]))
    return OK


def _tires(arguments: argparse.Namespace) -> int:
    _writable_folder(arguments.out, "--out")
    if arguments.tir is not None:
        from vdc.plots.tir_file import write_tir_figures
        from vdc.tires import load_tir

        paths = write_tir_figures(load_tir(arguments.tir), arguments.out)
    else:
        from vdc.plots.tires import write_tire_figures

        paths = write_tire_figures(arguments.out, load=arguments.load)
    for path in paths:
        sys.stdout.write(f"{path}\n")
    return OK


class HelpWithDefaults(argparse.HelpFormatter):
    """Help text that ends with each option's default, where it has one."""

    def _get_help_string(self, action: argparse.Action) -> str:
        text = action.help or ""
        no_default = any(action.default is value for value in (None, False, argparse.SUPPRESS))
        if action.option_strings and not no_default and "default:" not in text:
            text += " (default: %(default)s)"
        return text


class _CommandParser(argparse.ArgumentParser):
    """A command's parser: its help shows the defaults too."""

    def __init__(self, *args, **kwargs) -> None:
        kwargs.setdefault("formatter_class", HelpWithDefaults)
        super().__init__(*args, **kwargs)


JUNIT_HELP = ("also write a JUnit XML report to FILE for CI: one test case per scenario, a "
              "failure per requirement not met")
def _export_fmu(arguments: argparse.Namespace) -> int:
    from vdc.fmi import export
    from vdc.scenarios import collect

    (scenario,) = collect([arguments.scenario])
    assembled = scenario.assemble()
    if assembled.maneuver is None:
        raise UsageError(f"{scenario.name} is a series of runs (a procedure); export the FMU of "
                         "a scenario of one run")
    controllers = None if arguments.plant_only else assembled.make_controllers()
    target = Path(arguments.out)
    _writable_folder(str(target.parent), "--out")
    spec = assembled.spec
    from vdc.plants.base import FIXED_STEP_INTEGRATORS
    from vdc.simulation.wiring import default_plant_step

    if spec.integrator not in FIXED_STEP_INTEGRATORS:
        raise UsageError(f"{scenario.name} runs with integrator = {spec.integrator!r}; an FMU "
                         f"steps its plant with a fixed step {FIXED_STEP_INTEGRATORS}")
    step = spec.plant_step or default_plant_step(
        spec.integrator, [c.dt for c in (controllers or {}).values()])
    path = export(target, assembled.plant, controllers, plant_step=step,
                  fmi_version=arguments.fmi, speed=assembled.maneuver.initial_speed,
                  integrator=spec.integrator)
    from vdc.fmi.model_description import variable_names

    inputs = variable_names(path, "input")
    sys.stdout.write(f"{path}\n")
    sys.stdout.write(f"FMI {arguments.fmi} co-simulation FMU of {scenario.name}: "
                     f"{type(assembled.plant).__name__}"
                     f"{'' if controllers is None else ' closed by ' + ', '.join(controllers)}, "
                     f"fixed-step {spec.integrator.upper()} at {step:g} s. "
                     "The manoeuvre stays "
                     f"outside: its {len(inputs)} inputs are {', '.join(inputs)}\n")
    return OK


SOURCES_HELP = ("scenario files (.toml), folders of them, or built-in scenario names "
                "(default: the built-in suite)")


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``vdc`` command."""
    parser = argparse.ArgumentParser(prog="vdc", description="Vehicle dynamics control toolbox.",
                                     formatter_class=HelpWithDefaults)
    parser.add_argument("--version", action="version", version=f"vdc {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND",
                                     parser_class=_CommandParser)

    def output_options(command, figures: bool) -> None:
        command.add_argument("--out", default="out", help="output folder")
        command.add_argument("--report", metavar="DIR",
                             help="also write a self-contained HTML report to DIR/report.html")
        if figures:
            command.add_argument("--figures", action="store_true",
                                 help="also save each scenario's figures")

    suite = commands.add_parser("suite", help="run scenarios, judge each against its "
                                "requirements, write metrics.json")
    suite.add_argument("sources", nargs="*", metavar="SCENARIO", help=SOURCES_HELP)
    suite.add_argument("--only", type=_names, action="extend", metavar="NAME[,NAME...]",
                          help="run only these scenarios (repeat or separate by commas)")
    output_options(suite, figures=True)
    suite.add_argument("--junit", metavar="FILE", help=JUNIT_HELP)
    suite.set_defaults(handler=_suite)

    regress = commands.add_parser("regress", help="run scenarios and compare every metric and "
                                  "verdict with a baseline; exit 1 on any difference")
    regress.add_argument("sources", nargs="*", metavar="SCENARIO", help=SOURCES_HELP)
    regress.add_argument("--baseline", metavar="FILE",
                         help="baseline file (default: the baseline.json in the folder given as "
                              "SCENARIO, else the built-in suite's)")
    regress.add_argument("--only", type=_names, action="extend", metavar="NAME[,NAME...]",
                            help="run only these scenarios (repeat or separate by commas)")
    output_options(regress, figures=False)
    regress.add_argument("--junit", metavar="FILE", help=JUNIT_HELP + "; a moved metric fails "
                         "its scenario's case")
    regress.set_defaults(handler=_regress)

    baseline = commands.add_parser("baseline", help="run scenarios and record their metrics "
                                   "as a baseline for `vdc regress`")
    baseline.add_argument("sources", nargs="*", metavar="SCENARIO", help=SOURCES_HELP)
    baseline.add_argument("--write", required=True, metavar="FILE", help="baseline file")
    baseline.add_argument("--only", type=_names, action="extend", metavar="NAME[,NAME...]",
                             help="record only these (repeat or separate by commas)")
    baseline.set_defaults(handler=_baseline)

    run = commands.add_parser("run", help="run one scenario and save its figures")
    run.add_argument("scenario", help="a built-in name (see `vdc scenarios`) or a .toml file")
    output_options(run, figures=False)
    run.set_defaults(handler=_run)

    listing = commands.add_parser("scenarios", help="list scenarios, or export the built-in "
                                  "ones as TOML files")
    listing.add_argument("sources", nargs="*", metavar="SCENARIO", help=SOURCES_HELP)
    listing.add_argument("--export", metavar="DIR", help="write the built-in suite to DIR")
    listing.set_defaults(handler=_list)

    sweeping = commands.add_parser(
        "sweep", help="run one scenario over values of its parameters; a table of the metrics")
    sweeping.add_argument("scenario", help="a built-in name or a .toml file")
    sweeping.add_argument("--param", action="append", required=True, metavar="PATH=VALUES",
                          help="a parameter by its path in the scenario file and its values: "
                               "LOW:HIGH:COUNT or a list, e.g. road.mu=0.2:0.9:8 or "
                               "maneuver.speed_kph=60,80,100 (repeat for more)")
    sweeping.add_argument("--method", choices=("grid", "lhs", "mc"), default="grid",
                          help="every combination (grid), or --samples points of a Latin "
                               "hypercube (lhs) or Monte Carlo (mc) over each parameter's range")
    sweeping.add_argument("--samples", type=int, default=16, help="points of lhs / mc")
    sweeping.add_argument("--seed", type=int, default=0, help="seed of lhs / mc")
    sweeping.add_argument("--workers", type=int, default=1, help="worker processes")
    sweeping.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                          help="run on this Dask cluster instead (pip install "
                               "\"vdc[distributed]\")")
    sweeping.add_argument("--out", default="out", help="output folder")
    sweeping.set_defaults(handler=_sweep)

    tuning = commands.add_parser(
        "tune", help="optimise parameters of one scenario on a metric over cases, with "
                     "constraints; or a trade-off front of two metrics")
    tuning.add_argument("scenario", help="a built-in name or a .toml file")
    tuning.add_argument("--param", action="append", required=True,
                        metavar="PATH=LOW:HIGH[:log]", help="a parameter by its path and its "
                        "bounds, e.g. controllers.abs.slip_release=0.03:0.15 (repeat)")
    tuning.add_argument("--objective", action="append", required=True, metavar="METRIC",
                        help="the metric to minimise; twice for a trade-off front")
    tuning.add_argument("--maximize", action="store_true", help="maximise the objective")
    tuning.add_argument("--aggregate", choices=("mean", "max"), default="mean",
                        help="the objective over the cases: mean or worst")
    tuning.add_argument("--constraint", action="append", metavar="METRIC<=VALUE",
                        help="a bound on a metric on every case (repeat); the scenario's "
                             "own requirements hold too")
    tuning.add_argument("--case", action="append", metavar="PATH=VALUES",
                        help="cases to hold on, e.g. road.mu=0.9,0.6,0.35,0.2 (repeat: every "
                             "combination)")
    tuning.add_argument("--generations", type=int, default=10,
                        help="generations of the evolutionary search")
    tuning.add_argument("--population", type=int, default=8,
                        help="candidates per parameter and generation")
    tuning.add_argument("--samples", type=int, default=32, help="points of a front")
    tuning.add_argument("--seed", type=int, default=0,
                        help="seed of the search's random draws (the same seed, the same run)")
    tuning.add_argument("--workers", type=int, default=1, help="worker processes")
    tuning.add_argument("--scheduler", metavar="tcp://HOST:PORT",
                        help="run on this Dask cluster (pip install \"vdc[distributed]\")")
    tuning.add_argument("--out", default="out", help="output folder; its tune_cache.jsonl "
                        "makes a repeated run resume")
    tuning.set_defaults(handler=_tune)

    fmu = commands.add_parser(
        "export-fmu", help="export a scenario's plant, closed by its controllers, as an FMI "
                           "co-simulation FMU built from the generated C")
    fmu.add_argument("scenario", help="a built-in name or a .toml file")
    fmu.add_argument("--out", required=True, metavar="FILE.fmu", help="the FMU file")
    fmu.add_argument("--fmi", choices=("2.0", "3.0"), default="2.0", help="the FMI version")
    fmu.add_argument("--plant-only", action="store_true",
                     help="the plant (with its actuators) alone, without the controllers")
    fmu.set_defaults(handler=_export_fmu)

    tires = commands.add_parser(
        "tires", help="write the tyre-curve figures (every model, μ families, combined slip)")
    tires.add_argument("--out", default="out", help="output folder")
    tires.add_argument("--load", type=_positive_float, default=4000.0, help="normal load Fz [N]")
    tires.add_argument("--tir", metavar="FILE",
                       help="instead: the standard figures of a .tir tyre file (a path or the "
                            "name of a built-in one, e.g. MagicFormula61_Parameters), at loads "
                            "from its FNOMIN")
    tires.set_defaults(handler=_tires)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``vdc`` command; returns the exit status.

    Parameters
    ----------
    argv : sequence of str, optional
        The arguments (default: the command line's).
    """
    parser = build_parser()
    arguments = parser.parse_args(argv)
    if threading.current_thread() is threading.main_thread():
        # Ctrl-C always ends a run with 130, also where the shell started vdc ignoring it (a
        # background job of a script inherits SIGINT ignored)
        signal.signal(signal.SIGINT, signal.default_int_handler)
    if arguments.command is None:
        parser.print_usage(sys.stderr)
        sys.stderr.write("vdc: error: a command is required (vdc --help lists them)\n")
        return USAGE
    try:
        return arguments.handler(arguments)
    except (UsageError, ConfigError, TirFormatError, ParameterError) as error:
        sys.stderr.write(f"vdc {arguments.command}: error: {_one_line(error)}\n")
        return USAGE
    except (SimulationError, SolverError, MetricError) as error:
        sys.stderr.write(f"vdc {arguments.command}: run failed: {_one_line(error)}\n")
        return FAILED
    except KeyboardInterrupt:
        unwritten = "; no metrics written" if arguments.command in METRICS_COMMANDS else ""
        sys.stderr.write(f"vdc {arguments.command}: interrupted{unwritten}\n")
        return INTERRUPTED
    except BrokenPipeError:  # the reader closed the output: end quietly, as SIGPIPE would
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return CLOSED_PIPE
    except OSError as error:  # a full disk, a folder gone: the run failed, on one line
        place = f"{error.filename}: " if error.filename else ""
        sys.stderr.write(f"vdc {arguments.command}: error: {place}"
                         f"{error.strerror or error}\n")
        return FAILED
