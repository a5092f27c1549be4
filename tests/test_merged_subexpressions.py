"""Repeated subexpressions computed once: the same results bit for bit, shorter code."""

import casadi as ca
import numpy as np

from vdc.compiled import merged
from vdc.plants import PlanarVehicle


def _repeated() -> ca.Function:
    x, u = ca.SX.sym("x", 2), ca.SX.sym("u")
    once = ca.sin(u) * x[0]
    again = ca.sin(u) * x[0]  # built twice: two nodes that compute the same
    return ca.Function("f", [x, u], [once + x[1], again * x[1]], ["x", "u"], ["a", "b"])


def test_a_repeated_subexpression_is_computed_once_with_the_same_results():
    function = _repeated()
    rebuilt = merged(function)
    assert rebuilt.n_instructions() < function.n_instructions()
    assert rebuilt.name() == "f"
    assert rebuilt.name_in() == ["x", "u"] and rebuilt.name_out() == ["a", "b"]
    rng = np.random.default_rng(3)
    for _ in range(20):
        x, u = rng.normal(size=2), rng.normal()
        for before, after in zip(function(x, u), rebuilt(x, u), strict=True):
            assert np.array_equal(np.array(before), np.array(after))


def test_the_planar_cars_rk4_step_is_shorter_and_equal_bit_for_bit():
    plant = PlanarVehicle()
    step = plant.step_function(1e-3, "rk4")
    x, u, x_dot, y = plant._symbols
    plain = ca.Function("plain", [x, u], [plant._rk4(x, u, x_dot, 1e-3), y])  # as built
    assert step.n_instructions() < 0.95 * plain.n_instructions()
    rng = np.random.default_rng(5)
    x0 = plant.initial_state(25.0)
    u0 = np.array([plant.default_input()[name] for name in plant.input_names])
    for _ in range(10):
        xs = x0 + 0.1 * rng.normal(size=x0.size) * (1 + np.abs(x0))
        for before, after in zip(plain(xs, u0), step(xs, u0), strict=True):
            assert np.array_equal(np.array(before), np.array(after))


def test_a_function_that_is_not_one_sx_graph_comes_back_as_it_is():
    x = ca.MX.sym("x")
    function = ca.Function("g", [x], [ca.sin(x) + ca.sin(x)])
    assert merged(function) is function
