"""Nonlinear MPC on the nonlinear bicycle: converged solutions, RTI against full SQP, fallback."""

from __future__ import annotations

import numpy as np
import pytest

from controllers.predictive.nmpc import NonlinearMPC
from linear_models import bicycle, path_error_bicycle
from vdc import simulate
from vdc.compiled import compiler
from vdc.errors import ConfigError, ParameterError
from vdc.maneuvers import Maneuver
from vdc.params import VehicleParams
from vdc.plants import NonlinearBicycle
from vdc.tires import LinearTire

DYNAMICS_TOLERANCE = 1e-6
"""Acceptance: a converged solution satisfies x_{k+1} = Φ(x_k, u_k) to this [state units]."""
RTI_LATERAL_TOLERANCE = 0.01
"""[m] RTI and fully converged SQP closed loops: lateral positions within 1 cm."""
RTI_STEER_TOLERANCE = 2e-3
"""[rad] ... and road-wheel steer angles within 0.11°."""
SPEED = 25.0
PLANT = NonlinearBicycle()
WEIGHTS = ({"y_position": 1.0, "yaw_angle": 10.0, "vy": 0.1, "yaw_rate": 1.0},
           {"steer_front": 1.0})
STEER_LIMIT = 0.06


def controller(solver: str, **options) -> NonlinearMPC:
    return NonlinearMPC(PLANT, 0.05, 20, ("steer_front",), *WEIGHTS,
                        input_bounds={"steer_front": (-STEER_LIMIT, STEER_LIMIT)},
                        solver=solver, **options)


def start() -> dict[str, float]:
    return dict(zip(PLANT.state_names, PLANT.initial_state(SPEED), strict=True))


def lane_change(times: np.ndarray) -> dict[str, np.ndarray]:
    """3.5 m to the left within 1.5 s, from t = 0.3 s (a smoothstep)."""
    s = np.clip((times - 0.3) / 1.5, 0.0, 1.0)
    return {"y_position": 3.5 * s * s * (3 - 2 * s)}


def linear_tyre_bicycle(vehicle: VehicleParams) -> NonlinearBicycle:
    """The nonlinear bicycle with linear tyres of the vehicle's axle stiffnesses (halved)."""
    return NonlinearBicycle(
        vehicle=vehicle, tire=LinearTire(cornering_stiffness=vehicle.cornering_stiffness_front / 2),
        tire_rear=LinearTire(cornering_stiffness=vehicle.cornering_stiffness_rear / 2))


def test_bicycle_plant_linearises_to_the_linear_bicycle():
    vehicle = VehicleParams()
    plant = linear_tyre_bicycle(vehicle)
    linear = plant.linearize({"vx": 20.0}, None)
    reference = bicycle(vehicle, 20.0)
    rows = [plant.state_names.index(n) for n in ("vy", "yaw_rate")]
    columns = [plant.input_names.index(n) for n in ("steer_front", "yaw_moment")]
    np.testing.assert_allclose(np.asarray(linear.A)[np.ix_(rows, rows)], reference.A,
                               atol=1e-9)
    np.testing.assert_allclose(np.asarray(linear.B)[np.ix_(rows, columns)], reference.B,
                               atol=1e-12)
    stiffness = plant.bicycle_parameters()
    assert stiffness.cornering_stiffness_front == pytest.approx(
        vehicle.cornering_stiffness_front)


@pytest.mark.parametrize(("solver", "qp_solver"), [("ipopt", "qrqp"), ("sqp", "qrqp"),
                                                    ("sqp", "osqp")])
def test_converged_solution_satisfies_the_dynamics(solver, qp_solver):
    mpc = controller(solver, qp_solver=qp_solver)
    solution = mpc.solve(start(), {"y_position": 3.5})
    assert solution.status == "Solve_Succeeded"
    assert solution.source == "nmpc"
    assert mpc.dynamics_residual(solution) < DYNAMICS_TOLERANCE
    assert np.max(np.abs(solution.inputs)) <= STEER_LIMIT + 1e-9
    assert np.max(np.abs(solution.inputs)) > 0.99 * STEER_LIMIT  # the bound is active


def test_ipopt_and_sqp_find_the_same_optimum():
    ipopt = controller("ipopt").solve(start(), {"y_position": 3.5})
    sqp = controller("sqp").solve(start(), {"y_position": 3.5})
    np.testing.assert_allclose(sqp.inputs, ipopt.inputs, atol=1e-6)
    np.testing.assert_allclose(sqp.states, ipopt.states, atol=1e-6)


def closed_loop(solver: str):
    mpc = controller(solver, reference_trajectory=lane_change)
    run = simulate(PLANT, {"nmpc": mpc}, Maneuver("lane_change", {}, 3.0, SPEED))
    return run, mpc


def test_real_time_iteration_tracks_the_converged_closed_loop():
    converged, full = closed_loop("sqp")
    rti, one_step = closed_loop("rti")
    assert {r.status for r in full.log} == {"Solve_Succeeded"}
    assert {r.source for r in one_step.log} == {"nmpc"}
    assert {r.iterations for r in one_step.log} == {1}
    lateral = np.max(np.abs(rti["y_position"] - converged["y_position"]))
    steer = np.max(np.abs(rti["steer_front"] - converged["steer_front"]))
    assert lateral < RTI_LATERAL_TOLERANCE
    assert steer < RTI_STEER_TOLERANCE
    # and the manoeuvre is demanding: the steer bound is reached, the car changes lane
    assert np.max(np.abs(converged["steer_front"])) > 0.99 * STEER_LIMIT
    assert converged["y_position"][-1] == pytest.approx(3.5, abs=0.05)


def test_soft_yaw_rate_bound_lowers_the_peak():
    free = controller("ipopt").solve(start(), {"y_position": 3.5})
    bounded = controller("ipopt", soft_state_bounds={"yaw_rate": (-0.15, 0.15)}).solve(
        start(), {"y_position": 3.5})
    column = PLANT.state_names.index("yaw_rate")
    assert np.max(np.abs(free.states[:, column])) > 0.2
    assert np.max(np.abs(bounded.states[:, column])) < 0.15 + 0.01


def test_failed_solve_falls_back_to_the_shifted_plan_then_holds():
    mpc = controller("sqp", max_iterations=3)
    easy = mpc.solve(start(), {"y_position": 0.0})  # already optimal: converges at once
    assert easy.source == "nmpc"
    hard = mpc.solve(start(), {"y_position": 3.5})
    assert hard.status == "Maximum_Iterations_Exceeded"
    assert hard.source == "shifted_plan"
    np.testing.assert_allclose(hard.applied, easy.inputs[1])
    cold = controller("sqp", max_iterations=2)
    failed = cold.solve(start(), {"y_position": 3.5})
    assert (failed.source, cold.log[-1].source) == ("hold", "hold")
    np.testing.assert_allclose(failed.applied, 0.0)


# -- bad input: clear errors before CasADi builds or runs anything ------------------------
@pytest.mark.parametrize(("options", "message"), [
    ({"solver": "ipopd"}, "Did you mean 'ipopt'"),
    ({"qp_solver": "qpoases"}, "qp_solver must be one of"),
    ({"input_bounds": {"steer_front": (0.1, -0.1)}}, "lower 0.1 must not exceed upper -0.1"),
    ({"horizon": 0}, "horizon must be a positive integer"),
    ({"input_weights": [[-1.0]]}, "R must be positive definite"),
])
def test_bad_settings(options, message):
    settings = {"input_bounds": {"steer_front": (-0.1, 0.1)}, **options}
    with pytest.raises((ConfigError, ParameterError), match=message):
        NonlinearMPC(PLANT, 0.05, inputs=("steer_front",), state_weights=WEIGHTS[0],
                     **{"input_weights": WEIGHTS[1], **settings})


def test_bad_names_and_references():
    with pytest.raises(ConfigError, match="Did you mean 'steer_front'"):
        NonlinearMPC(PLANT, 0.05, inputs=("steer_frnt",))
    with pytest.raises(TypeError, match="vdc Plant"):
        NonlinearMPC(object(), 0.05, inputs=("steer_front",))
    mpc = controller("ipopt")
    with pytest.raises(ParameterError, match="state_reference holds NaN"):
        mpc.solve(start(), {"y_position": np.nan})
    with pytest.raises(ConfigError, match="Did you mean 'mu'"):
        mpc.solve(start(), held={"muu": 0.5})
    with pytest.raises(ParameterError, match=r"\['mu'\] are not"):
        mpc.solve(start(), held={"mu": np.nan})
    assert mpc.log == []


def test_path_error_model_is_the_linearised_bicycle_along_a_straight_path():
    """Along the x axis, e_y = Y and e_ψ = ψ: the nonlinear plant's Jacobian is the model."""
    vehicle = VehicleParams()
    plant = linear_tyre_bicycle(vehicle)
    linear = plant.linearize({"vx": 20.0}, None)
    rows = [plant.state_names.index(n) for n in ("y_position", "yaw_angle", "vy", "yaw_rate")]
    steer = plant.input_names.index("steer_front")
    model = path_error_bicycle(vehicle, 20.0)
    np.testing.assert_allclose(model.A, np.asarray(linear.A)[np.ix_(rows, rows)], atol=1e-9)
    np.testing.assert_allclose(np.asarray(model.B)[:, 0], np.asarray(linear.B)[rows, steer],
                               atol=1e-12)
    # a path of constant curvature κ: ė_ψ = r − v_x κ
    assert np.asarray(model.B)[1, 1] == pytest.approx(-20.0)


def test_compiled_nlp_gives_the_virtual_machine_answer():
    """compile=True builds the NLP's C code (or falls back without a compiler): same optimum."""
    compiled = controller("sqp", compile=True)
    reference = controller("sqp").solve(start(), {"y_position": 3.5})
    solution = compiled.solve(start(), {"y_position": 3.5})
    assert compiled.compiled == (compiler() is not None)
    np.testing.assert_allclose(solution.inputs, reference.inputs, atol=1e-8)


def test_without_a_compiler_the_nlp_runs_on_the_virtual_machine(monkeypatch):
    import vdc.compiled

    monkeypatch.setattr(vdc.compiled, "compiler", lambda: None)
    mpc = controller("rti", compile=True)
    assert mpc.compiled is False
    assert mpc.solve(start(), {"y_position": 3.5}).source == "nmpc"
