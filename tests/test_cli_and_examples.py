"""The command line and the examples run headless and write their figures."""

from __future__ import annotations

import os
import runpy
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from vdc import __version__
from vdc.cli import main

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
FIGURES = ("tire_lateral.png", "tire_longitudinal.png", "tire_aligning_moment.png",
           "tire_combined.png", "tire_friction_ellipse.png")
PNG_SIGNATURE = b"\x89PNG\r\n\x1a\n"


def _assert_figures(folder: Path) -> None:
    for name in FIGURES:
        path = folder / name
        assert path.read_bytes().startswith(PNG_SIGNATURE), name
        assert path.stat().st_size > 20_000, f"{name} looks empty"


def test_version(capsys):
    with pytest.raises(SystemExit) as exit_info:
        main(["--version"])
    assert exit_info.value.code == 0
    assert __version__ in capsys.readouterr().out


def test_tires_command_writes_the_figures_and_prints_their_paths(tmp_path, capsys):
    assert main(["tires", "--out", str(tmp_path)]) == 0
    printed = capsys.readouterr().out.split()
    assert [Path(p).name for p in printed] == list(FIGURES)
    _assert_figures(tmp_path)


def test_tires_command_rejects_a_non_positive_load(tmp_path):
    with pytest.raises(SystemExit) as exit_info:
        main(["tires", "--out", str(tmp_path), "--load", "-5"])
    assert exit_info.value.code == 2


def test_tires_command_draws_a_tir_file(tmp_path, capsys):
    assert main(["tires", "--tir", "MagicFormula61_Parameters", "--out", str(tmp_path)]) == 0
    printed = [Path(p).name for p in capsys.readouterr().out.split()]
    assert printed == [f"MagicFormula61_Parameters_{kind}.png"
                       for kind in ("pure_slip", "combined_slip", "moments")]
    for name in printed:
        assert (tmp_path / name).read_bytes().startswith(PNG_SIGNATURE)
        assert (tmp_path / name).stat().st_size > 30_000, f"{name} looks empty"


def test_tires_command_names_a_missing_tir_file(tmp_path, capsys):
    assert main(["tires", "--tir", "no_such.tir", "--out", str(tmp_path)]) == 2
    assert "no such .tir file" in capsys.readouterr().err


def test_no_command_is_a_usage_error(capsys):
    assert main([]) == 2
    printed = capsys.readouterr()
    assert printed.out == ""
    assert "usage: vdc" in printed.err and "a command is required" in printed.err


def _run(arguments, tmp_path):
    environment = {**os.environ, "MPLBACKEND": "Agg"}
    return subprocess.run(
        [sys.executable, *arguments], capture_output=True, text=True, env=environment,
        cwd=tmp_path, timeout=240, check=False,
    )


def test_python_dash_m_vdc_runs(tmp_path):
    completed = _run(["-m", "vdc", "--version"], tmp_path)
    assert completed.returncode == 0, completed.stderr
    assert __version__ in completed.stdout


def _run_example(script: str, arguments: list[str], capsys) -> str:
    """Run an example as its own ``__main__`` in this process (so that every figure it saves
    is checked for units, conftest.py); its standard output."""
    argv = sys.argv
    sys.argv = [str(EXAMPLES / script), *arguments]
    try:
        runpy.run_path(str(EXAMPLES / script), run_name="__main__")
    finally:
        sys.argv = argv
    return capsys.readouterr().out


def test_tire_curves_example_writes_the_tyre_figures(tmp_path, capsys, monkeypatch):
    """The example is `vdc tires` from a script: its arguments reach write_tire_figures (the
    figures themselves are drawn and checked by the test of `vdc tires` above)."""
    calls = []

    def record(out, load, models):
        calls.append((out, load, tuple(models)))
        return [Path(out) / name for name in FIGURES]

    monkeypatch.setattr("vdc.plots.tires.write_tire_figures", record)
    printed = _run_example("tire_curves.py", ["--out", str(tmp_path), "--load", "3000"], capsys)
    from vdc.tires import default_models

    every = tuple(default_models())
    assert calls == [(str(tmp_path), 3000.0, every)]
    assert printed.split()[-1].endswith(FIGURES[-1])
    _run_example("tire_curves.py", ["--out", str(tmp_path), "--quick"], capsys)
    assert calls[-1] == (str(tmp_path), 4000.0, every[:3])  # --quick: the first three


@pytest.mark.parametrize(
    "script, figures, printed",
    [
        ("bicycle_frequency_response.py",
         ("bicycle_bode.png", "bicycle_step.png", "bicycle_poles.png"), "v_crit [km/h]"),
        ("suspension_transmissibility.py",
         ("quarter_car_transmissibility.png", "full_car_modes.png"), "front wheel hop"),
        ("active_suspension_road.py",
         ("suspension_transmissibility_controllers.png", "suspension_tradeoff.png"),
         "skyhook (semi-active)"),
        ("active_anti_roll_bar.py",
         ("active_anti_roll_bar_fishhook.png", "active_anti_roll_bar_balance.png"),
         "understeer gradient at 4 m/s²"),
        ("sine_with_dwell.py", ("swd_yaw_rate.png", "swd_ratios.png"), "at 0.3 g"),
        ("abs_straight_braking.py", ("abs_dry.png", "abs_split_mu.png"), "rule-based ABS"),
        ("abs_friction_batch.py", ("abs_stopping_distance_over_friction.png",),
         "ideal / achieved"),
        ("tcs_launch.py", ("tcs_launch.png",), "mean acceleration"),
        ("estimation_truth_vs_estimate.py", ("estimation_abs_split_mu.png",
                                             "estimation_esc_ice.png"), "ESC on ice: stable"),
        ("esc_sine_with_dwell.py", ("esc_swd_ratios.png", "esc_swd_traces.png"), "LQR"),
        ("rear_wheel_steering.py", ("rws_step_steer.png", "rws_speed_schedule.png"),
         "rear steer + front overlay"),
        ("rollover_control.py", ("rollover_control_fishhook.png",),
         "rollover control + active bars"),
        ("torque_vectoring.py", ("tv_sine_with_dwell.png", "tv_understeer_balance.png"),
         "aiming at 1 deg/g"),
        ("chassis_coordinator.py", ("coordinator_sine_with_dwell.png",), "rear steer"),
        ("regenerative_braking.py", ("regenerative_braking.png",), "gentle, dry"),
        ("nmpc_lane_change.py", ("nmpc_lane_change.png",), "median solve [ms]"),
        ("tir_tyre.py", tuple(f"MagicFormula61_Parameters_{kind}.png" for kind in
                              ("pure_slip", "combined_slip", "moments")),
         "understeer gradient [deg/g]"),
    ],
)
def test_analysis_examples_run_headless(tmp_path, script, figures, printed, capsys):
    printed_out = _run_example(script, ["--out", str(tmp_path), "--quick"], capsys)
    assert printed in printed_out
    for name in figures:
        path = tmp_path / name
        assert path.read_bytes().startswith(PNG_SIGNATURE), name
        assert path.stat().st_size > 20_000, f"{name} looks empty"


def test_cone_tests_example_runs_headless(tmp_path, capsys):
    printed = _run_example("cone_tests.py", ["--out", str(tmp_path)], capsys)
    rows = [line for line in printed.splitlines() if "km/h" in line]
    assert len(rows) == 3 and all(line.split()[-3] == "0" for line in rows)  # no cone hit
    assert (tmp_path / "cone_tests.png").stat().st_size > 20_000


def _readme_python_blocks() -> list[str]:
    readme = (EXAMPLES.parent / "README.md").read_text(encoding="utf-8")
    return [block.split("```", 1)[0] for block in readme.split("```python\n")[1:]]


def test_readme_python_examples_run():
    tyre_block, tir_block, linear_block, simulation_block, control_block = (
        _readme_python_blocks())
    namespace: dict = {}
    exec(compile(tyre_block, "README.md", "exec"), namespace)  # noqa: S102 - our own README
    assert namespace["forces"].Fx < 0, "the README's wheel is braking"
    namespace = {}
    exec(compile(tir_block, "README.md", "exec"), namespace)  # noqa: S102 - our own README
    out = namespace["out"]
    assert out["Fx"] < 0 and out["Fy"] < 0, "ISO-W: braking, and positive α gives negative F_y"
    assert {"Mx", "My", "Re", "Rl"} <= set(out)
    assert namespace["car"].rear_tire is namespace["mf61"]
    namespace = {}
    exec(compile(linear_block, "README.md", "exec"), namespace)  # noqa: S102 - our own README
    assert namespace["yaw_gain"] == pytest.approx(
        namespace["cornering"].yaw_rate_gain(namespace["car"], 25.0), rel=1e-10
    )
    assert namespace["speed_limit"] == pytest.approx(37.5, abs=0.05)
    assert "yaw_rate_error" in namespace["design"].output_labels
    namespace = {}
    exec(compile(simulation_block, "README.md", "exec"), namespace)  # noqa: S102 - our own README
    assert namespace["verdict"] is False  # without ESC the car spins at 120° (≈ 5.8 A)
    assert namespace["run"].time[-1] > namespace["test"].info["completion_of_steer"] + 1.75

    namespace = {}
    exec(compile(control_block, "README.md", "exec"), namespace)  # noqa: S102 - our own README
    assert namespace["design"].input_names == ("yaw_moment",)
    assert namespace["swd"].stable and namespace["swd"].responsive()
    frame = namespace["frame"]
    assert frame.attrs["units"]["yaw_rate_reference"] == "rad/s"
    assert frame["yaw_rate_reference"].abs().max() > 0.3  # the filter followed the steer
    assert namespace["result"].passed
    assert list(namespace["table"]["stable"]) == [True, True]


def test_the_users_own_pytest_example_passes_on_its_baseline():
    """examples/my_suite: a user's scenario file, baseline and pytest check, as documented."""
    import importlib.util

    path = EXAMPLES / "my_suite" / "test_my_suite.py"
    spec = importlib.util.spec_from_file_location("my_suite_example", path)
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    from vdc.scenarios.testing import scenario_params

    cases = scenario_params(EXAMPLES / "my_suite")
    assert [case.id for case in cases] == ["abs_wet_road", "side_slip_lqr"]
    for case in cases:
        module.test_scenario_meets_its_requirements_and_has_not_moved(*case.values)


def test_the_abs_example_prints_no_distance_for_a_stop_that_did_not_stop():
    """The locked car on ice still sliding at 8 km/h when the run ends has no stopping
    distance: the example says so instead of printing the distance to the end of the run."""
    from vdc.simulation.results import SimResult

    example = runpy.run_path(str(EXAMPLES / "abs_straight_braking.py"), run_name="abs_example")
    time = np.arange(0.0, 25.0, 1e-2)
    sliding = np.maximum(100 / 3.6 - 1.5 * time, 8 / 3.6)
    run = SimResult.from_signals(time, {"speed": sliding}, info={"brake_start": 0.2})
    assert example["distance"](run) == "no stop (8 km/h)"
    stopped = SimResult.from_signals(time, {"speed": np.maximum(100 / 3.6 - 2.0 * time, 0.0)},
                                     info={"brake_start": 0.0})
    assert float(example["distance"](stopped)) == pytest.approx((100 / 3.6) ** 2 / 4, rel=1e-3)
