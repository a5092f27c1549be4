"""A tyre's forces on symbols through the cached function equal the direct build."""

from __future__ import annotations

import casadi as ca
import numpy as np
import pytest

from vdc.tires import CorneringScaled, MagicFormula, load_tir
from vdc.tires.base import TireForces, mounted
from vdc.tires.expression_cache import symbolic_forces

POINTS = [(0.05, 0.02, 4000.0, 0.9, 20.0), (-0.3, -0.1, 6500.0, 0.35, 3.0),
          (0.0, 0.0, 0.0, 1.0, 0.0), (-1.0, 0.4, -100.0, 0.6, 30.0)]
"""(κ, α, F_z, μ, speed): small slip, hard braking in a turn, no slip at no load, a locked
wheel lifted off."""


class CountingTire:
    """A linear tyre that counts how often its forces are built."""

    builds = 0

    def forces(self, kappa, alpha, Fz, mu=1.0, gamma=0.0, speed=0.0) -> TireForces:
        CountingTire.builds += 1
        return TireForces(8e4 * kappa * mu, 6e4 * alpha * mu + 1e3 * gamma, -0.03 * Fz * alpha)


def _both(tire, gamma):
    kappa, alpha, load, mu, speed = (ca.SX.sym(name) for name in ("k", "a", "F", "m", "v"))
    arguments = (kappa, alpha, load, mu, gamma, speed)
    direct = tire.forces(*arguments)
    cached = symbolic_forces(tire, *arguments)
    symbols = [kappa, alpha, load, mu, speed]
    return (ca.Function("direct", symbols, list(direct)),
            ca.Function("cached", symbols, list(cached)))


@pytest.mark.parametrize("tire", [
    MagicFormula(), mounted(load_tir("MagicFormula62_Parameters"), "right"),
    CorneringScaled(MagicFormula(), 1.3)], ids=["magic-formula", "tir-right", "scaled"])
def test_cached_forces_are_the_direct_build(tire):
    direct, cached = _both(tire, 0.0)
    assert cached.n_instructions() == direct.n_instructions()
    for point in POINTS:
        expected = np.array([float(v) for v in direct(*point)])
        found = np.array([float(v) for v in cached(*point)])
        np.testing.assert_array_equal(found, expected)


def test_a_symbolic_camber_is_an_argument_and_a_number_is_built_in():
    tire = load_tir("MagicFormula62_Parameters")
    gamma = ca.SX.sym("gamma")
    kappa, alpha = ca.SX.sym("k"), ca.SX.sym("a")
    cached = symbolic_forces(tire, kappa, alpha, 4000.0, 0.9, gamma, 20.0)
    direct = tire.forces(kappa, alpha, 4000.0, 0.9, gamma, 20.0)
    both = ca.Function("both", [kappa, alpha, gamma], [*cached, *direct])
    values = [float(v) for v in both(0.1, 0.05, 0.03)]
    np.testing.assert_array_equal(values[:3], values[3:])
    assert values[1] != float(ca.Function("flat", [kappa, alpha], [symbolic_forces(
        tire, kappa, alpha, 4000.0, 0.9, 0.0, 20.0).Fy])(0.1, 0.05))  # camber changes F_y


def test_a_tire_is_built_once_and_numbers_go_straight_to_it():
    CountingTire.builds = 0
    tire = CountingTire()
    for _ in range(3):
        symbolic_forces(tire, ca.SX.sym("k"), ca.SX.sym("a"), 3000.0, ca.SX.sym("m"))
    assert CountingTire.builds == 1
    symbolic_forces(tire, ca.SX.sym("k"), ca.SX.sym("a"), 3500.0, ca.SX.sym("m"))
    assert CountingTire.builds == 2  # another load is another function
    numeric = symbolic_forces(tire, 0.1, 0.0, 3000.0, 0.8)
    assert CountingTire.builds == 3 and numeric.Fx == pytest.approx(8e4 * 0.1 * 0.8)
    symbolic_forces(tire, ca.SX.sym("k", 2), 0.0, 3000.0)  # a vector: built directly
    assert CountingTire.builds == 4


def test_a_tire_that_cannot_be_pickled_is_built_every_time():
    class Local(CountingTire):  # a local class does not pickle
        pass

    CountingTire.builds = 0
    tire = Local()
    for _ in range(2):
        symbolic_forces(tire, ca.SX.sym("k"), 0.0, 3000.0)
    assert CountingTire.builds == 2
