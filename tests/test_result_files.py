"""A run saved as numpy, Parquet, CSV and MAT files and loaded back is the same run: every
signal, its unit and its table, the stop reason, the info and the guard's substeps; each file
is readable by the tool it is for (pandas, pyarrow, scipy's MAT reader)."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest
from scipy.io import loadmat

from vdc import simulate
from vdc.errors import ConfigError
from vdc.maneuvers import Maneuver
from vdc.plants import HydraulicBrake, PlanarVehicle, series
from vdc.simulation.result_files import matlab_name, sidecar_of
from vdc.simulation.results import SimResult

SUFFIXES = (".npz", ".parquet", ".csv", ".mat")


@pytest.fixture(scope="module")
def run() -> SimResult:
    """A short steer with the guard on (substeps logged) and info of several kinds."""
    from controllers import ESC

    car = PlanarVehicle()
    plant = series(HydraulicBrake(), car)
    test = Maneuver("steer", {"steer_front": lambda t: 0.05 * np.sin(4 * t)}, 0.3, 20.0,
                    info={"amplitude_deg": 90.0, "cones": np.zeros((2, 2)), "label": "é"})
    return simulate(plant, {"esc": ESC(car.bicycle_parameters())}, test)


def _assert_same_run(loaded: SimResult, run: SimResult) -> None:
    for table in ("state_names", "input_names", "output_names", "published_names"):
        assert getattr(loaded, table) == getattr(run, table), table
    for table in ("time", "states", "inputs", "outputs", "published"):  # to the last bit
        np.testing.assert_array_equal(getattr(loaded, table), getattr(run, table),
                                      err_msg=table)
    assert loaded.units == run.units
    assert loaded.stop_reason == run.stop_reason
    assert loaded.info == {"amplitude_deg": 90.0, "cones": [[0.0, 0.0], [0.0, 0.0]],
                           "label": "é"}
    np.testing.assert_array_equal(loaded.substeps, run.substeps)


@pytest.mark.parametrize("suffix", SUFFIXES)
def test_a_run_saved_and_loaded_back_is_the_same_run(tmp_path, run, suffix):
    assert run.published_names and run.substeps is not None  # the run has every part
    _assert_same_run(SimResult.load(run.save(tmp_path / f"run{suffix}")), run)


@pytest.mark.parametrize("suffix", SUFFIXES)
def test_a_file_is_written_whole_or_refused_when_cut(tmp_path, run, suffix):
    path = run.save(tmp_path / f"run{suffix}")
    data = path.read_bytes()
    path.write_bytes(data[: len(data) // 2])
    with pytest.raises(ConfigError):
        SimResult.load(path)


def test_the_csv_has_a_names_row_and_a_units_row_that_pandas_reads(tmp_path, run):
    path = run.save(tmp_path / "run.csv")
    frame = pd.read_csv(path, header=[0, 1])
    assert frame.columns[0] == ("time", "s")
    assert ("yaw_rate", "rad/s") in frame.columns and ("vx", "m/s") in frame.columns
    np.testing.assert_array_equal(frame[("yaw_rate", "rad/s")].to_numpy(), run["yaw_rate"])
    meta = json.loads(sidecar_of(path).read_text(encoding="utf-8"))
    assert meta["state_names"] == list(run.state_names)


def test_a_csv_from_elsewhere_loads_with_every_column_an_output(tmp_path):
    path = tmp_path / "track.csv"
    path.write_text("time,vx,made_up\ns,m/s,N m\n0,20,1\n0.01,19.9,2\n", encoding="utf-8")
    log = SimResult.load(path)
    assert log.output_names == ("vx", "made_up") and log.state_names == ()
    assert log.units == {"vx": "m/s", "made_up": "N m"}
    np.testing.assert_array_equal(log["vx"], [20.0, 19.9])


def test_a_csv_refuses_a_sidecar_of_other_signals_and_a_header_without_units(tmp_path, run):
    path = run.save(tmp_path / "run.csv")
    lines = path.read_text(encoding="utf-8").splitlines(keepends=True)
    path.write_text(lines[0].replace(",yaw_rate,", ",yaw,") + "".join(lines[1:]),
                    encoding="utf-8")
    with pytest.raises(ConfigError, match="describes other signals"):
        SimResult.load(path)
    bare = tmp_path / "bare.csv"
    bare.write_text("vx,time\n1,0\n", encoding="utf-8")
    with pytest.raises(ConfigError, match="'time' first"):
        SimResult.load(bare)


def test_the_mat_file_loads_in_scipy_with_the_signal_names_and_units(tmp_path, run):
    content = loadmat(run.save(tmp_path / "run.mat"), simplify_cells=True)
    assert set(content["signals"]) == set(run.signal_names)
    np.testing.assert_array_equal(content["signals"]["yaw_rate"], run["yaw_rate"])
    np.testing.assert_array_equal(content["time"], run.time)
    assert content["units"]["yaw_rate"] == "rad/s" and content["units"]["time"] == "s"
    raw = loadmat(tmp_path / "run.mat")  # MATLAB's view: column vectors
    assert raw["time"].shape == (run.time.size, 1)


def test_names_matlab_cannot_take_are_mapped_and_clashes_refused(tmp_path):
    assert matlab_name("yaw_rate") == "yaw_rate"
    assert matlab_name("esc.active") == "esc_active"
    assert matlab_name("2nd") == "x2nd"
    assert matlab_name("_a") == "x_a"
    assert len(matlab_name("a" * 80)) == 63
    log = SimResult.from_signals([0.0, 1.0], {"a.b": [1.0, 2.0]}, units={"a.b": "m"})
    loaded = SimResult.load(log.save(tmp_path / "odd.mat"))
    assert loaded.output_names == ("a.b",) and loaded.units == {"a.b": "m"}
    clash = SimResult.from_signals([0.0], {"a.b": [1.0], "a_b": [2.0]},
                                   units={"a.b": "m", "a_b": "m"})
    with pytest.raises(ConfigError, match="both 'a_b' in MATLAB"):
        clash.save(tmp_path / "clash.mat")


def test_parquet_fields_carry_their_units_in_the_arrow_metadata(tmp_path, run):
    pq = pytest.importorskip("pyarrow.parquet")
    schema = pq.read_schema(run.save(tmp_path / "run.parquet"))
    assert schema.field("yaw_rate").metadata[b"unit"] == b"rad/s"
    assert schema.field("time").metadata[b"unit"] == b"s"
    frame = pd.read_parquet(tmp_path / "run.parquet")
    np.testing.assert_array_equal(frame["vx"].to_numpy(), run["vx"])


def test_a_signal_named_time_is_refused(tmp_path):
    log = SimResult.from_signals([0.0], {"time": [0.0]}, units={"time": "s"})
    for suffix in (".csv", ".mat", ".parquet"):
        with pytest.raises(ConfigError, match="named 'time'"):
            log.save(tmp_path / f"t{suffix}")


def test_since_keeps_the_rows_from_an_instant_in_every_table(run):
    later = run.since(0.1)
    kept = run.time >= 0.1
    assert later.time[0] == run.time[kept][0] and later.time.size == int(kept.sum())
    for table in ("states", "inputs", "outputs", "published", "substeps"):
        np.testing.assert_array_equal(getattr(later, table), getattr(run, table)[kept])
