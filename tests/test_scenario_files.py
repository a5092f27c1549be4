"""Scenario files: the strict format, every malformed case a one-line ConfigError naming the
place, and the CLI's usage errors, all exit status 2 before anything runs."""

from __future__ import annotations

import dataclasses
import re
from pathlib import Path

import pytest

from vdc.cli import main
from vdc.errors import ConfigError
from vdc.params.toml_io import toml_text
from vdc.scenarios import builtin, collect, load, scenario_names
from vdc.scenarios.builtin_suite import BUILTIN_TABLES
from vdc.scenarios.spec import parse_spec
from vdc.tires import builtin_tir_files

EXAMPLES = Path(__file__).resolve().parents[1] / "examples" / "scenarios"
USAGE = 2


def _abs_dry_text(**replacements: str) -> str:
    text = (EXAMPLES / "abs_dry.toml").read_text(encoding="utf-8")
    for old, new in replacements.items():
        assert old in text, old
        text = text.replace(old, new)
    return text


MALFORMED = {
    "unknown key": ({"rise_time = 0.15": "rise_time = 0.15\nrise_tme = 1.0"},
                    r"\[maneuver\] rise_tme: unknown setting.*Did you mean 'rise_time'"),
    "misspelt manoeuvre": ({'name = "pedal_braking"': 'name = "pedal_brakng"'},
                           r"\[maneuver\] name: unknown 'pedal_brakng'.*'pedal_braking'"),
    "string for a number": ({"speed_kph = 100.0": 'speed_kph = "100"'},
                            r"\[maneuver\] speed_kph: '100' is a number without its unit in a "
                            r"string; write the number \(km/h\)"),
    "negative duration": ({"stop_at_standstill = true":
                           "stop_at_standstill = true\nduration_s = -1.0"},
                          r"\[simulation\] duration_s: must be > 0"),
    "unknown preset": ({'preset = "midsize_sedan"': 'preset = "midsize_sedn"'},
                       r"\[vehicle\] preset: unknown preset.*Did you mean 'midsize_sedan'"),
    "unknown controller setting": (
        {'type = "rule_based_abs"': 'type = "rule_based_abs"\nslip_relase = 0.1'},
        r"\[controllers\.abs\] slip_relase: unknown setting.*Did you mean 'slip_release'"),
    "misspelt controller": ({'type = "rule_based_abs"': 'type = "rule_bsed_abs"'},
                            r"\[controllers\.abs\] type: unknown.*'rule_based_abs'"),
    "controller value out of range": (
        {'type = "rule_based_abs"': 'type = "rule_based_abs"\nslip_release = -0.1'},
        r"\[controllers\.abs\] slip_release: -0\.1 is implausible for ABS release slip "
        r"\(expected 0\.001 to 1\)"),
    "misspelt measure": ({'compute = "longest_wheel_lock"': 'compute = "longest_wheel_lck"'},
                         r"\[metrics\.longest_lock_s\] compute: .*'longest_wheel_lock'"),
    "unknown top-level table": ({"[figures]": "[figure]"},
                                r"top level figure: unknown key.*Did you mean 'figures'"),
    "integer for a boolean": ({"stop_at_standstill = true": "stop_at_standstill = 1"},
                              r"\[simulation\] stop_at_standstill: expected true or false"),
    "road friction of zero": ({"mu = 0.9": "mu = 0.0"}, r"\[road\] mu: must be > 0"),
    "signal measure without a signal": (
        {'compute = "longest_wheel_lock"': 'compute = "max_abs"'},
        r"\[metrics\.longest_lock_s\] signal: measure 'max_abs' needs signal = \"NAME\""),
    "series measure on one run": ({'compute = "stopping_distance"':
                                   'compute = "series_runs"'},
                                  r"\[metrics\] stopping_distance_m: measure 'series_runs' "
                                  r"does not apply to one run"),
    "not TOML": ({"[vehicle]": "[vehicle"}, r"not valid TOML"),
    "friction given twice": (
        {'name = "pedal_braking"\nspeed_kph = 100.0\npressure_bar = 150.0':
         'name = "straight_braking"\nmu = 0.3\nspeed_kph = 100.0'},
        r"\[road\] mu: the road friction is given twice: here and as \[maneuver\] mu = 0\.3"),
    "unknown figure signal": ({'signals = ["vx",': 'signals = ["no_such_signal", "vx",'},
                              r"\[figures\] signals: 'no_such_signal' is no signal of this "
                              r"run"),
    "a name that leaves the output folder": ({'name = "abs_dry"': 'name = "../x"'},
                                             r"name: '\.\./x': a scenario name names its "
                                             r"output files"),
    "cornering stiffness twice": (
        {'preset = "midsize_sedan"': 'preset = "midsize_sedan"\n'
                                     'cornering_stiffness_rear = 100000.0',
         'model = "planar"': 'model = "planar"\ncornering_stiffness = "tires"'},
        r"\[vehicle\] cornering_stiffness_rear: given here, and \[plant\] "
        r"cornering_stiffness = \"tires\" takes it from the tyres"),
    "a wheelbase of nanometres": ({'preset = "midsize_sedan"':
                                   'preset = "midsize_sedan"\nlf = 2e-9'},
                                  r"\[vehicle\] lf: 2e-09 m is implausible for CG to front "
                                  r"axle l_f \(expected 0\.2 to 10 m\)"),
    "a run too long to log": ({"stop_at_standstill = true":
                               "stop_at_standstill = true\nduration_s = 1e9"},
                              r"\[simulation\] duration_s: 1e\+09 s at plant_step_s = 0\.0005 s "
                              r"is 2e\+12 plant steps"),
}


@pytest.mark.parametrize("case", list(MALFORMED))
def test_a_malformed_scenario_exits_2_with_one_line_naming_the_place(case, tmp_path, capsys):
    replacements, message = MALFORMED[case]
    path = tmp_path / "scenario.toml"
    path.write_text(_abs_dry_text(**replacements), encoding="utf-8")
    assert main(["run", str(path), "--out", str(tmp_path / "out")]) == USAGE
    error = capsys.readouterr().err
    assert error.count("\n") == 1, error
    assert str(path) in error
    assert re.search(message, error), error
    assert "Traceback" not in error


def test_a_missing_scenario_file_exits_2(tmp_path, capsys):
    missing = tmp_path / "nowhere.toml"
    assert main(["run", str(missing), "--out", str(tmp_path)]) == USAGE
    assert f"{missing}: no such scenario file" in capsys.readouterr().err


def test_a_missing_vehicle_file_is_named(tmp_path):
    path = tmp_path / "scenario.toml"
    path.write_text(_abs_dry_text(**{'preset = "midsize_sedan"': 'file = "car.toml"'}),
                    encoding="utf-8")
    with pytest.raises(ConfigError, match=r"\[vehicle\] file: no such parameter file"):
        load(path)


def test_a_vehicle_parameter_file_and_field_overrides(tmp_path):
    (tmp_path / "car.toml").write_text("mass = 1700.0\n", encoding="utf-8")
    path = tmp_path / "scenario.toml"
    path.write_text(_abs_dry_text(**{'preset = "midsize_sedan"':
                                     'file = "car.toml"\nlf = 1.2'}), encoding="utf-8")
    with pytest.raises(ConfigError, match=r"\[plant\]: the tyres given give a rear axle "
                                          r"cornering stiffness of 114905 N/rad"):
        load(path).assemble()  # the 1700 kg car keeps the 1500 kg car's stiffness: which?
    path.write_text(_abs_dry_text(**{'preset = "midsize_sedan"': 'file = "car.toml"\nlf = 1.2',
                                     'model = "planar"':
                                     'model = "planar"\ncornering_stiffness = "tires"'}),
                    encoding="utf-8")
    assembled = load(path).assemble()
    assert assembled.parameters.mass == 1700.0 and assembled.parameters.lf == 1.2
    assert assembled.parameters.cornering_stiffness_rear == pytest.approx(114_905, rel=1e-4)


def test_a_sub_table_changes_the_loaded_cars_values_and_keeps_the_rest(tmp_path):
    """``[vehicle.front] damping`` on a full car's file changes the file's front dampers and
    keeps its springs and wheels (not the class defaults'); on the preset, ``[vehicle.vehicle]``
    keeps the preset's roll stiffness (35421 N m/rad, the class default's is 45000)."""
    from vdc.params import FullCarParams, load_toml
    from vdc.params.presets import preset
    from vdc.params.toml_io import save_toml

    car = preset("passenger_full_car")
    stiffer = dataclasses.replace(car.front, spring_stiffness=25_000.0, unsprung_mass=45.0)
    save_toml(dataclasses.replace(car, front=stiffer), tmp_path / "car.toml")
    assert load_toml(FullCarParams, tmp_path / "car.toml").front == stiffer
    table = {**BUILTIN_TABLES["ride_class_c"],
             "vehicle": {"file": "car.toml", "front": {"damping": 2000.0}}}
    front = parse_spec(table, "test", tmp_path).vehicle_settings["front"]
    assert front == dataclasses.replace(stiffer, damping=2000.0)
    table["vehicle"] = {"preset": "passenger_full_car", "vehicle": {"drag_coefficient": 0.32}}
    vehicle = parse_spec(table, "test").vehicle_settings["vehicle"]
    assert vehicle == dataclasses.replace(car.vehicle, drag_coefficient=0.32)
    assert vehicle.roll_stiffness_front == pytest.approx(35_421.25)


def test_a_preset_of_the_wrong_kind_is_refused(tmp_path):
    path = tmp_path / "scenario.toml"
    path.write_text(_abs_dry_text(**{'preset = "midsize_sedan"':
                                     'preset = "passenger_full_car"'}), encoding="utf-8")
    with pytest.raises(ConfigError, match="is a FullCarParams; plant 'planar' takes a "
                                          "VehicleParams"):
        load(path)


@pytest.mark.parametrize(("arguments", "message"), [
    (["suite", "--only", "abs_dri"], "--only: no scenario named 'abs_dri'. Did you mean "
                                     "'abs_dry'"),
    (["regress", "--baseline", "{tmp}/none.json"], "no such baseline file"),
    (["suite", "--only", "step_steer", "--out", "{tmp}/file/sub"], "--out {tmp}/file/sub: "
                                                                    "cannot write there"),
    (["regress", "--only", "step_steer", "--baseline", "{tmp}/file"], "not a JSON baseline"),
    (["suite", "unknown_scenario"], "unknown scenario 'unknown_scenario'"),
    (["baseline", "--write", "{tmp}/file/b.json"], "--write {tmp}/file: cannot write there"),
])
def test_cli_usage_errors_exit_2_before_running(arguments, message, tmp_path, capsys,
                                               monkeypatch):
    (tmp_path / "file").write_text("not a folder", encoding="utf-8")

    def no_runs(*args, **kwargs):
        raise AssertionError("a scenario ran before the usage error was found")

    monkeypatch.setattr("vdc.scenarios.run_suite", no_runs)
    filled = [a.replace("{tmp}", str(tmp_path)) for a in arguments]
    assert main(filled) == USAGE
    error = capsys.readouterr().err
    assert message.replace("{tmp}", str(tmp_path)) in error
    assert error.count("\n") == 1


def test_two_scenarios_of_one_name_are_refused(tmp_path):
    for copy in ("a.toml", "b.toml"):
        (tmp_path / copy).write_text(_abs_dry_text(), encoding="utf-8")
    with pytest.raises(ConfigError, match="two scenarios are named 'abs_dry'"):
        collect([tmp_path])


def test_every_builtin_scenario_is_its_example_file():
    """The shipped files are the built-in tables: parsed, they give the same scenario."""
    files = sorted(EXAMPLES.glob("*.toml"))
    assert [f.stem for f in files] == sorted(scenario_names())
    for file in files:
        from_file = load(file).spec
        from_table = builtin(file.stem).spec
        assert {k: v for k, v in vars(from_file).items() if k != "source"} == {
            k: v for k, v in vars(from_table).items() if k != "source"}, file.name


def test_the_export_writes_exactly_the_shipped_files(tmp_path, capsys):
    assert main(["scenarios", "--export", str(tmp_path)]) == 0
    for name in scenario_names():
        assert (tmp_path / f"{name}.toml").read_text(encoding="utf-8") == (
            EXAMPLES / f"{name}.toml").read_text(encoding="utf-8"), name


def test_toml_text_round_trips_floats_exactly():
    from vdc.scenarios.spec import tomllib

    table = {"a": 0.1 + 0.2, "b": {"c": 1e-300, "d": [1.0, 2]}, "e": "μ = 0.9 \"q\""}
    assert tomllib.loads(toml_text(table)) == table


def test_units_in_scenario_files_are_converted_once():
    spec = parse_spec(BUILTIN_TABLES["abs_dry"], "abs_dry")
    test = load(EXAMPLES / "abs_dry.toml").assemble().maneuver
    assert spec.maneuver.settings["speed_kph"] == 100.0
    assert test.initial_speed == 100.0 / 3.6
    assert test.signals["brake_pressure_command_fl"](10.0) == 150.0 * 1e5


def test_a_metric_may_override_its_measures_tolerance(tmp_path):
    path = tmp_path / "scenario.toml"
    path.write_text(_abs_dry_text(**{'compute = "longest_wheel_lock"':
                                     'compute = "longest_wheel_lock"\n'
                                     'tolerance = { absolute = 0.02, relative = 0.1 }'}),
                    encoding="utf-8")
    (lock,) = [m for m in load(path).spec.metrics if m.name == "longest_lock_s"]
    assert (lock.tolerance.absolute, lock.tolerance.relative) == (0.02, 0.1)
    path.write_text(_abs_dry_text(**{'compute = "longest_wheel_lock"':
                                     'compute = "longest_wheel_lock"\n'
                                     'tolerance = { absolute = -0.02 }'}), encoding="utf-8")
    with pytest.raises(ConfigError, match=r"\[metrics\.longest_lock_s\.tolerance\] absolute: "
                                          r"must be >= 0"):
        load(path)


MY_SUITE = EXAMPLES.parent / "my_suite"


def test_an_lqr_is_designed_by_signal_names_in_the_file():
    scenario = load(MY_SUITE / "side_slip_lqr.toml")
    settings = scenario.spec.controllers["side_slip"].settings
    assert settings["state_weights"] == {"side_slip": 1.0}
    assert settings["limits"] == {"yaw_moment": (-4000.0, 4000.0)}
    (feedback,) = scenario.assemble().make_controllers().values()
    assert feedback.output_names == ("yaw_moment",)
    assert feedback.design.state_names == ("side_slip", "yaw_rate")


@pytest.mark.parametrize(("old", "new", "message"), [
    ("state_weights = { side_slip = 1.0 }", 'state_weights = { side_slip = "1" }',
     r"\[controllers\.side_slip\.state_weights\] side_slip: expected a number"),
    ('model = "bicycle"', 'model = "bicycel"',
     r"\[controllers\.side_slip\]: model must be one of \('bicycle',\).*Did you mean"),
    ("limits = { yaw_moment = [-4000.0, 4000.0] }", 'limits = { yaw_moment = ["a", 1.0] }',
     r"\[controllers\.side_slip\.limits\] yaw_moment: expected a list of numbers"),
    ("input_weights = { yaw_moment = 1e-11 }", "input_weights = { yaw_momnt = 1e-11 }",
     r"\[controllers\.side_slip\]: .*yaw_momnt"),
])
def test_a_bad_lqr_setting_names_its_place(tmp_path, old, new, message):
    text = (MY_SUITE / "side_slip_lqr.toml").read_text(encoding="utf-8")
    assert old in text
    path = tmp_path / "lqr.toml"
    path.write_text(text.replace(old, new), encoding="utf-8")
    with pytest.raises(ConfigError, match=message):
        load(path).assemble()


def test_a_tir_file_is_found_next_to_the_scenario_file(tmp_path, monkeypatch):
    folder = tmp_path / "suite"
    folder.mkdir()
    (folder / "my_tyre.tir").write_bytes(
        builtin_tir_files()["PacejkaBook_Defaults"].read_bytes())
    text = (EXAMPLES / "esc_lqr_sine_with_dwell_mf61.toml").read_text(encoding="utf-8")
    (folder / "scenario.toml").write_text(
        text.replace('file = "MagicFormula61_Parameters"', 'file = "my_tyre.tir"'),
        encoding="utf-8")
    monkeypatch.chdir(tmp_path)  # the working folder is not the scenario's
    tire = load(folder / "scenario.toml").assemble().tire
    assert tire.coefficients.source == str(folder / "my_tyre.tir")
    assert tire.version == "6.1" and tire.coefficients["FNOMIN"] == 4000.0


def test_an_unknown_tir_file_in_a_scenario_names_the_table_and_the_nearest_shipped_one(
        tmp_path):
    text = (EXAMPLES / "esc_lqr_sine_with_dwell_mf61.toml").read_text(encoding="utf-8")
    path = tmp_path / "scenario.toml"
    path.write_text(text.replace('"MagicFormula61_Parameters"', '"MagicFormula61_Parameter"'),
                    encoding="utf-8")
    with pytest.raises(ConfigError, match=r"\[tire\] file: no such \.tir file.*Did you mean "
                                          r"'MagicFormula61_Parameters'"):
        load(path)


def test_the_fmvss_126_series_honours_its_step_and_refuses_a_duration():
    """The series ran at 1 ms with RK4 whatever [simulation] said."""
    tables = dict(BUILTIN_TABLES["sine_with_dwell_no_esc"])
    spec = parse_spec({**tables, "maneuver": {"name": "fmvss126_series",
                                              "amplitudes_deg": [90.0]},
                       "metrics": {"runs": {"compute": "series_runs"}},
                       "simulation": {"plant_step_s": 0.002}}, "series.toml")
    assert spec.plant_step == 0.002
    from vdc.scenarios import Scenario

    result = Scenario(spec).run()
    run = result.runs["run"]
    assert run.time[1] - run.time[0] == pytest.approx(0.002)
    with pytest.raises(ConfigError, match=r"\[simulation\] duration_s: the fmvss126_series "
                                          r"runs each test for as long as FMVSS 126 says"):
        parse_spec({**tables, "maneuver": {"name": "fmvss126_series"},
                    "metrics": {"runs": {"compute": "series_runs"}},
                    "simulation": {"duration_s": 3.0}}, "series.toml")


def test_the_road_friction_replaces_the_manoeuvres_default_and_its_info_says_so(tmp_path):
    path = tmp_path / "scenario.toml"
    path.write_text(_abs_dry_text(**{"mu = 0.9": "mu = 0.3"}), encoding="utf-8")
    assembled = load(path).assemble()
    assert assembled.maneuver.info["road_mu"] == dict.fromkeys(("fl", "fr", "rl", "rr"), 0.3)
    assert "mu" not in assembled.maneuver.info


def test_a_tir_tyre_takes_its_own_peak_as_its_surface_unless_the_file_names_one():
    tables = dict(BUILTIN_TABLES["esc_lqr_sine_with_dwell_mf61"])
    own = parse_spec(tables, "own.toml")
    from vdc.scenarios.assembly import assemble

    assert assemble(own).vehicle_plant.tire.reference_friction == pytest.approx(
        assemble(own).vehicle_plant.tire.peak_friction)
    told = parse_spec({**tables, "tire": {**tables["tire"], "reference_friction": 1.0}},
                      "told.toml")
    assert told.tire.settings["reference_friction"] == 1.0
    with pytest.raises(ConfigError, match=r"\[tire\] reference_friction: 20 is implausible"):
        parse_spec({**tables, "tire": {**tables["tire"], "reference_friction": 20.0}}, "x.toml")
