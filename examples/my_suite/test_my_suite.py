"""A user's own regression test: each of their scenarios is its own test case, which meets its
requirements and has not moved from their baseline. Run with ``python -m pytest
examples/my_suite`` (add ``--junitxml=report.xml`` for CI: one case per scenario); after an
intended change, record the new baseline with ``vdc baseline examples/my_suite --write
examples/my_suite/baseline.json`` and say why in the commit."""

from pathlib import Path

import pytest

from vdc.scenarios.testing import check_scenario, scenario_params

HERE = Path(__file__).parent


@pytest.mark.parametrize("scenario", scenario_params(HERE))
def test_scenario_meets_its_requirements_and_has_not_moved(scenario):
    check_scenario(scenario, HERE / "baseline.json")
