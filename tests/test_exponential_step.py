"""The exponential plant step (``integrator="etdrk4"``): its φ-functions against their integral
form, the step against Cox & Matthews' formula written with matrix exponentials, its stability
limit against its own linearised propagator, and its accuracy at the default step on a smooth
braking + sine-steer run and on an ABS stop, against a 0.05 ms RK4 reference — at any step up to
10 ms it meets the bound or the guard refuses."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest
import scipy.integrate
import scipy.linalg
from hypothesis import given, settings
from hypothesis import strategies as st
from quoted_numbers import check_quoted

from vdc import simulate
from vdc.conventions import WHEELS
from vdc.errors import ConfigError, SimulationError
from vdc.plants import NonlinearBicycle, PlanarVehicle
from vdc.plants.base import Plant
from vdc.plants.exponential_step import phi_functions, reduced_jacobian, split_rows
from vdc.simulation import Standstill
from vdc.simulation.step_guard import largest_stable_step
from vdc.simulation.wiring import default_plant_step

REFERENCE_STEP = 5e-5
"""[s] The RK4 reference's step."""
BOUND = 1e-3
"""The accuracy asked of the default step: of each signal's peak (ωR: of the start speed)."""
START_SPEED = 80 / 3.6
"""[m/s]"""
CAR = PlanarVehicle()


# ----------------------------------------------------------------- the φ-functions
def _phi_by_integral(k: int, z: float) -> float:
    """φ_k(z) = ∫₀¹ e^{(1−s) z} s^{k−1} / (k−1)! ds (k ≥ 1), by adaptive quadrature."""
    value, _ = scipy.integrate.quad(lambda s: math.exp((1 - s) * z) * s ** (k - 1), 0.0, 1.0,
                                    epsabs=0.0, epsrel=1e-13, limit=200)
    return value / math.factorial(k - 1)


@pytest.mark.parametrize("z", [-400.0, -20.0, -1.0, -0.51, -0.49, -1e-3, 0.0, 1e-7, 0.3,
                               0.6, 4.0])
def test_the_phi_functions_match_their_integral_form(z):
    """Both sides of the series radius (0.5), at a stiff wheel (−400) and at rest (0)."""
    import casadi as ca

    symbol = ca.SX.sym("z")
    values = ca.Function("phi", [symbol], phi_functions(symbol, 4))(z)
    assert float(values[0]) == pytest.approx(math.exp(z), rel=1e-15)
    for k in range(1, 5):
        assert float(values[k]) == pytest.approx(_phi_by_integral(k, z), rel=1e-12), k


# ----------------------------------------------------------------- the step's formula
class LinearStiff(Plant):
    """ẋ = A x + B u with two stiff states (spins) coupled both ways to two slow ones."""

    state_names = ("spin_a", "spin_b", "slow_a", "slow_b")
    input_names = ("push",)
    output_names = ("slow_a_out",)
    signal_units = {"spin_a": "1", "spin_b": "1", "slow_a": "1", "slow_b": "1", "push": "1",
                    "slow_a_out": "1"}

    def __init__(self, matrix: np.ndarray, stiff=("spin_a", "spin_b")) -> None:
        self.matrix, self.stiff = np.asarray(matrix, float), stiff

    def equations(self, x, u):
        state = [getattr(x, n) for n in self.state_names]
        rates = {n: sum(self.matrix[i, j] * state[j] for j in range(4)) + (i + 1) * u.push
                 for i, n in enumerate(self.state_names)}
        return rates, {"slow_a_out": x.slow_a}

    def stiff_modes(self, x, u):
        return {name: 0.0 for name in self.stiff}

    def declared_input_roles(self):
        return {"push": "control"}


STIFF_MATRIX = np.array([[-900.0, 0.0, 850.0, 30.0],
                         [0.0, -2500.0, -40.0, 2400.0],
                         [3.0, 1.0, -3.0, 0.5],
                         [0.5, 4.0, 0.2, -4.5]])


def _phi_matrices(matrix: np.ndarray, highest: int) -> list[np.ndarray]:
    """φ₀(M) … φ_highest(M) from one matrix exponential of the augmented matrix
    [[M, I, 0, …], [0, 0, I, …], …] (its first block row is φ₀, φ₁, …)."""
    n = matrix.shape[0]
    augmented = np.zeros(((highest + 1) * n,) * 2)
    augmented[:n, :n] = matrix
    for k in range(highest):
        augmented[k * n:(k + 1) * n, (k + 1) * n:(k + 2) * n] = np.eye(n)
    exponential = scipy.linalg.expm(augmented)
    return [exponential[:n, k * n:(k + 1) * n] for k in range(highest + 1)]


def _cox_matthews_step(linear: np.ndarray, remainder, x: np.ndarray, h: float) -> np.ndarray:
    """One ETDRK4 step of ẋ = L x + N(x), written out as Cox & Matthews (2002) eq. 26–29 with
    the matrix φ-functions: an independent code path (numpy, scipy's expm)."""
    full, half = _phi_matrices(h * linear, 3), _phi_matrices(h / 2 * linear, 1)
    n_x = remainder(x)
    a = half[0] @ x + h / 2 * half[1] @ n_x
    n_a = remainder(a)
    b = half[0] @ x + h / 2 * half[1] @ n_a
    n_b = remainder(b)
    c = half[0] @ a + h / 2 * half[1] @ (2 * n_b - n_x)
    n_c = remainder(c)
    return full[0] @ x + h * ((full[1] - 3 * full[2] + 4 * full[3]) @ n_x
                              + 2 * (full[2] - 2 * full[3]) @ (n_a + n_b)
                              + (4 * full[3] - full[2]) @ n_c)


def _stiff_rows_only(matrix: np.ndarray, rows) -> np.ndarray:
    linear = np.zeros_like(matrix)
    linear[rows] = matrix[rows]
    return linear


@pytest.mark.parametrize("h", [1e-4, 2e-3, 1e-2])
def test_on_a_linear_plant_the_step_is_cox_and_matthews_formula(h):
    plant = LinearStiff(STIFF_MATRIX)
    rows, _ = split_rows(plant)
    linear = _stiff_rows_only(STIFF_MATRIX, rows)
    push, forcing = 0.7, np.arange(1, 5) * 0.7
    x = np.array([0.3, -1.2, 2.0, 0.5])
    expected = _cox_matthews_step(linear, lambda v: (STIFF_MATRIX - linear) @ v + forcing, x, h)
    found = np.asarray(plant.step_function(h, "etdrk4")(x, [push])[0]).ravel()
    np.testing.assert_allclose(found, expected, rtol=1e-12, atol=1e-13)


def test_where_only_the_stiff_rows_move_the_step_is_exact():
    """Slow states held (zero rows), the stiff ones at h·σ up to 25: e^{hA} x to round-off."""
    matrix = STIFF_MATRIX.copy()
    matrix[2:] = 0.0
    plant = LinearStiff(matrix)
    x, h = np.array([0.3, -1.2, 2.0, 0.5]), 1e-2
    found = np.asarray(plant.step_function(h, "etdrk4")(x, [0.0])[0]).ravel()
    np.testing.assert_allclose(found, scipy.linalg.expm(h * matrix) @ x, rtol=1e-12,
                               atol=1e-14)


def test_without_stiff_modes_the_step_is_rk4():
    plant = NonlinearBicycle()
    assert split_rows(plant)[0] == []
    rng = np.random.default_rng(3)
    x = plant.initial_state(25.0) + rng.normal(0, 0.1, len(plant.state_names))
    u = plant.input_vector({"steer_front": 0.02})
    rk4 = np.asarray(plant.step_function(5e-3, "rk4")(x, u)[0]).ravel()
    exponential = np.asarray(plant.step_function(5e-3, "etdrk4")(x, u)[0]).ravel()
    np.testing.assert_allclose(exponential, rk4, rtol=1e-14, atol=1e-15)


# ----------------------------------------------------------------- its stability limit
def _propagator(jacobian: np.ndarray, rows, h: float) -> np.ndarray:
    """The ETDRK4 step of the linearisation ẋ = J x, L the stiff rows of J, as a matrix."""
    linear = _stiff_rows_only(jacobian, rows)
    columns = [_cox_matthews_step(linear, lambda v: (jacobian - linear) @ v, e, h)
               for e in np.eye(jacobian.shape[0])]
    return np.column_stack(columns)


@pytest.mark.parametrize("speed", [0.3, 1.0, 3.0])
@pytest.mark.parametrize("brake", [0.0, 800.0])
def test_the_stability_limit_is_rk4s_on_the_reduced_jacobian(speed, brake):
    """The guard's reading (RK4's region on the Schur complement of the stiff block) is the
    step's true limit: its propagator is stable at 0.95 of it and grows at 1.05 (the wheels'
    own modes, tens to hundreds of times faster, decay at either)."""
    x = CAR.initial_state(speed)
    rows, others = split_rows(CAR)
    x[rows] *= 0.97 if brake else 1.0
    u = CAR.input_vector({**{f"brake_torque_{w}": brake for w in WHEELS}, "steer_front": 0.03})
    jacobian = np.asarray(CAR.state_jacobian(x, u))
    limit = largest_stable_step(np.linalg.eigvals(reduced_jacobian(jacobian, rows, others,
                                                                   1e-2)))
    radius = lambda h: np.abs(np.linalg.eigvals(_propagator(jacobian, rows, h))).max()  # noqa: E731
    assert radius(0.95 * limit) <= 1 + 1e-9
    assert radius(1.05 * limit) > 1 + 1e-6
    # the wheels alone would allow RK4 far less: their modes are what the step takes out
    assert largest_stable_step(np.linalg.eigvals(jacobian)) < limit / 10


# ----------------------------------------------------------------- accuracy
DURATION = 6.0
"""[s] The smooth run: sine steer and two braking pulses (C¹ inputs)."""


def _smooth_inputs() -> dict:
    pulses = lambda t: 600 * (0.5 - 0.5 * np.cos(2 * np.pi * t / 2.0)) * (t < 4.0)  # noqa: E731
    inputs = {"steer_front": lambda t: 0.04 * np.sin(2 * np.pi * 0.5 * t)}
    for wheel in WHEELS:
        share = 1.3 if wheel.startswith("f") else 0.7
        inputs[f"brake_torque_{wheel}"] = lambda t, s=share: s * pulses(t)
    return inputs


def _smooth_run(**options):
    return simulate(CAR, None, _smooth_inputs(), DURATION, x0=CAR.initial_state(START_SPEED),
                    **options)


@pytest.fixture(scope="module")
def smooth_reference():
    return _smooth_run(plant_dt=REFERENCE_STEP, compiled=True)


def _gaps(run, reference) -> dict[str, float]:
    """The largest differences from the reference at the run's times, as fractions of each
    signal's peak (v_x, v_y, r) or of the start speed (ωR of every wheel)."""
    radius = CAR.vehicle.wheel_radius
    gaps = {}
    for name in ("vx", "vy", "yaw_rate"):
        at_run = np.interp(run.time, reference.time, reference[name])
        gaps[name] = np.max(np.abs(run[name] - at_run)) / np.max(np.abs(reference[name]))
    spins = [np.max(np.abs(run[f"wheel_speed_{w}"] - np.interp(
        run.time, reference.time, reference[f"wheel_speed_{w}"]))) for w in WHEELS]
    gaps["wheel_speed_times_radius"] = max(spins) * radius / reference["vx"][0]
    return gaps


def test_the_default_step_meets_the_bound_on_a_smooth_run(smooth_reference):
    """10 ms by default (no controllers), within 1e-3; RK4 at that step is not (its guard
    substeps every step), and the new step takes no substeps at this speed."""
    run = _smooth_run(integrator="etdrk4")
    assert run.time[1] - run.time[0] == pytest.approx(0.01)
    gaps = _gaps(run, smooth_reference)
    assert max(gaps.values()) < BOUND, gaps
    check_quoted("exponential.smooth_gap", max(gaps.values()))
    assert run.substeps.max() == 1
    assert _smooth_run(plant_dt=0.01).substeps.min() > 1


@settings(max_examples=8, deadline=None)
@given(st.integers(min_value=round(DURATION / 0.01), max_value=round(DURATION / 1e-3)))
def test_no_step_up_to_10_ms_gives_a_silent_wrong_answer(smooth_reference, steps):
    """Any plant step DURATION / steps in [1 ms, 10 ms]: within the bound, or refused."""
    try:
        run = _smooth_run(integrator="etdrk4", plant_dt=DURATION / steps)
    except SimulationError as error:
        assert "ETDRK4 is unstable" in str(error)
        return
    gaps = _gaps(run, smooth_reference)
    assert max(gaps.values()) < BOUND, (DURATION / steps, gaps)


def test_braking_to_standstill_the_guard_substeps_below_walking_speed():
    """Straight braking at 0.6 g to a stop at 10 ms: the chassis' own slip stiffness, which
    grows like 1/v, passes the step's limit below about 1 m/s; the guard substeps there, names
    a chassis state, and the run keeps within the bound (of the start speed) of a 0.05 ms RK4
    run to the stop."""
    peaks = {w: 1200.0 if w.startswith("f") else 600.0 for w in WHEELS}  # [N m]
    brakes = {f"brake_torque_{w}": (lambda t, peak=peak: np.minimum(t / 0.3, 1.0) * peak)
              for w, peak in peaks.items()}
    options = dict(x0=CAR.initial_state(10.0), stop=[Standstill()])
    run = simulate(CAR, None, brakes, 4.0, integrator="etdrk4", **options)
    reference = simulate(CAR, None, brakes, 4.0, plant_dt=REFERENCE_STEP, **options)
    assert run.stop_reason.startswith("standstill")
    assert run.substeps.max() > 1
    assert run.stability_limit.state not in split_names(CAR)  # a chassis state
    # a period is substepped as a whole (0.5 s open loop): the one that reaches the stop
    assert (run.substeps[run["vx"] > 4.0] == 1).all()
    shared = run.time <= reference.time[-1]
    for name in ("vx", *(f"wheel_speed_{w}" for w in WHEELS)):
        scale = 1.0 if name == "vx" else CAR.vehicle.wheel_radius
        gap = np.max(np.abs(run[name][shared] - np.interp(run.time[shared], reference.time,
                                                          reference[name]))) * scale
        assert gap < BOUND * reference["vx"][0], name


@pytest.mark.parametrize("plant_dt", [2e-3, 1e-2, 2e-2])
def test_a_wheel_that_locks_inside_a_step_is_substepped_not_overshot(plant_dt):
    """A wheel braked at 2500 N m locks within a few hundredths of a second. The step holds the
    diagonal of its rolling start (the tyre's slope); the brake's slope at rest, 2100 1/s,
    would come in explicitly and overshoot the lock (by 0.004, 0.1 and 0.2 of the start speed
    in ωR at these steps, measured without that reading). The guard reads that bound wherever
    the wheel can reach rest before its next reading and substeps: within 1e-3 of a 0.1 ms RK4
    run."""
    from vdc.plants import SingleWheel

    def braked(step, integrator):
        return simulate(SingleWheel(), None, {"brake_torque": 2500.0},
                        step * max(1, round(1.0 / step)), x0={"vx": 27.78}, plant_dt=step,
                        integrator=integrator)

    run, fine = braked(plant_dt, "etdrk4"), braked(1e-4, "rk4")
    rows = round(plant_dt / 1e-4)
    radius = SingleWheel().vehicle.wheel_radius
    for name, scale in (("vx", 1.0), ("wheel_speed", radius)):
        gap = np.max(np.abs(run[name] - fine[name][::rows][:run.time.size])) * scale
        assert gap < BOUND * 27.78, name
    assert run.substeps.max() > 1
    assert run.stability_limit.state == "wheel_speed"


def split_names(plant) -> tuple[str, ...]:
    """The plant's declared stiff states."""
    return tuple(plant.state_names[row] for row in split_rows(plant)[0])


def test_beyond_the_most_substeps_the_error_names_the_integrator_and_remedy():
    matrix = STIFF_MATRIX.copy()
    matrix[2, 2] = -1e7  # a slow state that is not declared stiff, and is
    with pytest.raises(SimulationError, match=r"ETDRK4 is unstable at this step: .* 'slow_a'"
                                              r".*Use plant_dt <= .* or integrator='cvodes'"):
        simulate(LinearStiff(matrix), None, {"push": 1.0}, 0.1, plant_dt=0.01,
                 integrator="etdrk4")


# ----------------------------------------------------------------- the ABS stop
@pytest.fixture(scope="module")
def abs_stop():
    from vdc.scenarios import builtin

    scenario = builtin("abs_dry").assemble()
    stop = [Standstill("speed")]
    reference = simulate(scenario.plant, scenario.make_controllers(), scenario.maneuver,
                         plant_dt=REFERENCE_STEP, stop=stop)
    return scenario, reference


def test_on_an_abs_stop_the_default_step_meets_the_bound(abs_stop):
    """The ABS's commands of the reference stop, replayed at the default step (2 ms, the
    controller's period): within 1e-3 of the reference in v_x and ωR. Replayed, because closed
    around a rule-based ABS a pointwise comparison is decided by the thresholds: one reading
    on the other side of a threshold and the valve cycles a period apart (RK4 at 0.25 ms is
    2e-3 off the reference in ωR that way, at 0.5 ms 3e-5). Closed, the stop itself — its
    distance — agrees within 0.5 %."""
    scenario, reference = abs_stop
    plant = scenario.plant
    commands = {name: reference[name] for name in plant.input_names
                if name.startswith("brake_pressure_command")}
    replay = {name: (lambda t, v=values: v[np.minimum(np.round(np.asarray(t) / REFERENCE_STEP
                                                               - 0.5).astype(int),
                                                      v.size - 1)])
              for name, values in commands.items()}
    replay.update({f"mu_{w}": mu for w, mu in scenario.maneuver.road_friction.items()})
    step = default_plant_step("etdrk4", [c.dt for c in scenario.make_controllers().values()])
    assert step == pytest.approx(2e-3)
    t_final = step * math.floor(reference.time[-1] / step)
    run = simulate(plant, None, replay, t_final, x0=reference.states[0], plant_dt=step,
                   integrator="etdrk4")
    rows = round(step / REFERENCE_STEP)
    gaps = {}
    for name in ("vx", *(f"wheel_speed_{w}" for w in WHEELS)):
        scale = 1.0 if name == "vx" else CAR.vehicle.wheel_radius
        gaps[name] = np.max(np.abs(run[name] - reference[name][::rows][:run.time.size])
                            ) * scale / reference["vx"][0]
        assert gaps[name] < BOUND, name
    check_quoted("exponential.abs_replay_gap",
                 max(v for n, v in gaps.items() if n.startswith("wheel")))
    closed = simulate(plant, scenario.make_controllers(), scenario.maneuver,
                      integrator="etdrk4", stop=[Standstill("speed")])
    distance = lambda r: r["x_position"][-1] - r["x_position"][0]  # noqa: E731
    assert distance(closed) == pytest.approx(distance(reference), rel=5e-3)


# ----------------------------------------------------------------- the inputs' resolution
def test_the_plant_step_resolves_the_inputs_whatever_the_integrator():
    """The sine with dwell's steer (kinks at the dwell) at 10 ms and 1 ms, open loop (and RK4
    at 1 ms against 0.1 ms, as the simulation page quotes it); and
    closed around the 100 Hz ESC, which reads the steer at the middle of each period's first
    plant step: RK4 and ETDRK4 give nearly the same run at 5 ms, both off the reference by a
    hundred times more (the integrator is not what the gap is)."""
    from controllers.yaw.esc import ESC
    from vdc.maneuvers.fmvss126 import sine_with_dwell_test
    from vdc.plants import HydraulicBrake, series

    test = sine_with_dwell_test(CAR.vehicle, 270.0, 80.0, None)
    reference = simulate(CAR, None, test, plant_dt=REFERENCE_STEP)

    def yaw_gap(run, against):
        return np.max(np.abs(run["yaw_rate"] - np.interp(run.time, against.time,
                                                         against["yaw_rate"]))
                      ) / np.max(np.abs(against["yaw_rate"]))

    for step, key in ((0.01, "exponential.dwell_gap_10ms"), (1e-3, "exponential.dwell_gap_1ms")):
        check_quoted(key, yaw_gap(simulate(CAR, None, test, plant_dt=step,
                                           integrator="etdrk4"), reference))
    rk4, rk4_fine = (simulate(CAR, None, test, plant_dt=step) for step in (1e-3, 1e-4))
    for signal, key in (("yaw_rate", "exponential.rk4_dwell_yaw_gap"),
                        ("lateral_acceleration", "exponential.rk4_dwell_ay_gap")):
        gap = np.max(np.abs(rk4[signal] - np.interp(rk4.time, rk4_fine.time,
                                                    rk4_fine[signal])))
        check_quoted(key, gap / np.max(np.abs(rk4_fine[signal])))
    braked = series(HydraulicBrake(), CAR)
    closed = {i: simulate(braked, {"esc": ESC(CAR.bicycle_parameters())}, test, plant_dt=5e-3,
                          integrator=i) for i in ("rk4", "etdrk4")}
    fine = simulate(braked, {"esc": ESC(CAR.bicycle_parameters())}, test,
                    plant_dt=REFERENCE_STEP)
    between, off = yaw_gap(closed["etdrk4"], closed["rk4"]), yaw_gap(closed["rk4"], fine)
    assert between < off / 100
    check_quoted("exponential.esc_integrators_gap", between)
    check_quoted("exponential.esc_step_gap", off)


# ----------------------------------------------------------------- the default step
@pytest.mark.parametrize(("periods", "t_final", "expected"), [
    ((), None, 0.01), ((1e-3,), None, 1e-3), ((0.01,), None, 0.01), ((0.02, 0.01), 3.0, 0.01),
    ((4e-3,), None, 2e-3), ((), 1.005, 5e-3), ((2e-3,), 0.5, 2e-3)])
def test_the_default_step_divides_the_controllers_and_the_run(periods, t_final, expected):
    assert default_plant_step("etdrk4", periods, t_final) == pytest.approx(expected)
    assert default_plant_step("rk4", periods, t_final) == 1e-3


def test_an_unknown_integrator_is_named_before_the_run():
    with pytest.raises(ConfigError, match=r"integrator.*'etd'.*etdrk4"):
        simulate(CAR, None, {}, 1.0, integrator="etd")


def test_a_scenario_file_that_names_the_exponential_step_runs_with_it(tmp_path):
    """``integrator = "etdrk4"`` without a plant step: the run takes the integrator's default
    (2 ms under the ABS's period), and stops where the RK4 run at 0.5 ms does (to 0.5 %)."""
    from vdc.scenarios import collect

    source = (Path(__file__).resolve().parents[1] / "examples" / "scenarios" / "abs_dry.toml")
    text = source.read_text(encoding="utf-8")
    assert "plant_step_s = 0.0005" in text
    path = tmp_path / "abs_dry_etdrk4.toml"
    path.write_text(text.replace("plant_step_s = 0.0005", 'integrator = "etdrk4"'),
                    encoding="utf-8")
    (exponential,) = collect([path])
    (original,) = collect([source])
    assert exponential.spec.integrator == "etdrk4" and exponential.spec.plant_step is None
    run, rk4 = exponential.run(), original.run()
    (result,) = run.runs.values()
    assert result.time[1] == pytest.approx(2e-3)
    distance = run.metrics["stopping_distance_m"].value
    assert distance == pytest.approx(rk4.metrics["stopping_distance_m"].value, rel=5e-3)
