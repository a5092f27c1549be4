"""A user's own regression test: their scenarios meet their requirements and have not moved
from their baseline. Run with ``python -m pytest examples/my_suite``; after an intended
change, record the new baseline with ``vdc baseline examples/my_suite --write
examples/my_suite/baseline.json`` and say why in the commit."""

from pathlib import Path

from vdc import scenarios

HERE = Path(__file__).parent


def test_my_scenarios_meet_their_requirements_and_have_not_moved():
    results = scenarios.run_suite(scenarios.collect([HERE]))
    failed = {name: [str(c) for c in r.checks if not c.passed]
              for name, r in results.items() if not r.passed}
    assert not failed, failed
    comparison = scenarios.compare(results, HERE / "baseline.json")
    assert comparison.passed, comparison.table(only_failures=True)
