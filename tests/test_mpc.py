"""Linear MPC on OSQP: equals DLQR when unconstrained, respects bounds, falls back on failure."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from controllers.predictive.mpc import SOLVER_TOLERANCES, LinearMPC
from linear_models import bicycle, discretize
from linear_models.signals import named_state_space
from vdc.errors import ConfigError, ParameterError
from vdc.params import VehicleParams

DLQR_AGREEMENT = 1e-6
"""Acceptance: first move of the unconstrained MPC with DARE terminal cost equals DLQR."""
BOUND_SLACK = 10 * max(SOLVER_TOLERANCES.values())
"""A bounded input may exceed its bound by the solver's tolerance, relative to the bound."""
DT = 0.01
BICYCLE = discretize(bicycle(VehicleParams(), 20.0), DT)
WEIGHTS = ({"vy": 1.0, "yaw_rate": 10.0}, {"yaw_moment": 1e-7})


def double_integrator(dt: float = 0.1):
    a = [[1.0, dt], [0.0, 1.0]]
    b = [[0.5 * dt * dt, 0.0], [dt, 1.0]]  # second input: a measured disturbance
    return named_state_space(a, b, np.eye(2), np.zeros((2, 2)), states=("position", "speed"),
                             inputs=("force", "gust"), outputs=("position", "speed"),
                             name="double_integrator", controls=("force",), dt=dt)


FORMULATIONS = ("sparse", "condensed")


@pytest.mark.parametrize("formulation", FORMULATIONS)
@settings(max_examples=30, deadline=None)
@given(st.floats(-1, 1), st.floats(-0.5, 0.5), st.sampled_from([5, 20, 40]))
def test_unconstrained_first_move_equals_dlqr(formulation, vy, yaw_rate, horizon):
    mpc = LinearMPC(BICYCLE, horizon, *WEIGHTS, formulation=formulation)
    state = np.array([vy, yaw_rate])
    solution = mpc.solve(state, disturbance={"steer_front": 0.0})
    expected = -mpc.lqr.gain @ state
    assert solution.status == "solved"
    assert solution.source == "mpc"
    np.testing.assert_allclose(solution.applied, expected, rtol=DLQR_AGREEMENT,
                               atol=DLQR_AGREEMENT)


@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_predicted_states_satisfy_the_model_with_a_disturbance(formulation):
    model = double_integrator()
    mpc = LinearMPC(model, 15, {"position": 1.0, "speed": 0.1}, {"force": 0.01},
                    inputs=("force",), formulation=formulation)
    assert mpc.disturbance_names == ("gust",)
    solution = mpc.solve({"position": 1.0, "speed": 0.0}, disturbance={"gust": 0.3})
    a, b = np.asarray(model.A), np.asarray(model.B)
    predicted = solution.states[:-1] @ a.T + solution.inputs @ b[:, :1].T + 0.3 * b[:, 1]
    np.testing.assert_allclose(solution.states[1:], predicted, atol=1e-6)


@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_reference_trajectory_is_tracked(formulation):
    model = double_integrator()
    mpc = LinearMPC(model, 30, {"position": 10.0, "speed": 1.0}, {"force": 0.1},
                    inputs=("force",), input_bounds={"force": (-2.0, 2.0)},
                    formulation=formulation)
    x = np.zeros(2)
    a, b = np.asarray(model.A), np.asarray(model.B)[:, 0]
    for _ in range(150):
        force = mpc.step(0.0, {"position": x[0], "speed": x[1]},
                         {"position_reference": 1.0, "gust": 0.0})["force"]
        x = a @ x + b * force
    assert x[0] == pytest.approx(1.0, abs=1e-4)
    assert all(record.status == "solved" for record in mpc.log)


@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_closed_loop_respects_input_and_rate_bounds(formulation):
    bound, rate = 250.0, 60.0
    mpc = LinearMPC(BICYCLE, 20, *WEIGHTS, input_bounds={"yaw_moment": (-bound, bound)},
                    rate_bounds={"yaw_moment": (-rate, rate)}, formulation=formulation)
    a, b = np.asarray(BICYCLE.A), np.asarray(BICYCLE.B)
    x, previous, applied = np.array([0.8, -0.4]), 0.0, []
    for k in range(100):
        steer = 0.03 * np.sin(0.2 * k)
        moment = mpc.step(k * DT, {"vy": x[0], "yaw_rate": x[1]},
                          {"steer_front": steer})["yaw_moment"]
        assert abs(moment - previous) <= rate * (1 + BOUND_SLACK)
        previous = moment
        applied.append(moment)
        x = a @ x + b @ np.array([steer, moment])
    applied = np.array(applied)
    assert np.max(np.abs(applied)) <= bound * (1 + BOUND_SLACK)
    assert np.max(np.abs(applied)) > 0.99 * bound  # the bound was active
    assert {record.status for record in mpc.log} == {"solved"}


@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_soft_state_bound_lowers_the_peak(formulation):
    state = {"vy": 0.5, "yaw_rate": -0.4}
    free = LinearMPC(BICYCLE, 20, *WEIGHTS, formulation=formulation).solve(
        state, disturbance={"steer_front": 0.0})
    soft = LinearMPC(BICYCLE, 20, *WEIGHTS, soft_state_bounds={"yaw_rate": (-0.1, 0.1)},
                     formulation=formulation)
    bounded = soft.solve(state, disturbance={"steer_front": 0.0})
    assert bounded.status == "solved"
    late = slice(5, None)
    assert np.max(np.abs(bounded.states[late, 1])) < np.max(np.abs(free.states[late, 1]))
    assert np.max(np.abs(bounded.states[late, 1])) < 0.1 + 0.01


@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_infeasible_problem_falls_back_and_records_the_status(formulation):
    bound, rate = 500.0, 100.0
    mpc = LinearMPC(BICYCLE, 20, *WEIGHTS, input_bounds={"yaw_moment": (-bound, bound)},
                    rate_bounds={"yaw_moment": (-rate, rate)}, formulation=formulation)
    state = {"vy": 0.5, "yaw_rate": -0.2}
    # u_{-1} = 5000 with |Δu| ≤ 100 and |u| ≤ 500: no feasible first move
    mpc.reset(previous_input={"yaw_moment": 5000.0})
    solution = mpc.solve(state, disturbance={"steer_front": 0.0})
    assert solution.status == "primal infeasible"
    assert solution.source == "lqr"
    expected = np.clip(-mpc.lqr.gain @ np.array([0.5, -0.2]), -bound, bound)
    np.testing.assert_allclose(solution.applied, expected)
    assert mpc.log[-1].status == "primal infeasible"
    assert mpc.log[-1].source == "lqr"


@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_fallback_uses_the_shifted_plan_while_it_lasts(formulation):
    mpc = LinearMPC(BICYCLE, 3, *WEIGHTS, input_bounds={"yaw_moment": (-500.0, 500.0)},
                    rate_bounds={"yaw_moment": (-100.0, 100.0)}, formulation=formulation)
    state = {"vy": 0.5, "yaw_rate": -0.2}
    plan = mpc.solve(state, disturbance={"steer_front": 0.0}).inputs
    sources = []
    for _ in range(3):
        solution = mpc.solve(state, disturbance={"steer_front": 0.0},
                             previous_input={"yaw_moment": 5000.0})
        sources.append(solution.source)
        if solution.source == "shifted_plan":
            assert solution.applied[0] == pytest.approx(plan[len(sources), 0])
    assert sources == ["shifted_plan", "shifted_plan", "lqr"]
    assert [r.source for r in mpc.log] == ["mpc", *sources]


# -- bad input: clear errors before OSQP runs -------------------------------------------
@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_nan_in_a_reference_is_rejected(formulation):
    mpc = LinearMPC(BICYCLE, 10, *WEIGHTS, formulation=formulation)
    with pytest.raises(ParameterError, match="state_reference holds NaN"):
        mpc.solve([0.0, 0.0], state_reference={"yaw_rate": np.nan},
                  disturbance={"steer_front": 0.0})
    with pytest.raises(ParameterError, match="state holds NaN"):
        mpc.solve([np.nan, 0.0], disturbance={"steer_front": 0.0})
    assert mpc.log == []  # the solver never ran


@pytest.mark.parametrize(("keyword", "value", "message"), [
    ("input_bounds", {"yaw_moment": (1.0, -1.0)}, "lower 1.0 must not exceed upper -1.0"),
    ("rate_bounds", {"yaw_moment": (2.0, 1.0)}, "lower 2.0 must not exceed upper 1.0"),
    ("soft_state_bounds", {"yaw_rate": (0.2, -0.2)}, "must not exceed"),
    ("input_bounds", {"yaw_momnt": (-1.0, 1.0)}, "Did you mean 'yaw_moment'"),
    ("input_bounds", {"yaw_moment": 3.0}, r"\(lower, upper\) pair"),
    ("horizon", 0, "horizon must be a positive integer"),
    ("input_weights", np.eye(2), r"R .* must have shape \(1, 1\)"),
    ("state_weights", -np.eye(2), "positive semi-definite"),
    ("terminal_weight", "lyapunov", "terminal_weight must be 'dare'"),
    ("formulation", "dense", "formulation must be one of"),
])
def test_bad_settings(keyword, value, message):
    settings_ = {"state_weights": WEIGHTS[0], "input_weights": WEIGHTS[1], keyword: value}
    with pytest.raises((ParameterError, ConfigError), match=message):
        LinearMPC(BICYCLE, **settings_)


@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_continuous_model_and_bad_shapes(formulation):
    with pytest.raises(ConfigError, match="discretize"):
        LinearMPC(bicycle(VehicleParams(), 20.0))
    mpc = LinearMPC(BICYCLE, 10, *WEIGHTS, formulation=formulation)
    with pytest.raises(ParameterError, match=r"state must hold 2 values"):
        mpc.solve([0.0, 0.0, 0.0], disturbance={"steer_front": 0.0})
    with pytest.raises(ParameterError, match="must be a scalar or hold 11 values"):
        mpc.solve([0.0, 0.0], state_reference={"yaw_rate": [0.0, 1.0]},
                  disturbance={"steer_front": 0.0})
    with pytest.raises(ConfigError, match="signal 'steer_front' is not available"):
        mpc.step(0.0, {"vy": 0.0, "yaw_rate": 0.0}, {})


@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_previewed_reference_trajectory_moves_before_the_step(formulation):
    """With preview the MPC starts moving before a reference step; without, only at it."""
    model = double_integrator()
    step_time = 1.0

    def reference(times):
        return {"position": np.where(times >= step_time, 1.0, 0.0)}

    previewed = LinearMPC(model, 20, {"position": 10.0, "speed": 1.0}, {"force": 0.1},
                          inputs=("force",), reference_trajectory=reference,
                          formulation=formulation)
    y = {"position": 0.0, "speed": 0.0, "gust": 0.0}
    early = previewed.step(step_time - 0.5, y, {})["force"]
    assert early > 1e-3  # it sees the step 0.5 s ahead
    blind = LinearMPC(model, 20, {"position": 10.0, "speed": 1.0}, {"force": 0.1},
                      inputs=("force",), formulation=formulation)
    assert blind.step(step_time - 0.5, y, {"position_reference": 0.0})["force"] == \
        pytest.approx(0.0, abs=1e-9)
    wrong = LinearMPC(model, 20, inputs=("force",), formulation=formulation,
                      reference_trajectory=lambda times: {"postion": times})
    with pytest.raises(ConfigError, match="postion"):
        wrong.step(0.0, y, {})


@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_forgotten_plan_is_not_a_fallback(formulation):
    mpc = LinearMPC(BICYCLE, 10, *WEIGHTS, input_bounds={"yaw_moment": (-500.0, 500.0)},
                    rate_bounds={"yaw_moment": (-100.0, 100.0)}, formulation=formulation)
    state = {"vy": 0.5, "yaw_rate": -0.2}
    mpc.solve(state, disturbance={"steer_front": 0.0})
    mpc.forget_plan()
    failed = mpc.solve(state, disturbance={"steer_front": 0.0},
                       previous_input={"yaw_moment": 5000.0})
    assert (failed.status, failed.source) == ("primal infeasible", "lqr")
    assert len(mpc.log) == 2  # the log stays


@pytest.mark.parametrize("formulation", FORMULATIONS)
def test_the_fallback_respects_the_rate_bounds_like_a_solved_move(formulation):
    rate = 1.0
    mpc = LinearMPC(BICYCLE, 10, *WEIGHTS, input_bounds={"yaw_moment": (-500.0, 500.0)},
                    rate_bounds={"yaw_moment": (-rate, rate)}, formulation=formulation,
                    soft_state_bounds={"yaw_rate": (-1.0, 1.0)})
    state = {"vy": 0.5, "yaw_rate": -0.2}
    mpc.forget_plan()
    mpc._solver.solve = lambda: type("Failed", (), {   # an OSQP that reports failure
        "status": "maximum iterations reached", "x": None, "iterations": 4000})()
    solution = mpc.solve(state, disturbance={"steer_front": 0.0},
                         previous_input={"yaw_moment": 0.0})
    assert solution.source == "lqr"
    unconstrained = float(-(mpc.lqr.gain @ np.array([0.5, -0.2]))[0])
    assert abs(unconstrained) > 10 * rate  # the rate bound is what limits this move
    assert abs(solution.applied[0]) <= rate + 1e-12
    assert solution.applied[0] == pytest.approx(np.sign(unconstrained) * rate)
