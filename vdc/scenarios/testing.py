"""Each scenario of a folder as its own pytest test case, so that CI shows which one failed and
why (``pytest --junitxml`` then has one case per scenario).

A user's test file beside their scenarios::

    from pathlib import Path

    import pytest

    from vdc.scenarios.testing import check_scenario, scenario_params

    HERE = Path(__file__).parent

    @pytest.mark.parametrize("scenario", scenario_params(HERE))
    def test_scenario(scenario):
        check_scenario(scenario, HERE / "baseline.json")

The scenarios are collected (and checked in full) when pytest collects the tests, so a
malformed file fails the collection with its message; each case then runs its scenario.
"""

from __future__ import annotations

from pathlib import Path

from vdc.scenarios.collection import Scenario, collect
from vdc.scenarios.result import ScenarioResult

__all__ = ["check_scenario", "scenario_params"]


def scenario_params(*sources: str | Path) -> list:
    """One ``pytest.param`` per scenario of ``sources``, its id the scenario's name.

    Parameters
    ----------
    sources : str or path
        Scenario files, folders of them or built-in names (none: the built-in suite).
    """
    import pytest

    return [pytest.param(scenario, id=scenario.name) for scenario in collect(list(sources))]


def check_scenario(scenario: Scenario, baseline: str | Path | None = None) -> ScenarioResult:
    """Run ``scenario``; raise AssertionError naming every requirement that does not hold, every
    metric that could not judge the run and (with ``baseline``) every metric that moved, each
    with its value, limit and tolerance. Returns the result when all hold.

    Parameters
    ----------
    scenario : Scenario
        The scenario (from :func:`scenario_params`).
    baseline : str or path, optional
        A baseline file (``vdc baseline --write``) the scenario's metrics must not move from.
    """
    from vdc.scenarios.baseline import compare
    from vdc.scenarios.junit import junit_failures

    result = scenario.run()
    comparison = None
    if baseline is not None:
        comparison = compare({scenario.name: result}, baseline, only=[scenario.name])
    failures = junit_failures(result, comparison)
    if failures:
        raise AssertionError(f"scenario {scenario.name}:\n" + "\n".join(
            f"  {kind}: {message}" for kind, message in failures))
    return result
