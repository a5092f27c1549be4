"""Logs that scale: ``log_every`` keeps a tenth of a long run in a tenth of the memory, with
the full log's values at the kept instants; ``log`` keeps only the chosen signals."""

from __future__ import annotations

import numpy as np
import pytest

from controllers import ESC
from vdc import simulate
from vdc.errors import ConfigError, ParameterError
from vdc.maneuvers import Maneuver, maneuver
from vdc.plants import HydraulicBrake, LongitudinalVehicle, PlanarVehicle, series
from vdc.simulation import Standstill


def _memory(run) -> int:
    """Bytes of every logged table of a result."""
    return sum(table.nbytes for table in (run.time, run.states, run.inputs, run.outputs,
                                          run.published, run.substeps))


def test_a_600_s_run_logged_every_tenth_step_holds_a_tenth_of_the_memory():
    plant = LongitudinalVehicle()
    test = Maneuver("cruise", {"drive_torque": lambda t: 300.0 + 200.0 * np.sin(0.05 * t)},
                    600.0, 20.0)
    full = simulate(plant, None, test)
    tenth = simulate(plant, None, test, log_every=10)
    assert full.time.size == 600_001 and tenth.time.size == 60_001  # t = 0 to 600 s
    assert _memory(tenth) / _memory(full) == pytest.approx(60_001 / 600_001, rel=1e-9)
    for name in full.signal_names:
        np.testing.assert_array_equal(tenth[name], full[name][::10], err_msg=name)


def test_a_decimated_closed_loop_with_chosen_signals_is_the_full_log_at_its_instants():
    car = PlanarVehicle()
    plant = series(HydraulicBrake(), car)
    test = maneuver("sine_with_dwell", amplitude_deg=200.0)
    chosen = ["yaw_rate", "vx", "esc_active", "brake_pressure_fl", "wheel_speed_rr"]
    full = simulate(plant, {"esc": ESC(car.bicycle_parameters())}, test)
    kept = simulate(plant, {"esc": ESC(car.bicycle_parameters())}, test, log_every=7,
                    log=chosen)
    assert set(kept.signal_names) == set(chosen)
    for name in chosen:
        np.testing.assert_array_equal(kept[name], full[name][::7], err_msg=name)
    assert kept.units["esc_active"] == "-" and set(kept.units) == set(chosen)


def test_a_stop_inside_a_decimated_run_keeps_the_rows_up_to_it():
    plant = LongitudinalVehicle()
    test = Maneuver("stop", {"brake_torque_front": 1500.0, "brake_torque_rear": 1000.0},
                    20.0, 15.0)
    full = simulate(plant, None, test, stop=[Standstill()])
    kept = simulate(plant, None, test, stop=[Standstill()], log_every=4)
    assert kept.stop_reason == full.stop_reason and kept.time.size == -(-full.time.size // 4)
    np.testing.assert_array_equal(kept["vx"], full["vx"][::4])


@pytest.mark.parametrize("options, error, match", [
    ({"log_every": 0}, ParameterError, "log_every must be a whole number of plant steps"),
    ({"log_every": 2.5}, ParameterError, "log_every must be a whole number"),
    ({"log_every": True}, ParameterError, "log_every must be a whole number"),
    ({"log": ["yaw_rat"]}, ConfigError, "no signal of this run. Did you mean 'yaw_rate'"),
    ({"log": "yaw_rate"}, ConfigError, "a sequence of signal names; got the string"),
])
def test_log_options_are_checked(options, error, match):
    with pytest.raises(error, match=match):
        simulate(PlanarVehicle(), None, Maneuver("coast", {}, 0.01, 20.0), **options)


def test_a_result_decimated_after_the_run_is_the_decimated_log():
    plant = LongitudinalVehicle()
    test = Maneuver("cruise", {"drive_torque": 300.0}, 2.0, 20.0)
    full = simulate(plant, None, test)
    kept = simulate(plant, None, test, log_every=3)
    thinned = full.decimated(3)
    for name in full.signal_names:
        np.testing.assert_array_equal(thinned[name], kept[name], err_msg=name)
    np.testing.assert_array_equal(thinned.time, kept.time)
    with pytest.raises(ConfigError, match="every must be a whole number >= 1"):
        full.decimated(0)
