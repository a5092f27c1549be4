"""Sweeps: samples of named scenario parameters, one table row per run, runs that raise kept
with their error, the same table in a process pool as one by one."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from quoted_numbers import check_quoted

from vdc.cli import main
from vdc.errors import ConfigError, ParameterError
from vdc.scenarios.sweep import sweep, with_values
from vdc.scenarios.sweep_figures import metric_figure, parameter_label, pass_fail_figure
from vdc.scenarios.sweep_samples import grid, latin_hypercube, monte_carlo, parse_values
from vdc.scenarios.table_files import read_table

SPEED, AMPLITUDE = "maneuver.speed_kph", "maneuver.amplitude_deg"


def test_a_grid_is_every_combination_the_last_parameter_fastest():
    samples = grid({"a": [1, 2], "b": ["x", "y", "z"]})
    assert len(samples) == 6 and samples[:2] == [{"a": 1, "b": "x"}, {"a": 1, "b": "y"}]


def test_a_latin_hypercube_puts_one_sample_in_each_stratum_of_each_parameter():
    samples = latin_hypercube({"road.mu": (0.2, 1.0), SPEED: (40.0, 120.0)}, 8, seed=3)
    for name, (low, high) in (("road.mu", (0.2, 1.0)), (SPEED, (40.0, 120.0))):
        values = np.array([s[name] for s in samples])
        strata = np.floor((values - low) / (high - low) * 8).astype(int)
        assert sorted(strata) == list(range(8)), name
    assert samples == latin_hypercube({"road.mu": (0.2, 1.0), SPEED: (40.0, 120.0)}, 8, seed=3)


def test_monte_carlo_samples_are_uniform_in_range_and_reproducible():
    samples = monte_carlo({"road.mu": (0.2, 1.0)}, 2000, seed=5)
    values = np.array([s["road.mu"] for s in samples])
    assert values.min() >= 0.2 and values.max() <= 1.0
    assert values.mean() == pytest.approx(0.6, abs=0.02)  # 0.8 / √(12 · 2000) ≈ 0.005
    assert samples == monte_carlo({"road.mu": (0.2, 1.0)}, 2000, seed=5)
    assert samples != monte_carlo({"road.mu": (0.2, 1.0)}, 2000, seed=6)


@pytest.mark.parametrize("call, error, match", [
    (lambda: grid({}), ConfigError, "at least one parameter"),
    (lambda: grid({"road..mu": [1]}), ConfigError, "a path in the scenario file"),
    (lambda: grid({"road.mu": []}), ConfigError, "non-empty sequence"),
    (lambda: latin_hypercube({"road.mu": (1.0, 0.2)}, 4), ParameterError, "low < high"),
    (lambda: latin_hypercube({"road.mu": 0.5}, 4), ParameterError, r"must be \(low, high\)"),
    (lambda: monte_carlo({"road.mu": (0.2, 1.0)}, 0), ParameterError, "whole number >= 1"),
    (lambda: parse_values("0.2:0.9"), ConfigError, "LOW:HIGH:COUNT"),
    (lambda: parse_values(" , "), ConfigError, "no values"),
    (lambda: parse_values("nan:0.9:3"), ConfigError, "finite LOW and HIGH"),
    (lambda: parse_values("0.3,inf"), ConfigError, "values must be finite numbers"),
    (lambda: with_values({"road": 0.9}, {"road.mu": 0.5}), ConfigError, "not a table"),
])
def test_sample_errors_name_what_is_wrong(call, error, match):
    with pytest.raises(error, match=match):
        call()


def test_command_line_values():
    assert parse_values("0.2:0.9:8") == pytest.approx(list(np.linspace(0.2, 0.9, 8)))
    assert parse_values("60,80,100") == [60, 80, 100]
    assert parse_values("0.5, 1e3") == [0.5, 1000.0]
    assert parse_values("dry,wet") == ["dry", "wet"]


@pytest.fixture(scope="module")
def step_sweep():
    """Four step steers, one of which (no steer) its metrics refuse."""
    return sweep("step_steer", grid({SPEED: [60, 80], AMPLITUDE: [20.0, 0.0]}))


def test_a_run_whose_metrics_cannot_judge_fails_with_the_reason_and_the_others_complete(
        step_sweep):
    """No steer: the step-response metrics cannot judge it; the run is kept, failed, its
    metrics NaN and the reason in ``error``."""
    table = step_sweep.table
    assert list(table.columns[:2]) == [SPEED, AMPLITUDE] and len(table) == 4
    assert list(table["status"]) == ["ok"] * 4
    assert "could not judge: step_response_metrics needs a step steer" in table["error"][1]
    assert table["error"][0] == ""
    assert list(table["passed"]) == [True, False, True, False]
    judged = table[table["error"] == ""]
    assert judged["steady_lateral_acceleration"].gt(1.0).all()
    assert np.isnan(table["yaw_rate_overshoot"][3])
    assert step_sweep.units["steady_lateral_acceleration"] == "m/s²"
    assert len(step_sweep.failed_runs) == 0


def test_a_run_that_raises_is_kept_with_its_error_and_a_sweep_whose_every_run_raised_exits_1(
        tmp_path, capsys):
    """An ABS sample time that is no whole number of plant steps: every run raises."""
    result = sweep("abs_dry", grid({"controllers.abs.dt": [0.0013, 0.002]}))
    assert list(result.table["status"]) == ["error", "ok"]
    assert "dt = 0.0013 s must be a whole multiple" in result.table["error"][0]
    status = main(["sweep", "abs_dry", "--param", "controllers.abs.dt=0.0013,0.0017",
                   "--out", str(tmp_path)])
    error = capsys.readouterr().err
    assert status == 1 and "vdc sweep: run failed: every run raised; the first: " in error


def test_a_sweep_in_a_process_pool_is_the_sweep_one_by_one(step_sweep):
    pooled = sweep("step_steer", grid({SPEED: [60, 80], AMPLITUDE: [20.0, 0.0]}), workers=2)
    pd.testing.assert_frame_equal(pooled.table, step_sweep.table, check_exact=True)


def test_a_sweep_of_a_misspelt_parameter_fails_before_any_run():
    with pytest.raises(ConfigError, match="no sample of the sweep gives a valid scenario.*"
                                          "speed_kmh"):
        sweep("step_steer", grid({"maneuver.speed_kmh": [60, 80]}))
    with pytest.raises(ConfigError, match="at least one sample"):
        sweep("step_steer", [])
    with pytest.raises(ConfigError, match="workers must be a whole number"):
        sweep("step_steer", grid({SPEED: [60]}), workers=0)


def test_the_sweep_table_is_saved_and_drawn(step_sweep, tmp_path):
    pytest.importorskip("pyarrow")
    units = {SPEED: "km/h", AMPLITUDE: "deg", "yaw_rate_overshoot": "-",
             "steady_lateral_acceleration": "m/s²", "passed": "-"}
    for suffix in (".parquet", ".csv"):
        back = read_table(step_sweep.save(tmp_path / f"sweep{suffix}"))
        pd.testing.assert_frame_equal(back, step_sweep.table, check_dtype=suffix == ".parquet")
        assert {name: back.attrs["units"][name] for name in units} == units, suffix
    assert pd.read_parquet(tmp_path / "sweep.parquet").shape == step_sweep.table.shape
    assert pd.read_csv(tmp_path / "sweep.csv", header=[0, 1]).columns[0] == (SPEED, "km/h")
    with pytest.raises(ConfigError, match=r"a table file is .parquet or .csv"):
        step_sweep.save(tmp_path / "sweep.json")
    figure = metric_figure(step_sweep, "steady_lateral_acceleration", SPEED)
    axis = figure.axes[0]
    assert axis.get_xlabel() == f"{SPEED} [km/h]" and axis.get_ylabel().endswith("[m/s²]")
    assert [line.get_label() for line in axis.lines] == [f"{AMPLITUDE} = 0", f"{AMPLITUDE} = 20"]
    assert pass_fail_figure(step_sweep, SPEED, AMPLITUDE).axes[0].get_ylabel() == \
        f"{AMPLITUDE} [deg]"
    with pytest.raises(ConfigError, match="no metric 'overshoot'. Did you mean"):
        metric_figure(step_sweep, "overshoot", SPEED)


def test_parameter_labels_name_a_unit_only_where_one_is_known():
    assert parameter_label("road.mu") == "road.mu [-]"
    assert parameter_label("maneuver.rate_deg_s") == "maneuver.rate_deg_s [deg/s]"
    assert parameter_label("vehicle.mass") == "vehicle.mass [kg]"  # the setting's unit
    assert parameter_label("controllers.h2.weights.made_up") == \
        "controllers.h2.weights.made_up [as in the scenario file]"


def test_the_sweep_command_writes_the_table_and_the_figures(tmp_path, capsys):
    status = main(["sweep", "step_steer", "--param", f"{SPEED}=60,80", "--out", str(tmp_path)])
    printed = capsys.readouterr().out
    assert status == 0 and "2 runs: 2 pass, 0 fail their requirements, 0 raised" in printed
    assert (tmp_path / "sweep.parquet").is_file() or (tmp_path / "sweep.csv").is_file()
    assert (tmp_path / "sweep_yaw_rate_overshoot.png").stat().st_size > 10_000
    assert main(["sweep", "step_steer", "--param", "speed=", "--out", str(tmp_path)]) == 2
    assert main(["sweep", "step_steer", "--param", "nothing", "--out", str(tmp_path)]) == 2
    assert "--param takes PATH=VALUES" in capsys.readouterr().err


class _BrokenPool:
    """A process pool whose workers all die (what a killed worker does to the pool)."""

    def __init__(self, **options):
        pass

    def shutdown(self, **options):
        pass

    def submit(self, function, *arguments):
        from concurrent.futures import Future
        from concurrent.futures.process import BrokenProcessPool

        future = Future()
        future.set_exception(BrokenProcessPool("a worker died"))
        return future


def test_runs_lost_with_a_broken_pool_are_run_again_here(step_sweep, monkeypatch, caplog):
    monkeypatch.setattr("vdc.scenarios.sweep.ProcessPoolExecutor", _BrokenPool)
    again = sweep("step_steer", grid({SPEED: [60, 80], AMPLITUDE: [20.0, 0.0]}), workers=2)
    pd.testing.assert_frame_equal(again.table, step_sweep.table, check_exact=True)
    assert "4 runs run again here" in caplog.text


def test_a_named_setting_is_swept_and_drawn_in_sorted_order(tmp_path):
    """A road class (a name, not a number) is a sweep parameter like any other; its figures
    put the names at evenly spaced ticks, in sorted order."""
    result = sweep("ride_quarter_car_h2", grid({"road.profile.iso8608_class": ["C", "B"],
                                                "maneuver.duration": [5.0]}))
    assert list(result.table["status"]) == ["ok", "ok"]
    wk = dict(zip(result.table["road.profile.iso8608_class"],
                  result.table["wk_weighted_rms_m_s2"], strict=True))
    assert wk["C"] == pytest.approx(2 * wk["B"], rel=0.05)  # RMS ∝ √G_d, class C = 4 × B
    figure = metric_figure(result, "wk_weighted_rms_m_s2", "road.profile.iso8608_class")
    axis = figure.axes[0]
    assert [tick.get_text() for tick in axis.get_xticklabels()] == ["B", "C"]
    figure = pass_fail_figure(result, "road.profile.iso8608_class", "maneuver.duration")
    assert [tick.get_text() for tick in figure.axes[0].get_xticklabels()] == ["B", "C"]


QUOTED_ROAD_SWEEP = {
    ("B", 72): ("ride_sweep.b_72_wk", "ride_sweep.b_72_travel_mm", "ride_sweep.b_72_tire_load"),
    ("B", 108): ("ride_sweep.b_108_wk", "ride_sweep.b_108_travel_mm",
                 "ride_sweep.b_108_tire_load"),
    ("C", 72): ("ride_sweep.c_72_wk", "ride_sweep.c_72_travel_mm", "ride_sweep.c_72_tire_load"),
    ("C", 108): ("ride_sweep.c_108_wk", "ride_sweep.c_108_travel_mm",
                 "ride_sweep.c_108_tire_load"),
    ("D", 72): ("ride_sweep.d_72_wk", "ride_sweep.d_72_travel_mm", "ride_sweep.d_72_tire_load"),
    ("D", 108): ("ride_sweep.d_108_wk", "ride_sweep.d_108_travel_mm",
                 "ride_sweep.d_108_tire_load"),
}
"""(road class, speed [km/h]) → the keys under which docs/active_suspension.md quotes the H2
quarter car's W_k RMS [m/s²], RMS travel [mm] and tyre load over the static load."""


@pytest.mark.slow
def test_the_road_class_sweep_of_the_docs_quotes_these_runs():
    """The sweep the page shows (`vdc sweep ride_quarter_car_h2 ...`), as the page runs it."""
    samples = grid({"road.profile.iso8608_class": ["B", "C", "D"],
                    "maneuver.speed_kph": [72.0, 108.0], "road.profile.length": [1900.0]})
    table = sweep("ride_quarter_car_h2", samples).table
    for _, row in table.iterrows():
        wk, travel, tire_load = QUOTED_ROAD_SWEEP[(row["road.profile.iso8608_class"],
                                                   round(row["maneuver.speed_kph"]))]
        check_quoted(wk, row["wk_weighted_rms_m_s2"])
        check_quoted(travel, 1000.0 * row["rms_suspension_travel_m"])
        check_quoted(tire_load, row["dynamic_tire_load_ratio"])
