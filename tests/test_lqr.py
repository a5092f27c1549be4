"""LQR design: closed forms, Riccati residuals, robustness margins, schedules, run-time feedback."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from controllers.optimal.gain_schedule import GainSchedule, scheduled_lqr
from controllers.optimal.lqr import lqr
from controllers.optimal.state_feedback import StateFeedback
from controllers.yaw.yaw_moment import yaw_tracking_model
from linear_models import augment_with_reference, bicycle, discretize, reference_yaw_rate
from vdc.errors import ConfigError, ParameterError
from vdc.params import VehicleParams

EXACT = 1e-12
"""Relative agreement of a scalar Riccati solution with its closed form (rounding only)."""
RICCATI_RESIDUAL = 1e-9
"""Riccati residual relative to the size of its terms, for a well-conditioned solution."""
ROUND_OFF_PER_CONDITION = 1e-15
"""Residual allowed per unit of cond(S): a solution with cond(S) ≈ 1e8 (gains ≈ 1e4, seen
in 3 of 3000 random systems) is only that accurate; measured 5e-17 × cond(S) at worst."""
EXAMPLES = 60


def scalar(a: float, b: float, dt: float = 0.0) -> control.StateSpace:
    return control.ss([[a]], [[b]], [[1.0]], [[0.0]], dt)


@pytest.mark.parametrize(("q", "r"), [(1.0, 1.0), (3.0, 2.0), (1e4, 1e-3), (0.25, 9.0)])
def test_scalar_integrator_riccati_is_sqrt_qr(q, r):
    design = lqr(scalar(0.0, 1.0), [[q]], [[r]])
    assert design.riccati[0, 0] == pytest.approx(math.sqrt(q * r), rel=EXACT)
    assert design.gain[0, 0] == pytest.approx(math.sqrt(q / r), rel=EXACT)


@pytest.mark.parametrize(("a", "b"), [(-1.0, 2.0), (0.5, 1.0), (3.0, -0.2)])
def test_scalar_closed_form_continuous_and_discrete(a, b):
    q, r = 2.0, 0.5
    # 2 a S − b² S² / r + q = 0, positive root
    expected = (a * r + math.sqrt(a * a * r * r + b * b * q * r)) / (b * b)
    assert lqr(scalar(a, b), [[q]], [[r]]).riccati[0, 0] == pytest.approx(expected, rel=EXACT)
    # S = q + a² S r / (r + b² S)  →  b² S² + (r − a² r − q b²) S − q r = 0
    lin = r - a * a * r - q * b * b
    discrete = (-lin + math.sqrt(lin * lin + 4 * b * b * q * r)) / (2 * b * b)
    design = lqr(scalar(a, b, 0.1), [[q]], [[r]])
    assert design.riccati[0, 0] == pytest.approx(discrete, rel=EXACT)
    assert abs(a - b * design.gain[0, 0]) < 1


@st.composite
def systems(draw):
    n = draw(st.integers(1, 5))
    m = draw(st.integers(1, 3))
    seed = draw(st.integers(0, 2**31 - 1))
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(n, n))
    b = rng.normal(size=(n, m))
    factor = rng.normal(size=(n, n))
    q = factor.T @ factor + 1e-3 * np.eye(n)
    factor = rng.normal(size=(m, m))
    r = factor.T @ factor + 0.1 * np.eye(m)
    return a, b, q, r


@settings(max_examples=EXAMPLES, deadline=None)
@given(systems(), st.sampled_from([0.0, 0.05]))
def test_riccati_residual_on_random_systems(system, dt):
    a, b, q, r = system
    if dt:
        a = a * 0.5  # discrete: keep the spectrum of moderate size
    design = lqr(control.ss(a, b, np.eye(len(a)), 0, dt), q, r, inputs=None)
    bound = max(RICCATI_RESIDUAL, ROUND_OFF_PER_CONDITION * np.linalg.cond(design.riccati))
    assert design.riccati_residual() < bound
    radius = np.abs(design.closed_loop_poles) if dt else design.closed_loop_poles.real
    assert np.all(radius < 1) if dt else np.all(radius < 0)


@settings(max_examples=EXAMPLES, deadline=None)
@given(systems())
def test_single_input_lqr_margins(system):
    a, b, q, _ = system
    b = b[:, :1]
    design = lqr(control.ss(a, b, np.eye(len(a)), 0), q, [[1.0]])
    k = design.gain
    # gain margin ⊇ [1/2, ∞): A − g B K stable for every g ≥ 1/2
    for g in (0.5, 0.7, 1.0, 3.0, 30.0, 1e3):
        assert np.all(np.linalg.eigvals(a - g * b @ k).real < 0), g
    loop = control.ss(a, b, k, 0)
    # return difference |1 + L(jω)| ≥ 1 (Kalman), hence phase margin ≥ 60°
    omega = np.logspace(-3, 4, 800)
    response = loop(1j * omega)
    assert np.min(np.abs(1 + np.ravel(response))) >= 1 - 1e-9
    _, phase_margin, *_ = control.stability_margins(loop)
    # the angle between L and −1 at crossover; python-control wraps it into (−180°, 180°]
    # for an open-loop unstable A (e.g. −69.4° for a crossover at 110.6°)
    distance = abs((phase_margin + 180.0) % 360.0 - 180.0)
    assert not np.isfinite(phase_margin) or distance >= 60 - 1e-6


def test_named_weights_equal_matrix_weights():
    model = bicycle(VehicleParams(), 20.0)
    named = lqr(model, {"yaw_rate": 5.0, "vy": 2.0}, {"yaw_moment": 1e-6})
    matrix = lqr(model, np.diag([2.0, 5.0]), [[1e-6]])
    assert named.input_names == ("yaw_moment",)  # the steer is a disturbance
    np.testing.assert_allclose(named.gain, matrix.gain, rtol=1e-12)
    assert named.gain_for("yaw_moment")["yaw_rate"] == pytest.approx(matrix.gain[0, 1])


def _settled_yaw_rate_error(integral_weight: float) -> float:
    """Relative r − r_d after 20 s of constant steer, StateFeedback on the discrete plant."""
    vehicle, vx, dt = VehicleParams(), 25.0, 0.01
    reference = reference_yaw_rate(vehicle, vx)
    weights = {"vy": 1.0, "yaw_rate_error_integral": integral_weight}
    if integral_weight:
        design = lqr(yaw_tracking_model(vehicle, vx), weights, {"yaw_moment": 1e-8})
    else:
        weights.pop("yaw_rate_error_integral")
        design = lqr(augment_with_reference(bicycle(vehicle, vx), reference,
                                            integral_action=False),
                     {**weights, "yaw_rate": 1.0, "yaw_rate_reference": 1.0},
                     {"yaw_moment": 1e-8})
    plant = discretize(augment_with_reference(bicycle(vehicle, vx), reference,
                                              integral_action=False), dt)
    feedback = StateFeedback(design, dt)
    names = list(plant.state_labels)
    x, steer = np.zeros(len(names)), 0.02
    for _ in range(2000):
        moment = feedback.step(0.0, dict(zip(names, x, strict=True)), {})["yaw_moment"]
        x = np.asarray(plant.A) @ x + np.asarray(plant.B) @ np.array([steer, moment])
    target = x[names.index("yaw_rate_reference")]
    return abs(x[names.index("yaw_rate")] - target) / abs(target)


def test_integral_action_removes_the_steady_yaw_rate_error():
    assert _settled_yaw_rate_error(integral_weight=100.0) < 1e-6
    assert _settled_yaw_rate_error(integral_weight=0.0) > 1e-3  # proportional: an error stays


def test_gain_schedule_interpolates_and_holds_its_ends():
    vehicle = VehicleParams()
    schedule = scheduled_lqr(lambda v: bicycle(vehicle, v), [10.0, 20.0, 30.0],
                             {"yaw_rate": 1.0}, {"yaw_moment": 1e-6})
    gains = [d.gain for d in schedule.designs]
    np.testing.assert_allclose(schedule.gain(20.0), gains[1])
    np.testing.assert_allclose(schedule.gain(15.0), 0.5 * (gains[0] + gains[1]))
    np.testing.assert_allclose(schedule.gain(5.0), gains[0])
    np.testing.assert_allclose(schedule.gain(50.0), gains[2])
    with pytest.raises(ParameterError, match="strictly increasing"):
        GainSchedule(np.array([20.0, 10.0]), schedule.designs[:2])


def test_state_feedback_saturates_and_reads_by_name():
    design = lqr(bicycle(VehicleParams(), 20.0), {"yaw_rate": 1.0}, {"yaw_moment": 1e-9})
    feedback = StateFeedback(design, 0.01, limits={"yaw_moment": (-100.0, 100.0)})
    command = feedback.step(0.0, {"vy": 0.0, "yaw_rate": 1.0}, {})
    assert command == {"yaw_moment": -100.0}
    with pytest.raises(ConfigError, match="yaw_rate"):
        feedback.step(0.0, {"vy": 0.0, "yaw_rat": 1.0}, {})


# -- bad input: each a clear error before any solver runs ---------------------------------
MODEL = augment_with_reference(bicycle(VehicleParams(), 20.0),
                               reference_yaw_rate(VehicleParams(), 20.0))


@pytest.mark.parametrize(("q", "r", "message"), [
    (-np.eye(4), None, "Q must be positive semi-definite; it has the eigenvalue -1"),
    (np.diag([1.0, -2.0, 1.0, 1.0]), None, "mostly along 'yaw_rate'"),
    ([[1.0, 2.0], [2.0, 1.0]], None, r"Q .* must have shape \(4, 4\); got shape \(2, 2\)"),
    (None, np.eye(2), r"R \(for \('yaw_moment',\)\) must have shape \(1, 1\)"),
    (None, [[0.0]], "R must be positive definite"),
    (None, [[-1.0]], "R must be positive definite"),
    (np.triu(np.ones((4, 4))), None, r"Q must be symmetric; Q\[0,1\]"),
    ([[np.nan] * 4] * 4, None, "finite"),
    ({"yaw_rat": 1.0}, None, "Did you mean 'yaw_rate'"),
])
def test_bad_weights(q, r, message):
    with pytest.raises((ParameterError, ConfigError), match=message):
        lqr(MODEL, q, r)


def test_unstabilisable_pair_names_the_eigenvalue():
    model = control.ss([[1.0, 0.0], [0.0, -1.0]], [[0.0], [1.0]], np.eye(2), 0,
                       states=["drift", "decay"])
    with pytest.raises(ParameterError, match="not stabilisable: the mode at eigenvalue 1 "
                                             r"\(mostly 'drift'\)"):
        lqr(model)
    discrete = control.ss([[1.2]], [[0.0]], [[1.0]], [[0.0]], 0.1)
    with pytest.raises(ParameterError, match="eigenvalue 1.2"):
        lqr(discrete)


def test_undetectable_weight_names_the_mode():
    model = control.ss([[1.0, 0.0], [0.0, -1.0]], [[1.0], [1.0]], np.eye(2), 0,
                       states=["drift", "decay"])
    with pytest.raises(ParameterError, match="Q puts no weight on the mode at eigenvalue 1"):
        lqr(model, {"decay": 1.0})


def test_unknown_input_and_limits():
    with pytest.raises(ConfigError, match="Did you mean 'yaw_moment'"):
        lqr(MODEL, inputs=("yaw_momnet",))
    design = lqr(MODEL, {"yaw_rate_error_integral": 1.0, "vy": 1.0})
    with pytest.raises(ParameterError, match="lower 1.0 must not exceed upper -1.0"):
        StateFeedback(design, limits={"yaw_moment": (1.0, -1.0)})
    with pytest.raises(ConfigError, match="not a commanded input"):
        StateFeedback(design, limits={"steer_front": (-1.0, 1.0)})
    with pytest.raises(TypeError, match="LQRDesign or a GainSchedule"):
        StateFeedback(np.eye(2))
