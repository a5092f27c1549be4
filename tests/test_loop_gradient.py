"""The gradient of a closed-loop metric by automatic differentiation through the fused loop:
an LQR yaw controller's gains against the integrated squared yaw-rate error of a step steer."""

from __future__ import annotations

import numpy as np
import pytest

import linear_models as lm
from controllers.optimal.gain_schedule import scheduled_lqr
from controllers.optimal.lqr import lqr
from controllers.optimal.state_feedback import StateFeedback
from controllers.predictive.mpc import LinearMPC
from vdc import simulate
from vdc.errors import ConfigError
from vdc.maneuvers import maneuver
from vdc.plants import PlanarVehicle
from vdc.simulation.gradient import loop_gradient

PLANT = PlanarVehicle()
SPEED = 80 / 3.6
REFERENCE = 0.15  # [rad/s]
DURATION = 3.0


def _design():
    model = lm.bicycle(PLANT.bicycle_parameters(), SPEED, form="side_slip")
    return lqr(model, {"yaw_rate": 1.0, "side_slip": 1.0}, {"yaw_moment": 1e-7})


@pytest.fixture(scope="module")
def gradient():
    feedback = StateFeedback(_design(), dt=0.01, gains_given=True)
    test = maneuver("step_steer", amplitude_deg=20.0, vehicle=PLANT.vehicle)
    return loop_gradient(PLANT, {"lqr": feedback}, test, feedback.gain_names(),
                         signal="yaw_rate", reference=REFERENCE, t_final=DURATION), test


def test_the_metric_is_the_fused_runs(gradient):
    result, test = gradient
    run = simulate(PLANT, {"lqr": StateFeedback(_design(), dt=0.01)}, test, t_final=DURATION)
    assert run.substeps is None or run.substeps.max() == 1  # no guard substeps on this run
    steps = run["yaw_rate"][:-1]  # J = Σ_k<N e_k² Δt over the steps; the last row is t_final
    measured = float(np.sum((steps - REFERENCE) ** 2) * 1e-3)
    assert result.value == pytest.approx(measured, rel=1e-9)


@pytest.mark.parametrize("name", ["gain[yaw_moment,yaw_rate]", "gain[yaw_moment,side_slip]"])
def test_gradient_agrees_with_central_differences(gradient, name):
    result, _ = gradient
    value = result.parameters[name]
    step = 1e-4 * abs(value)
    above, _ = result.at({name: value + step})
    below, _ = result.at({name: value - step})
    assert result.gradient[name] == pytest.approx((above - below) / (2 * step), rel=1e-6)


def test_gradient_refinement_lowers_the_error_and_the_plant_agrees(gradient):
    """A yaw damper (error: the yaw rate itself) refined by L-BFGS-B on the exact gradient."""
    _, test = gradient
    feedback = StateFeedback(_design(), dt=0.01, gains_given=True)
    result = loop_gradient(PLANT, {"lqr": feedback}, test, feedback.gain_names(),
                           signal="yaw_rate", reference=0.0, t_final=DURATION)
    best, value = result.minimize(iterations=20)
    assert value < 0.9 * result.value
    design = _design()
    design = type(design)(**{**design.__dict__, "gain": np.array(
        [[best[f"gain[yaw_moment,{state}]"] for state in design.state_names]])})
    run = simulate(PLANT, {"lqr": StateFeedback(design, dt=0.01)}, test, t_final=DURATION)
    assert float(np.sum(run["yaw_rate"][:-1] ** 2) * 1e-3) == pytest.approx(value, rel=1e-9)


def test_gains_given_leaves_the_run_unchanged_when_nothing_sets_them():
    test = maneuver("step_steer", amplitude_deg=20.0, vehicle=PLANT.vehicle)
    plain = simulate(PLANT, {"lqr": StateFeedback(_design(), dt=0.01)}, test, t_final=1.0)
    given = simulate(PLANT, {"lqr": StateFeedback(_design(), dt=0.01, gains_given=True)},
                     test, t_final=1.0)
    numeric = simulate(PLANT, {"lqr": StateFeedback(_design(), dt=0.01, gains_given=True)},
                       test, t_final=1.0, fused=False)
    for run in (given, numeric):
        assert np.max(np.abs(run["yaw_moment"] - plain["yaw_moment"])) <= 1e-9 * (
            1 + np.max(np.abs(plain["yaw_moment"])))


def test_bad_gradient_input_is_named():
    feedback = StateFeedback(_design(), dt=0.01, gains_given=True)
    test = maneuver("step_steer", amplitude_deg=20.0, vehicle=PLANT.vehicle)
    with pytest.raises(ConfigError, match=r"Did you mean 'gain\[yaw_moment,yaw_rate\]'"):
        loop_gradient(PLANT, {"lqr": feedback}, test, {"gain[yaw_moment,yawrate]": 1.0},
                      signal="yaw_rate", t_final=0.1)
    with pytest.raises(ConfigError, match="Did you mean 'yaw_rate'"):
        loop_gradient(PLANT, {"lqr": feedback}, test, feedback.gain_names(),
                      signal="yawrate", t_final=0.1)
    with pytest.raises(TypeError, match="test must be a Maneuver"):
        loop_gradient(PLANT, {"lqr": feedback}, {"steer_front": 0.05}, feedback.gain_names(),
                      signal="yaw_rate", t_final=0.1)
    mpc = LinearMPC(lm.discretize(lm.bicycle(PLANT.bicycle_parameters(), SPEED), 0.01), 5,
                    inputs=("yaw_moment",))
    with pytest.raises(ConfigError, match="has no symbolic_law"):
        loop_gradient(PLANT, {"mpc": mpc}, test, {"x": 1.0}, signal="yaw_rate", t_final=0.1)
    schedule = scheduled_lqr(lambda v: lm.bicycle(PLANT.bicycle_parameters(), v,
                                                  form="side_slip"), (15.0, 25.0),
                             {"yaw_rate": 1.0}, {"yaw_moment": 1e-7})
    with pytest.raises(ConfigError, match="gains_given needs one LQRDesign"):
        StateFeedback(schedule, gains_given=True)
