"""Reference filters, plant augmentation for tracking, LQR tracking, ZOH discretisation."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
import scipy.linalg
from linear_checks import frequency_response

import linear_models as lm
from vdc import cornering
from vdc.conventions import GRAVITY
from vdc.errors import ConfigError, ParameterError
from vdc.params import VehicleParams, preset

SPEED = 25.0  # [m/s]
STEADY_ERROR = 1e-9  # relative to the reference: the integral state leaves no steady error


@pytest.fixture
def car() -> VehicleParams:
    return preset("midsize_sedan")


def test_reference_yaw_rate_is_the_lagged_steady_state_with_the_friction_bound(car):
    reference = lm.reference_yaw_rate(car, SPEED, tau=0.2, mu=0.8)
    gain = cornering.yaw_rate_gain(car, SPEED)
    dc = frequency_response(reference.model, "yaw_rate_reference", "steer_front",
                            np.array([0.0]))[0].real
    assert dc == pytest.approx(gain, rel=1e-12)
    assert np.linalg.eigvals(reference.model.A) == pytest.approx([-1 / 0.2])
    assert reference.bound == pytest.approx(0.85 * 0.8 * GRAVITY / SPEED)  # ESC's k = 0.85
    large_steer = 2 * reference.bound / gain
    assert reference.steady_state(large_steer) == pytest.approx(reference.bound)
    assert reference.steady_state(-large_steer) == pytest.approx(-reference.bound)
    assert reference.steady_state(0.01) == pytest.approx(0.01 * gain)
    assert lm.reference_yaw_rate(car, SPEED).bound == math.inf


def test_reference_side_slip_gain_and_bound(car):
    reference = lm.reference_side_slip(car, SPEED, mu=1.0)
    assert reference.gain == pytest.approx(cornering.side_slip_gain(car, SPEED), rel=1e-12)
    assert reference.bound == pytest.approx(math.atan(0.02 * GRAVITY))
    assert reference.output_name == "side_slip_reference"


def _augmented(car, integral_action=True):
    plant = lm.bicycle(car, SPEED)
    reference = lm.reference_yaw_rate(car, SPEED, tau=0.15)
    return lm.augment_with_reference(plant, reference, integral_action=integral_action)


def test_augmented_model_names_and_error_definition(car):
    model = _augmented(car)
    assert model.state_labels == ["vy", "yaw_rate", "yaw_rate_reference",
                                  "yaw_rate_error_integral"]
    assert model.input_labels == ["steer_front", "yaw_moment"]
    assert model.output_labels[-2:] == ["yaw_rate_reference", "yaw_rate_error"]
    rng = np.random.default_rng(3)
    x, u = rng.normal(size=4), rng.normal(size=2)
    y = dict(zip(model.output_labels, model.C @ x + model.D @ u, strict=True))
    assert y["yaw_rate_error"] == pytest.approx(y["yaw_rate"] - y["yaw_rate_reference"])
    integral_row = model.state_labels.index("yaw_rate_error_integral")
    assert (model.A @ x + model.B @ u)[integral_row] == pytest.approx(y["yaw_rate_error"])


def _lqr_closed_loop(model):
    control_column = model.input_labels.index("yaw_moment")
    weights = {"yaw_rate_error_integral": 1e5, "vy": 1.0, "yaw_rate": 10.0,
               "yaw_rate_reference": 0.0}
    q = np.diag([weights.get(name, 0.0) for name in model.state_labels])
    b = model.B[:, [control_column]]
    gain, _, _ = control.lqr(model.A, b, q, np.array([[1e-6]]))
    return model.A - b @ gain, model.B[:, [model.input_labels.index("steer_front")]]


def test_lqr_on_the_augmented_model_tracks_the_reference_with_zero_steady_error(car):
    model = _augmented(car)
    a_closed, b_steer = _lqr_closed_loop(model)
    assert np.max(np.linalg.eigvals(a_closed).real) < 0
    steer = 0.02  # [rad] constant driver input
    steady_state = np.linalg.solve(a_closed, -b_steer[:, 0] * steer)
    outputs = dict(zip(model.output_labels, model.C @ steady_state
                       + model.D[:, model.input_labels.index("steer_front")] * steer,
                       strict=True))
    assert abs(outputs["yaw_rate_error"]) < STEADY_ERROR * abs(outputs["yaw_rate_reference"])
    # Simulated, the error dies out: below 0.1 % of the reference after 2 s.
    closed = control.ss(a_closed, b_steer, model.C, model.D[:, [0]])
    time = np.linspace(0.0, 5.0, 2001)
    response = control.step_response(closed, T=time)
    error = np.ravel(response.outputs[model.output_labels.index("yaw_rate_error")]) * steer
    settled = time >= 2.0
    assert np.max(np.abs(error[settled])) < 1e-3 * abs(outputs["yaw_rate_reference"])


def test_without_integral_action_proportional_lqr_leaves_a_steady_error(car):
    model = _augmented(car, integral_action=False)
    control_column = model.input_labels.index("yaw_moment")
    b = model.B[:, [control_column]]
    q = np.diag([1.0, 10.0, 0.0])
    gain, _, _ = control.lqr(model.A, b, q, np.array([[1e-6]]))
    a_closed = model.A - b @ gain
    steady_state = np.linalg.solve(a_closed, -model.B[:, 0] * 0.02)
    error_row = model.output_labels.index("yaw_rate_error")
    error = model.C[error_row] @ steady_state + model.D[error_row, 0] * 0.02
    assert abs(error) > 1e-3 * cornering.yaw_rate_gain(car, SPEED) * 0.02


def test_two_references_at_once(car):
    plant = lm.yaw_roll(car, SPEED)
    model = lm.augment_with_reference(plant, [lm.reference_yaw_rate(car, SPEED),
                                              lm.reference_side_slip(car, SPEED)])
    assert model.output_labels[-2:] == ["yaw_rate_error", "side_slip_error"]
    assert model.nstates == plant.nstates + 4


def test_augment_rejects_bad_pairings(car):
    reference = lm.reference_yaw_rate(car, SPEED)
    roll = lm.roll_1d(car)  # no steer input, no yaw rate output
    with pytest.raises(ConfigError, match="reference input 'steer_front'"):
        lm.augment_with_reference(roll, reference)
    renamed = lm.bicycle(car, SPEED)
    renamed = control.ss(renamed.A, renamed.B, renamed.C[:1], renamed.D[:1],
                         inputs=renamed.input_labels, outputs=["yawrate"])
    with pytest.raises(ConfigError, match="Did you mean 'yawrate'"):
        lm.augment_with_reference(renamed, reference)
    with pytest.raises(ConfigError, match="continuous"):
        lm.augment_with_reference(lm.discretize(lm.bicycle(car, SPEED), 0.01), reference)
    with pytest.raises(ConfigError, match="tracked once"):
        lm.augment_with_reference(lm.bicycle(car, SPEED), [reference, reference])
    with pytest.raises(TypeError, match="ReferenceModel"):
        lm.augment_with_reference(lm.bicycle(car, SPEED), reference.model)


@pytest.mark.parametrize(
    "call, argument",
    [
        (lambda car: lm.reference_yaw_rate(car, 0.0), "vx"),
        (lambda car: lm.reference_yaw_rate(car, SPEED, tau=0.0), "tau"),
        (lambda car: lm.reference_yaw_rate(car, SPEED, mu=-0.5), "mu"),
        (lambda car: lm.reference_side_slip(car, -3.0), "vx"),
        (lambda car: lm.discretize(lm.bicycle(car, SPEED), 0.0), "dt"),
    ],
)
def test_bad_arguments_name_the_argument(car, call, argument):
    with pytest.raises(ParameterError, match=argument):
        call(car)


def test_discretize_is_the_zero_order_hold_and_keeps_names(car):
    continuous = lm.yaw_roll(car, SPEED)
    dt = 0.01
    discrete = lm.discretize(continuous, dt)
    n, m = continuous.nstates, continuous.ninputs
    block = np.zeros((n + m, n + m))
    block[:n, :n], block[:n, n:] = continuous.A, continuous.B
    exponential = scipy.linalg.expm(block * dt)  # Van Loan: [[A_d, B_d], [0, I]]
    np.testing.assert_allclose(discrete.A, exponential[:n, :n], rtol=1e-10, atol=1e-14)
    np.testing.assert_allclose(discrete.B, exponential[:n, n:], rtol=1e-10, atol=1e-14)
    assert discrete.dt == dt and discrete.name == continuous.name
    for attribute in ("state_labels", "input_labels", "output_labels"):
        assert getattr(discrete, attribute) == getattr(continuous, attribute)
    with pytest.raises(ConfigError, match="continuous"):
        lm.discretize(discrete, dt)
    with pytest.raises(TypeError, match="StateSpace"):
        lm.discretize(continuous.A, dt)


def test_a_reference_filter_keeps_its_bound_on_the_plant_numeric_and_fused(car):
    """The README's pair: ``LinearFilter(reference_yaw_rate(mu=0.3))`` published 0.46 rad/s
    against its own bound of 0.13 before; now it stays within k μ g / v_x, k = 0.85 (ESC's)."""
    from controllers import LinearFilter
    from vdc import simulate
    from vdc.plants import PlanarVehicle

    reference = lm.reference_yaw_rate(car, SPEED, mu=0.3)
    assert reference.bound == pytest.approx(0.85 * 0.3 * GRAVITY / SPEED)
    for fused in (False, True):
        run = simulate(PlanarVehicle(vehicle=car), {"reference": LinearFilter(reference)},
                       {"steer_front": 0.05}, t_final=2.0, x0={"vx": SPEED}, fused=fused)
        published = run["yaw_rate_reference"]
        assert np.max(np.abs(published)) == pytest.approx(reference.bound, rel=1e-12)
    with pytest.raises(ParameterError, match="bound_factor must be in"):
        lm.reference_yaw_rate(car, SPEED, mu=0.3, bound_factor=1.2)
