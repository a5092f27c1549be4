"""Command line: ``vdc suite``, ``vdc run NAME``, ``vdc scenarios``, ``vdc tires``."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Sequence

from vdc._version import __version__

__all__ = ["main"]


def _positive_float(text: str) -> float:
    """argparse type: a number > 0."""
    value = float(text)
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be > 0; got {text}")
    return value


def _tires(arguments: argparse.Namespace) -> int:
    from vdc.tire_plots import write_tire_figures

    for path in write_tire_figures(arguments.out, load=arguments.load):
        sys.stdout.write(f"{path}\n")
    return 0


def _table(results) -> str:
    rows = [f"{'scenario':<24}{'metric':<30}{'value':>12}  requirement      result"]
    for name, result in results.items():
        checks = {c.metric: c for c in result.checks}
        for metric, value in result.metrics.items():
            check = checks.get(metric)
            requirement = f"{check.relation} {check.limit:g}" if check else ""
            verdict = ("pass" if check.passed else "FAIL") if check else ""
            rows.append(f"{name:<24}{metric:<30}{value:>12.4g}  {requirement:<16} {verdict}")
    return "\n".join(rows)


def _run_and_report(names, out: str, figures: bool, golden: str | None = None) -> int:
    from vdc.scenarios import run_suite

    results = run_suite(names, out_dir=out,
                        progress=lambda name: sys.stderr.write(f"running {name} ...\n"))
    sys.stdout.write(_table(results) + "\n")
    if figures:
        for result in results.values():
            for path in result.save_figures(out):
                sys.stdout.write(f"{path}\n")
    failed = [name for name, result in results.items() if not result.passed]
    sys.stdout.write(f"{len(results) - len(failed)}/{len(results)} scenarios meet their "
                     f"requirements; metrics in {out}/metrics.json\n")
    if golden:
        from vdc.scenarios import write_golden

        sys.stdout.write(f"recorded the metrics in {write_golden(results, golden)}\n")
    return 1 if failed else 0


def _suite(arguments: argparse.Namespace) -> int:
    return _run_and_report(arguments.only or None, arguments.out, arguments.figures,
                           arguments.write_golden)


def _regress(arguments: argparse.Namespace) -> int:
    from vdc.scenarios import compare_with_golden, run_suite

    results = run_suite(progress=lambda name: sys.stderr.write(f"running {name} ...\n"))
    regressions = compare_with_golden(results, arguments.golden, rtol=arguments.rtol)
    for r in regressions:
        sys.stdout.write(f"REGRESSION {r.scenario}.{r.metric}: recorded {r.recorded:.6g}, "
                         f"now {r.now:.6g}\n")
    failed = [name for name, result in results.items() if not result.passed]
    sys.stdout.write(f"{len(regressions)} metrics moved beyond rtol {arguments.rtol:g}; "
                     f"{len(failed)} scenarios fail their requirements\n")
    return 1 if regressions or failed else 0


def _run(arguments: argparse.Namespace) -> int:
    from vdc.scenarios import get_scenario

    try:
        get_scenario(arguments.name)
    except ValueError as error:
        sys.stderr.write(f"vdc run: {error}\n")
        return 2
    return _run_and_report([arguments.name], arguments.out, True)


def _list(arguments: argparse.Namespace) -> int:
    from vdc.scenarios import get_scenario, scenario_names

    for name in scenario_names():
        sys.stdout.write(f"{name:<24}{get_scenario(name).description.splitlines()[0]}\n")
    return 0


def build_parser() -> argparse.ArgumentParser:
    """The argument parser of the ``vdc`` command."""
    parser = argparse.ArgumentParser(
        prog="vdc", description="Vehicle dynamics control toolbox."
    )
    parser.add_argument("--version", action="version", version=f"vdc {__version__}")
    commands = parser.add_subparsers(dest="command", metavar="COMMAND")
    tires = commands.add_parser(
        "tires", help="write the tyre-curve figures (every model, μ families, combined slip)"
    )
    tires.add_argument("--out", default="out", help="output folder (default: out)")
    tires.add_argument("--load", type=_positive_float, default=4000.0, help="normal load Fz [N]")
    tires.set_defaults(handler=_tires)
    suite = commands.add_parser("suite", help="run the built-in scenario suite, judge each "
                                "against its requirements, write metrics.json")
    suite.add_argument("--out", default="out", help="output folder (default: out)")
    suite.add_argument("--only", nargs="+", metavar="NAME", help="run only these scenarios")
    suite.add_argument("--figures", action="store_true", help="also save a figure per run")
    suite.add_argument("--write-golden", metavar="FILE",
                       help="record the metrics as the reference for `vdc regress`")
    suite.set_defaults(handler=_suite)
    regress = commands.add_parser("regress", help="run the suite and compare its metrics "
                                  "with the recorded ones; exit 1 on any change")
    from vdc.scenarios import GOLDEN_FILE, GOLDEN_RTOL

    regress.add_argument("--golden", default=str(GOLDEN_FILE), help="recorded metrics (JSON)")
    regress.add_argument("--rtol", type=_positive_float, default=GOLDEN_RTOL,
                         help="relative change allowed")
    regress.set_defaults(handler=_regress)
    run = commands.add_parser("run", help="run one scenario and save its figures")
    run.add_argument("name", help="scenario name (see `vdc scenarios`)")
    run.add_argument("--out", default="out", help="output folder (default: out)")
    run.set_defaults(handler=_run)
    listing = commands.add_parser("scenarios", help="list the built-in scenarios")
    listing.set_defaults(handler=_list)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the ``vdc`` command; returns the exit status."""
    parser = build_parser()
    arguments = parser.parse_args(argv)
    if arguments.command is None:
        parser.print_help()
        return 0
    return arguments.handler(arguments)
