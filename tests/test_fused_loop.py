"""The fused closed loop (plant and symbolic controllers in one generated function) gives the
numeric loop's run: every logged signal to 1e-9, the same stop, the same substeps, the same
errors."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
import pytest

from controllers import LinearFilter
from controllers.optimal.gain_schedule import scheduled_lqr
from controllers.optimal.state_feedback import StateFeedback
from controllers.slip.abs_rule import RuleBasedABS
from controllers.slip.slip_control import SlipPI, SlipSlidingMode
from controllers.yaw.esc import ESC
from linear_models import augment_with_reference, bicycle, reference_yaw_rate
from vdc import simulate
from vdc.conventions import WHEELS
from vdc.errors import ConfigError, ParameterError, SimulationError, ValidityError
from vdc.maneuvers import Maneuver, maneuver, step_steer
from vdc.maneuvers.fmvss126 import sine_with_dwell_test
from vdc.plants import HydraulicBrake, PlanarVehicle, series
from vdc.plants.actuators import BAR
from vdc.simulation import Standstill
from vdc.symbolic_law import build_law

AGREEMENT = 1e-9
"""Largest |numeric − fused| / (1 + |numeric|) on any logged signal."""
CAR = PlanarVehicle()
HYDRAULIC = series(HydraulicBrake(), CAR)
SPEED = 80 / 3.6


def assert_same_run(numeric, fused) -> None:
    assert fused.stop_reason == numeric.stop_reason
    np.testing.assert_array_equal(fused.time, numeric.time)
    np.testing.assert_array_equal(fused.substeps, numeric.substeps)
    assert fused.published_names == numeric.published_names
    for table in ("states", "inputs", "outputs", "published"):
        expected, found = getattr(numeric, table), getattr(fused, table)
        assert found.shape == expected.shape
        worst = float(np.max(np.abs(found - expected) / (1 + np.abs(expected)), initial=0.0))
        assert worst <= AGREEMENT, f"{table} differ by {worst:.3g}"


def both_loops(plant, make_controllers, inputs, **options):
    """(numeric run, fused run); the fused one runs on controllers whose step raises, so no
    Python controller code can have run in it."""
    numeric = simulate(plant, make_controllers(), inputs, fused=False, **options)
    controllers = make_controllers()
    for controller in controllers.values():
        controller.step = _no_python_step
    fused = simulate(plant, controllers, inputs, fused=True, **options)
    return numeric, fused


def _no_python_step(t, y, r):
    raise AssertionError("a fused run called a controller's step")


def _pressure_braking(mu_left: float, mu_right: float, speed_kph: float) -> Maneuver:
    signals = {f"brake_pressure_command_{w}": (
        lambda t: 150 * BAR * np.clip((t - 0.1) / 0.15, 0, 1)) for w in WHEELS}
    signals.update({f"mu_{w}": mu_left if w.endswith("l") else mu_right for w in WHEELS})
    return Maneuver("pressure_braking", signals, 10.0, speed_kph / 3.6)


# ----------------------------------------------------------------- the acceptance runs
@pytest.mark.parametrize("upper", ["lqr", "sliding_mode"])
def test_esc_through_the_270_degree_sine_with_dwell(upper):
    test = sine_with_dwell_test(CAR.vehicle, 270.0, 80.0, None)
    numeric, fused = both_loops(HYDRAULIC, lambda: {
        "esc": ESC(CAR.bicycle_parameters(), upper=upper)}, test)
    assert_same_run(numeric, fused)
    assert numeric["esc_active"].any()  # it intervened: the moment law and allocation ran


@pytest.mark.parametrize("controller", ["esc", "abs"])
def test_the_exponential_step_fuses_like_rk4(controller):
    """ETDRK4 at its default step (10 ms under the 100 Hz ESC, 2 ms under the ABS), the ABS
    stop to standstill: the same steps and substeps, the same run."""
    if controller == "esc":
        make = lambda: {"esc": ESC(CAR.bicycle_parameters())}  # noqa: E731
        test, options = sine_with_dwell_test(CAR.vehicle, 270.0, 80.0, None), {}
    else:
        make = lambda: {"abs": RuleBasedABS(CAR.vehicle)}  # noqa: E731
        test, options = _pressure_braking(0.8, 0.8, 60.0), {"stop": [Standstill()]}
    numeric, fused = both_loops(HYDRAULIC, make, test, integrator="etdrk4", **options)
    assert_same_run(numeric, fused)
    assert numeric.time[1] == pytest.approx(0.01 if controller == "esc" else 2e-3)


def test_rule_based_abs_stops_on_split_mu_to_standstill():
    """Select-low rear and the yaw-moment delay on split μ, to a standstill where the wheels
    lock at low speed: the stability guard substeps the same plant steps in both loops."""
    numeric, fused = both_loops(HYDRAULIC, lambda: {"abs": RuleBasedABS(
        CAR.vehicle, select_low_rear=True, yaw_moment_delay=True)},
        _pressure_braking(0.8, 0.3, 60.0), stop=[Standstill()])
    assert_same_run(numeric, fused)
    assert numeric.stop_reason.startswith("standstill")
    assert {0.0, 1.0, 2.0} <= set(np.unique(numeric["abs_phase_fl"]))  # every phase
    assert numeric.substeps.max() > 1


def test_rule_based_abs_with_a_filtered_wheel_acceleration():
    """The wheel-acceleration filter of the ABS on sensor readings, on the truth here: its
    memory advances alike on numbers and on symbols."""
    numeric, fused = both_loops(HYDRAULIC, lambda: {"abs": RuleBasedABS(
        CAR.vehicle, acceleration_time_constant=0.006)}, _pressure_braking(0.9, 0.9, 80.0),
        t_final=1.5)
    assert_same_run(numeric, fused)
    assert 2.0 in set(np.unique(numeric["abs_phase_fl"]))  # it released


@pytest.mark.parametrize("controller", [SlipPI, SlipSlidingMode])
def test_slip_control_stops(controller):
    test = maneuver("straight_braking", speed_kph=60, mu=0.6, duration=10.0)
    numeric, fused = both_loops(CAR, lambda: {"slip": controller(CAR.vehicle, target=0.1)},
                                test, stop=[Standstill()])
    assert_same_run(numeric, fused)


def test_a_reference_filter_and_a_saturated_gain_schedule_at_two_rates():
    """The filter at 20 ms feeds the 10 ms feedback by name (a controller due every other
    tick); the moment saturates, so the integral's anti-windup acts; 2.005 s ends in a part
    tick."""
    vehicle = CAR.bicycle_parameters()
    filter_model = reference_yaw_rate(vehicle, SPEED)
    schedule = scheduled_lqr(
        lambda v: augment_with_reference(bicycle(vehicle, v), reference_yaw_rate(vehicle, v)),
        (15.0, 25.0, 35.0), {"yaw_rate_error_integral": 30.0, "vy": 1.0},
        {"yaw_moment": 1e-8})

    def make():
        return {"reference": LinearFilter(filter_model, dt=0.02),
                "lqr": StateFeedback(schedule, 0.01, limits={"yaw_moment": (-500, 500)})}

    test = step_steer(90.0, speed_kph=80.0)
    numeric, fused = both_loops(CAR, make, test, t_final=2.005)
    assert_same_run(numeric, fused)
    assert np.isclose(np.abs(numeric["yaw_moment"]).max(), 500.0)


def test_the_compiled_fused_loop_equals_the_virtual_machine():
    test = maneuver("straight_braking", speed_kph=60, mu=0.6, duration=2.0)
    runs = [simulate(CAR, [SlipPI(CAR.vehicle)], test, fused=True, compiled=compiled)
            for compiled in (False, True)]
    assert_same_run(*runs)


def test_a_decimated_fused_log_keeps_the_full_logs_rows():
    test = maneuver("straight_braking", speed_kph=60, mu=0.6, duration=1.0)
    full = simulate(CAR, [SlipPI(CAR.vehicle)], test, fused=True)
    kept = simulate(CAR, [SlipPI(CAR.vehicle)], test, fused=True, log_every=7,
                    log=["vx", "brake_torque_fl", "braking_slip_reference_fl"])
    for name in ("vx", "brake_torque_fl", "braking_slip_reference_fl"):
        np.testing.assert_array_equal(kept[name], full[name][::7])


# ----------------------------------------------------------------- a law of one's own
@dataclass
class YawDamper:
    """M_z = −k r at 10 ms, fused through its symbolic law."""

    gain: float = 3000.0
    dt: float = 0.01
    output_names: tuple[str, ...] = ("yaw_moment",)
    published_names: tuple[str, ...] = ("yaw_moment_command",)
    reads: tuple[str, ...] = field(default=("yaw_rate",))

    def reset(self) -> None:
        pass

    def step(self, t, y, r):
        moment = -self.gain * y["yaw_rate"]
        return {"yaw_moment": moment, "yaw_moment_command": moment}

    def symbolic_law(self, measured):
        def body(memory, y, r):
            moment = -self.gain * y["yaw_rate"]
            return [], {"yaw_moment": moment, "yaw_moment_command": moment}

        return build_law(self, measured, self.reads, {}, [], body)


def test_a_validity_limit_stops_both_loops_at_the_same_instant():
    plant = PlanarVehicle(roll=True, roll_angle_limit=0.02)
    errors = []
    for fused in (False, True):
        with pytest.raises(ValidityError, match="roll_angle") as caught:
            simulate(plant, [YawDamper(gain=100.0)], step_steer(60.0, speed_kph=80.0),
                     fused=fused)
        errors.append(caught.value)
    assert errors[1].time == errors[0].time and errors[1].value == errors[0].value


def test_a_non_finite_command_names_the_controller_in_both_loops():
    for fused in (False, True):
        with pytest.raises(SimulationError, match=r"controller 'damper' commanded yaw_moment"):
            simulate(CAR, {"damper": YawDamper(gain=math.inf)}, step_steer(30.0), t_final=1.0,
                     fused=fused)  # −∞ · 0 at the first sample


def test_what_cannot_be_fused_is_named():
    class Plain(YawDamper):
        symbolic_law = None

    with pytest.raises(ConfigError, match=r"'plain' \(Plain\) has no symbolic_law"):
        simulate(CAR, {"plain": Plain()}, step_steer(30.0), t_final=0.1, fused=True)
    auto = simulate(CAR, {"plain": Plain()}, step_steer(30.0), t_final=0.1)  # numeric
    assert auto.time.size == 101
    with pytest.raises(ConfigError, match="cannot be fused as configured"):
        simulate(HYDRAULIC, {"esc": ESC(CAR.bicycle_parameters(), upper="mpc")},
                 step_steer(30.0), t_final=0.1, fused=True)
    with pytest.raises(ConfigError, match="integrates with a fixed step"):
        simulate(CAR, [YawDamper()], step_steer(30.0), t_final=0.1, fused=True,
                 integrator="cvodes")
    with pytest.raises(ParameterError, match="fused must be True, False or 'auto'"):
        simulate(CAR, [YawDamper()], step_steer(30.0), t_final=0.1, fused="yes")


def test_a_law_reading_what_the_plant_does_not_measure_is_named():
    with pytest.raises(ConfigError, match=r"reads 'yaw_rat', which is no output.*"
                                          r"Did you mean 'yaw_rate'"):
        simulate(CAR, [YawDamper(reads=("yaw_rat",))], step_steer(30.0), t_final=0.1,
                 fused=True)
    filter_model = reference_yaw_rate(CAR.bicycle_parameters(), SPEED)
    with pytest.raises(ConfigError, match=r"reads 'steer_front' from r, which no schedule"):
        simulate(CAR, {"reference": LinearFilter(filter_model)}, None, t_final=0.1,
                 fused=True)


def test_a_law_must_give_each_command_and_published_signal():
    damper = YawDamper()
    with pytest.raises(ConfigError, match=r"returns \['yaw_momnet'\] and lacks \['yaw_moment'\]"):
        build_law(damper, CAR.output_names, ("yaw_rate",), {}, [],
                  lambda m, y, r: ([], {"yaw_momnet": y["yaw_rate"],
                                        "yaw_moment_command": y["yaw_rate"]}))


def test_the_gain_schedules_symbolic_entries_interpolate_as_its_gain():
    vehicle = CAR.bicycle_parameters()
    schedule = scheduled_lqr(lambda v: bicycle(vehicle, v), (10.0, 20.0, 40.0),
                             {"yaw_rate": 1.0}, {"yaw_moment": 1e-8})
    for speed in (5.0, 10.0, 14.0, 20.0, 33.0, 40.0, 60.0):
        np.testing.assert_allclose(np.array(schedule.gain_entries(speed), dtype=float),
                                   schedule.gain(speed), rtol=1e-13)


def test_the_rule_based_abs_reports_its_phases_by_name():
    controller = RuleBasedABS(CAR.vehicle)
    assert controller.phase == dict.fromkeys(WHEELS, "apply")
    measured = {"vx": 20.0, **{f"wheel_speed_{w}": 20.0 / CAR.vehicle.wheel_radius * 0.5
                               for w in WHEELS},
                **{f"brake_pressure_{w}": 80 * BAR for w in WHEELS}}
    command = controller.step(0.0, measured, {f"brake_pressure_command_{w}": 100 * BAR
                                              for w in WHEELS})
    assert controller.phase == dict.fromkeys(WHEELS, "release")  # 50 % slip
    assert command["brake_pressure_command_fl"] == 0.0 and command["abs_phase_fl"] == 2.0


# ----------------------------------------------------------------- batches on threads
def _abs_stop(mu: float, speed_kph: float) -> Maneuver:
    return _pressure_braking(mu, mu, speed_kph)


def test_a_batch_on_threads_equals_the_runs_one_by_one():
    from vdc import simulate_batch

    controllers = {"abs": RuleBasedABS(CAR.vehicle)}
    cases = [(0.9, 60.0), (0.5, 70.0), (0.3, 50.0), (0.7, 80.0)]
    tests = [_abs_stop(mu, speed) for mu, speed in cases]
    options = {"t_final": 1.5, "stop": [Standstill(below=15 / 3.6)], "compiled": True}
    alone = [simulate(HYDRAULIC, controllers, test, **options) for test in tests]
    for backend in ("processes", "threads"):
        batch = simulate_batch(HYDRAULIC, controllers, tests, workers=2, backend=backend,
                               **options)
        for one, run in zip(alone, batch, strict=True):
            for table in ("states", "inputs", "outputs", "published"):
                np.testing.assert_array_equal(getattr(run, table), getattr(one, table))
    assert len({float(run["vx"][-1]) for run in alone}) == len(cases)  # the runs differ


def test_a_failing_run_of_a_batch_is_named_or_kept_in_its_place():
    from vdc.simulation.batch import simulate_batch

    good = step_steer(30.0)
    bad = {"steer_front": lambda t: np.where(t > 0.05, np.nan, 0.0)}
    with pytest.raises(SimulationError, match=r"run 1 of the batch failed: schedule "
                                              r"'steer_front' is not finite"):
        simulate_batch(CAR, [YawDamper()], [good, bad], t_final=0.1)
    for backend in ("processes", "threads"):
        results = simulate_batch(CAR, [YawDamper()], [good, bad, good], t_final=0.1,
                                 strict=False, backend=backend, workers=2)
        assert isinstance(results[1], SimulationError) and results[2].time.size == 101
    with pytest.raises(ConfigError, match="has no symbolic_law"):
        simulate_batch(CAR, [type("Plain", (YawDamper,), {"symbolic_law": None})()], [good],
                       t_final=0.1)
    with pytest.raises(ParameterError, match="one initial state per run"):
        simulate_batch(CAR, [YawDamper()], [good, good], x0=[None], t_final=0.1)
    with pytest.raises(ParameterError, match="workers must be a whole number"):
        simulate_batch(CAR, [YawDamper()], [good, good], workers=0, t_final=0.1)
    with pytest.raises(ConfigError, match="backend.*Did you mean 'threads'"):
        simulate_batch(CAR, [YawDamper()], [good], backend="thread", t_final=0.1)
    with pytest.raises(ConfigError, match="always fused"):
        simulate_batch(CAR, [YawDamper()], [good], fused=False, t_final=0.1)


def test_a_changed_setting_is_seen_by_the_next_fused_run():
    """The law is reused while the controller is unchanged, and built anew when a setting
    changes (it is judged by the controller's whole state)."""
    controller = RuleBasedABS(CAR.vehicle)
    test = _abs_stop(0.5, 60.0)
    first = simulate(HYDRAULIC, {"abs": controller}, test, t_final=1.0, fused=True)
    again = simulate(HYDRAULIC, {"abs": controller}, test, t_final=1.0, fused=True)
    np.testing.assert_array_equal(again.states, first.states)
    controller.deceleration_threshold = 30.0
    changed = simulate(HYDRAULIC, {"abs": controller}, test, t_final=1.0, fused=True)
    assert_same_run(simulate(HYDRAULIC, {"abs": controller}, test, t_final=1.0, fused=False),
                    changed)
    assert not np.array_equal(changed.states, first.states)


def test_thresholds_that_differ_share_one_segment_function_and_each_run_is_its_own():
    """The law's numbers are an input of the segment function: two ABS thresholds run one
    function (built and compiled once), and each run equals its own numeric loop."""
    from vdc.simulation.fused_loop import FUNCTIONS

    test = _abs_stop(0.5, 60.0)
    plant = series(HydraulicBrake(), PlanarVehicle())  # a plant of this test alone
    runs = {}
    for threshold in (15.0, 24.0):
        numeric, fused = both_loops(plant, lambda t=threshold: {
            "abs": RuleBasedABS(CAR.vehicle, deceleration_threshold=t)}, test, t_final=1.0)
        assert_same_run(numeric, fused)
        runs[threshold] = fused
        if threshold == 15.0:
            built = len(FUNCTIONS.of(plant))
    assert len(FUNCTIONS.of(plant)) == built, "the second threshold built no new function"
    assert not np.array_equal(runs[15.0].states, runs[24.0].states)


def test_a_laws_numbers_are_lifted_and_reproduce_it_bit_for_bit():
    import casadi as ca

    from vdc.symbolic_law import lift_numbers

    m, y = ca.SX.sym("m", 2), ca.SX.sym("y", 2)
    law = ca.Function("law", [m, y], [
        ca.vertcat(ca.if_else(y[0] > 18.5, m[0] * 2.5, m[1] - 0.06), ca.fmin(y[1], 3.25)),
        ca.sin(y[0]) * 0.5 + ca.atan2(y[1], 7.0)])
    lifted, numbers = lift_numbers(law)
    assert sorted(numbers.tolist()) == sorted([18.5, 2.5, 0.06, 3.25, 0.5, 7.0])
    rng = np.random.default_rng(3)
    for _ in range(50):
        point = [rng.uniform(-30, 30, 2), rng.uniform(-30, 30, 2)]
        for a, b in zip(law(*point), lifted(*point, numbers), strict=True):
            np.testing.assert_array_equal(np.array(a), np.array(b))
    other = numbers.copy()
    other[numbers.tolist().index(18.5)] = -100.0  # the threshold moved: the branch flips
    assert float(lifted([1.0, 2.0], [0.0, 0.0], other)[0][0]) == 2.5
    assert float(law([1.0, 2.0], [0.0, 0.0])[0][0]) == pytest.approx(2.0 - 0.06)


def test_a_law_that_cannot_be_lifted_keeps_its_numbers(monkeypatch):
    def refuse(function):
        raise ValueError("operation 99 has 3 operands")

    monkeypatch.setattr("vdc.symbolic_law.lift_numbers", refuse)
    law = RuleBasedABS(CAR.vehicle).symbolic_law(HYDRAULIC.output_names)
    assert law.lifted.numbers.size == 0
    numeric, fused = both_loops(HYDRAULIC, lambda: {"abs": RuleBasedABS(CAR.vehicle)},
                                _abs_stop(0.5, 60.0), t_final=0.5)
    assert_same_run(numeric, fused)
