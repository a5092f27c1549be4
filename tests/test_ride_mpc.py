"""The predictive active suspension: output weights with their cross term, a disturbance
previewed over the horizon, and the bump that a saturated LQR takes into the bump stop."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from quoted_numbers import check_quoted

from controllers.predictive.mpc import LinearMPC
from controllers.ride.h2_suspension import h2_suspension
from controllers.ride.road_preview import RoadPreview
from controllers.ride.suspension_mpc import suspension_mpc
from linear_models import discretize
from linear_models.road_noise import quarter_car_road_velocity
from vdc import simulate
from vdc.errors import ConfigError, ParameterError
from vdc.maneuvers.roads import RoadProfile, bump, wheel_road_inputs
from vdc.metrics.ride import rms
from vdc.params import QuarterCarParams
from vdc.plants import QuarterCar

PARAMS = QuarterCarParams()
DT = 0.005
WEIGHTS = {"body_acceleration": 1.0, "suspension_travel": 1e3, "tire_deflection": 1.5e4}
STATE = np.array([0.01, -0.004, 0.2, -0.5])  # travel, tyre deflection [m], velocities [m/s]


def _model():
    return discretize(quarter_car_road_velocity(PARAMS), DT)


@pytest.mark.parametrize("formulation", ["sparse", "condensed"])
def test_unconstrained_first_move_is_the_cross_term_dlqr(formulation):
    model = _model()
    mpc = LinearMPC(model, 15, output_weights=WEIGHTS, formulation=formulation,
                    unmeasured_disturbances=("road_velocity",))
    # by hand: z = C_z x + D_z u over the weighted outputs, W = diag(weights)
    labels = list(model.output_labels)
    rows = [labels.index(name) for name in WEIGHTS]
    c_z, d_z = np.asarray(model.C)[rows], np.asarray(model.D)[rows][:, [1]]
    w = np.diag(list(WEIGHTS.values()))
    q, n, r = c_z.T @ w @ c_z, c_z.T @ w @ d_z, d_z.T @ w @ d_z
    a, b = np.asarray(model.A), np.asarray(model.B)[:, [1]]
    s = scipy.linalg.solve_discrete_are(a, b, q, r, s=n)
    gain = np.linalg.solve(r + b.T @ s @ b, b.T @ s @ a + n.T)
    applied = mpc.solve(STATE, disturbance={"road_velocity": 0.0}).applied
    assert applied == pytest.approx(-gain @ STATE, rel=1e-5)


def test_previewed_disturbance_sparse_and_condensed_agree_and_predict_the_model():
    model = _model()
    preview = 0.3 * np.sin(np.arange(20) / 3.0)
    plans = {}
    for formulation in ("sparse", "condensed"):
        mpc = LinearMPC(model, 20, output_weights=WEIGHTS, formulation=formulation,
                        input_bounds={"actuator_force": (-800.0, 800.0)},
                        soft_state_bounds={"suspension_travel": (-0.012, 0.012)})
        solution = mpc.solve(STATE, disturbance={"road_velocity": preview})
        plans[formulation] = solution.inputs[:, 0]
        a, b = np.asarray(model.A), np.asarray(model.B)
        x = STATE.copy()
        for k in range(20):  # the predicted states are the model driven by plan and preview
            x = a @ x + b @ np.array([preview[k], solution.inputs[k, 0]])
            assert solution.states[k + 1] == pytest.approx(x, rel=1e-6, abs=1e-9)
    assert np.max(np.abs(plans["sparse"] - plans["condensed"])) < 0.1  # [N] of 800
    assert np.max(np.abs(plans["condensed"])) == pytest.approx(800.0)  # the bound is active


def test_road_preview_is_the_mean_slope_over_the_sample():
    ramp = RoadProfile(np.array([0.0, 10.0, 100.0]), np.array([0.0, 0.5, 0.5]))
    preview = RoadPreview(ramp, speed=10.0, sample_time=0.01, preview_time=0.2, lag=2.0)
    values = preview(np.array([0.5, 0.95, 1.25]))["road_velocity"]
    # rear wheel 2 m behind: at 0.5 s it is at 3 m on the 5 % ramp (0.5 m/s up), at 0.95 s it
    # crosses 7.5 → 7.6 m, and at 1.25 s it is on the flat
    assert values == pytest.approx([0.5, 0.5, 0.0], abs=1e-12)


@pytest.fixture(scope="module")
def bump_runs():
    """10 m/s over an 80 mm, 2 m cosine bump: the 2 kN LQR, MPC and preview MPC."""
    speed, horizon = 10.0, 30
    shape = bump(height=0.08, length=2.0, position=5.0)
    road = RoadProfile(np.concatenate([[0.0], shape.distance, [60.0]]),
                       np.concatenate([[0.0], shape.height, [0.0]]))
    inputs = wheel_road_inputs(road, speed, 0.0, corners=("",))
    plant = QuarterCar(params=PARAMS)
    controllers = {
        "lqr": h2_suspension(PARAMS).controller(dt=0.001, max_force=2000.0),
        "mpc": suspension_mpc(PARAMS, dt=DT, horizon=horizon, max_force=2000.0),
        "mpc_preview": suspension_mpc(PARAMS, dt=DT, horizon=horizon, max_force=2000.0,
                                      preview=RoadPreview(road, speed, DT, horizon * DT)),
    }
    return {name: simulate(plant, {"active": c}, inputs, 1.5) for name, c in
            controllers.items()}


def test_mpc_keeps_force_and_stroke_where_the_saturated_lqr_hits_the_bump_stop(bump_runs):
    clearance = QuarterCar().nonlinearity.bump_stop_clearance
    assert np.abs(bump_runs["lqr"]["suspension_travel"]).max() > clearance
    for name in ("mpc", "mpc_preview"):
        run = bump_runs[name]
        assert np.abs(run["actuator_force"]).max() <= 2000.0 + 1e-6
        assert np.abs(run["suspension_travel"]).max() < clearance


QUOTED_BUMP_TABLE = {
    "lqr": ("bump_table.h2_travel_mm", "bump_table.h2_force", "bump_table.h2_acceleration"),
    "mpc": ("bump_table.mpc_travel_mm", "bump_table.mpc_force", "bump_table.mpc_acceleration"),
    "mpc_preview": ("bump_table.preview_travel_mm", "bump_table.preview_force",
                    "bump_table.preview_acceleration"),
}
"""Run → the keys under which docs/active_suspension.md quotes its largest travel [mm], largest
actuator force [N] and RMS body acceleration [m/s²]."""


def test_the_bump_table_of_the_docs_quotes_these_runs(bump_runs):
    for name, (travel, force, acceleration) in QUOTED_BUMP_TABLE.items():
        run = bump_runs[name]
        check_quoted(travel, 1000.0 * np.abs(run["suspension_travel"]).max())
        check_quoted(force, np.abs(run["actuator_force"]).max())
        check_quoted(acceleration, rms(run["body_acceleration"]))


def test_preview_beats_the_mpc_without_it(bump_runs):
    with_preview = rms(bump_runs["mpc_preview"]["body_acceleration"])
    without = rms(bump_runs["mpc"]["body_acceleration"])
    assert with_preview < 0.7 * without


def test_bad_preview_and_disturbance_settings_are_named():
    short = RoadProfile(np.array([0.0, 1.0]), np.array([0.0, 0.0]))
    with pytest.raises(ParameterError, match="longer than the road"):
        RoadPreview(short, speed=20.0, sample_time=0.005, preview_time=0.15)
    road = RoadProfile(np.array([0.0, 100.0]), np.array([0.0, 0.0]))
    with pytest.raises(ParameterError, match="the preview covers 0.05 s, the horizon"):
        suspension_mpc(horizon=30, preview=RoadPreview(road, 10.0, DT, 0.05))
    with pytest.raises(ConfigError, match="Did you mean 'road_velocity'"):
        LinearMPC(_model(), 10, output_weights=WEIGHTS, unmeasured_disturbances=("road_vel",))
    mpc = LinearMPC(_model(), 10, output_weights=WEIGHTS,
                    disturbance_preview=lambda times: {"road_height": times})
    with pytest.raises(ConfigError, match="road_height"):
        mpc.step(0.0, {"suspension_travel": 0.0, "tire_deflection": 0.0, "body_velocity": 0.0,
                       "wheel_velocity": 0.0}, {})
    with pytest.raises(ConfigError, match="references are not combined"):
        LinearMPC(_model(), 10, output_weights=WEIGHTS).solve(
            STATE, state_reference={"body_velocity": 0.1}, disturbance={"road_velocity": 0.0})
