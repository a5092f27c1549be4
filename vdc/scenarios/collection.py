"""Scenarios by name or file: :func:`collect`, :func:`load`, :func:`builtin`, and running them
(:func:`run`, :func:`run_suite`)."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from vdc.errors import ConfigError, did_you_mean
from vdc.scenarios.result import ScenarioResult
from vdc.scenarios.spec import ScenarioSpec, load_spec, parse_spec, read_toml

__all__ = [
    "Scenario",
    "ScenarioTables",
    "builtin",
    "collect",
    "load",
    "run",
    "run_suite",
    "scenario_names",
    "scenario_tables",
]


@dataclass(frozen=True)
class Scenario:
    """A checked scenario, ready to be assembled and run.

    Parameters
    ----------
    spec : ScenarioSpec
        The checked scenario.
    """

    spec: ScenarioSpec

    @property
    def name(self) -> str:
        return self.spec.name

    @property
    def description(self) -> str:
        return self.spec.description

    def assemble(self):
        """Build plant, manoeuvre and controllers (raises ConfigError on a bad value)."""
        from vdc.scenarios.assembly import assemble

        return assemble(self.spec)

    def run(self, progress: bool = False) -> ScenarioResult:
        """Assemble and run; the metrics and requirement checks.

        Parameters
        ----------
        progress : bool
            A progress bar over the run.
        """
        from vdc.scenarios.runner import run_assembled

        return run_assembled(self.assemble(), progress=progress)


def _builtin_tables() -> dict[str, dict]:
    from vdc.scenarios.builtin_suite import BUILTIN_TABLES

    return BUILTIN_TABLES


def scenario_names() -> tuple[str, ...]:
    """Names of the built-in scenarios."""
    return tuple(_builtin_tables())


@dataclass(frozen=True)
class ScenarioTables:
    """A scenario's tables and where they came from, before the checks (what a sweep copies
    and changes for each of its runs).

    Parameters
    ----------
    name : str
        The scenario's name.
    tables : dict
        Its TOML tables.
    source : str
        Where they came from (a file or ``built-in``), for the messages.
    folder : path or None
        The file's folder (relative paths in the file are read from there).
    """

    name: str
    tables: dict
    source: str
    folder: Path | None

    def parse(self) -> Scenario:
        return Scenario(parse_spec(self.tables, self.source, self.folder))


def _builtin_unparsed(name: str) -> ScenarioTables:
    tables = _builtin_tables()
    if name not in tables:
        raise ConfigError(f"unknown scenario {name!r}.{did_you_mean(name, tables)} "
                          f"Built-in: {', '.join(tables)}")
    return ScenarioTables(name, tables[name], f"built-in scenario {name!r}", None)


def scenario_tables(source: str | Path) -> ScenarioTables:
    """The tables of one scenario, a built-in name or a TOML file, before the checks.

    Parameters
    ----------
    source : str or path
        A built-in name or a TOML file.
    """
    (found,) = _unparsed([source])
    return found


def builtin(name: str) -> Scenario:
    """The built-in scenario ``name`` (with a suggestion when misspelt).

    Parameters
    ----------
    name : str
        A built-in scenario (``vdc scenarios`` lists them).
    """
    return _builtin_unparsed(name).parse()


def load(path: str | Path) -> Scenario:
    """The scenario in the TOML file ``path`` (checked; ConfigError names file/table/key).

    Parameters
    ----------
    path : str or path
        The scenario file.
    """
    return Scenario(load_spec(path))


def _unparsed(sources: list[str | Path]) -> list[ScenarioTables]:
    if not sources:
        return [_builtin_unparsed(name) for name in scenario_names()]
    found = []
    for source in sources:
        path = Path(source)
        if path.is_dir():
            files = sorted(path.glob("*.toml"))
            if not files:
                raise ConfigError(f"{path}: folder has no scenario files (*.toml)")
        elif path.suffix == ".toml" or path.exists():
            files = [path]
        else:
            found.append(_builtin_unparsed(str(source)))
            continue
        for file in files:
            tables = read_toml(file)
            name = tables.get("name")
            if not isinstance(name, str):  # the full check says what is wrong
                load(file)
            found.append(ScenarioTables(name, tables, str(file), file.parent))
    return found


def collect(sources: Iterable[str | Path] | None = None,
            only: Sequence[str] | None = None) -> list[Scenario]:
    """Scenarios from files (``.toml``), folders (their ``*.toml``) and built-in names.

    Parameters
    ----------
    sources
        ``None`` or empty: the built-in suite.
    only
        Keep these scenarios, in this order (an unknown name is an error, found before any
        scenario is checked in full).

    Notes
    -----
    Two scenarios of the same name are an error.
    """
    found = _unparsed(list(sources or []))
    names: dict[str, str] = {}
    for item in found:
        if item.name in names:
            raise ConfigError(f"two scenarios are named {item.name!r}: {names[item.name]} "
                              f"and {item.source}")
        names[item.name] = item.source
    if only:
        by_name = {item.name: item for item in found}
        for name in only:
            if name not in by_name:
                raise ConfigError(f"--only: no scenario named {name!r}."
                                  f"{did_you_mean(name, by_name)} Known: {', '.join(by_name)}")
        found = [by_name[name] for name in only]
    return [item.parse() for item in found]


def run(scenario: Scenario | str | Path, progress: bool = False) -> ScenarioResult:
    """Run one scenario: a :class:`Scenario`, a built-in name or a TOML file.

    Parameters
    ----------
    scenario : Scenario, str or path
        The scenario, a built-in name or a TOML file.
    progress : bool
        A progress bar over the run.
    """
    if not isinstance(scenario, Scenario):
        (scenario,) = collect([scenario])
    return scenario.run(progress=progress)


def run_suite(scenarios: Sequence[Scenario] | None = None, *, progress: bool = False,
              on_start=None) -> dict[str, ScenarioResult]:
    """Assemble every scenario first (all errors before any run), then run them in order.

    Parameters
    ----------
    scenarios
        Default: the built-in suite.
    progress
        Progress bars on standard error (quiet when it is not a terminal).
    on_start
        Called with each scenario's name before it runs.
    """
    from tqdm.auto import tqdm

    from vdc.scenarios.runner import run_assembled

    scenarios = collect() if scenarios is None else list(scenarios)
    assembled = [(s.name, s.assemble()) for s in scenarios]
    results = {}
    bar = tqdm(assembled, desc="scenarios", unit="scenario", disable=not progress or None,
               leave=False)
    for name, item in bar:
        bar.set_postfix_str(name)
        if on_start:
            on_start(name)
        results[name] = run_assembled(item, progress=progress)
    return results
