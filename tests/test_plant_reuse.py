"""Plants kept between runs: a sweep over road μ builds its car once, a changed mass or an
edited tyre file builds anew, and the compile policy counts the runs a sweep has ahead."""

from __future__ import annotations

import numpy as np
import pytest

from vdc.scenarios import builtin, scenario_tables
from vdc.scenarios.collection import Scenario
from vdc.scenarios.runner import run_assembled
from vdc.scenarios.spec import parse_spec
from vdc.scenarios.sweep import _batch, sweep, with_values
from vdc.simulation.wiring import (
    AUTO_COMPILE_STEPS,
    FUSED_AUTO_COMPILE_STEPS,
    _fused_compiled,
    _want_compiled,
    batch_of,
)


def _assembled(**values):
    source = scenario_tables("abs_dry")
    spec = parse_spec(with_values(source.tables, values), source.source, source.folder)
    return Scenario(spec).assemble()


def test_runs_that_differ_in_the_road_share_one_plant_and_a_new_mass_builds_another():
    first, second = _assembled(**{"road.mu": 0.5}), _assembled(**{"road.mu": 0.8})
    assert second.plant is first.plant
    assert second.maneuver.road_friction != first.maneuver.road_friction
    heavier = _assembled(**{"vehicle.mass": 1550.0})
    assert heavier.plant is not first.plant
    assert heavier.vehicle_plant.vehicle.mass == 1550.0
    assert first.vehicle_plant.vehicle.mass != 1550.0


def test_an_edited_tyre_file_builds_a_new_plant(tmp_path):
    from vdc.tires.mf_tire import tir_path

    original = tir_path("MagicFormula61_Parameters.tir")
    copy = tmp_path / "tyre.tir"
    copy.write_bytes(original.read_bytes())
    values = {"tire.model": "tir", "tire.file": str(copy), "plant.cornering_stiffness": "tires"}
    before = _assembled(**values)
    assert _assembled(**values).plant is before.plant
    copy.write_bytes(original.read_bytes() + b"\n$ edited\n")
    assert _assembled(**values).plant is not before.plant


def test_a_sweep_over_road_mu_is_the_runs_one_by_one():
    """The shared plant changes nothing but the cost: each run's metrics are those of the
    scenario run alone with that μ (to rounding: the sweep compiles, a single run does not)."""
    values = [0.45, 0.7, 0.95]
    result = sweep("abs_dry", [{"road.mu": mu} for mu in values])
    frame = result.table
    for mu in values:
        alone = _assembled(**{"road.mu": mu})
        expected = run_assembled(alone).metrics["stopping_distance_m"].value
        found = frame.loc[np.isclose(frame["road.mu"], mu), "stopping_distance_m"].item()
        assert found == pytest.approx(expected, rel=1e-9)
    assert frame["stopping_distance_m"].is_monotonic_decreasing  # more grip, shorter stop


def test_the_compile_policy_counts_the_runs_ahead():
    steps = AUTO_COMPILE_STEPS // 4
    assert not _want_compiled("auto", steps)
    with batch_of(4):
        assert _want_compiled("auto", steps)
        assert _fused_compiled("auto", steps) == "cached"  # one already built, if any
    with batch_of(FUSED_AUTO_COMPILE_STEPS // steps):
        assert _fused_compiled("auto", steps) is True
    assert not _want_compiled("auto", steps)  # the batch ended
    assert _want_compiled(False, 10**9) is False


def test_a_sweep_counts_the_runs_whose_code_differs_only_in_numbers():
    road = [{"road.mu": mu} for mu in (0.3, 0.6, 0.9)]
    assert _batch(road) == 3
    tune = [{"controllers.abs.deceleration_threshold": d, "road.mu": 0.5} for d in (10, 20)]
    assert _batch(tune) == 2  # numbers: lifted out of the fused loop's code
    masses = [{"vehicle.mass": m} for m in (1450.0, 1500.0, 1550.0)]
    assert _batch(masses) == 3  # another plant each run, but the same code
    tyres = [{"tire.file": name, "vehicle.mass": 1500.0} for name in ("a.tir", "b.tir", "a.tir")]
    assert _batch(tyres) == 2  # another tyre file is other code
    flags = [{"plant.roll": flag} for flag in (False, True)]
    assert _batch(flags) == 1  # a flag is not a number
    assert _batch(road * 2) == 6  # the sweep's, on any number of workers


def test_a_builtin_scenario_still_runs_alone():
    assert builtin("abs_dry").run().passed
