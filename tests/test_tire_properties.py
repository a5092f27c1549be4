"""Physical properties of every tyre model (hypothesis)."""

from __future__ import annotations

import numpy as np
import pytest
from conftest import ALL_MODELS, FRICTION_CIRCLE, ODD_IN_KAPPA, SATURATING
from hypothesis import given, settings
from hypothesis import strategies as st

FRICTION_SLACK = 1e-9
"""|F| <= μ F_z (1 + slack): rounding only."""
SYMMETRY_TOLERANCE = 1e-9
"""Odd symmetry, relative to 1 + |F|: rounding only."""
SLOPE_TOLERANCE = 1e-4
"""Finite-difference slope vs the model's stiffness (relative)."""
SLOPE_STEP = 1e-7
"""Finite-difference step in κ [-] and α [rad]; small against the curves' curvature."""

kappas = st.floats(-1.0, 1.0, allow_nan=False)
alphas = st.floats(-0.5, 0.5, allow_nan=False)
loads = st.floats(100.0, 9000.0, allow_nan=False)
frictions = st.floats(0.1, 1.2, allow_nan=False)
EXAMPLES = settings(max_examples=60, deadline=None)


@pytest.mark.parametrize("name", list(ALL_MODELS))
@EXAMPLES
@given(alpha=alphas, load=loads, mu=frictions, kappa=st.just(0.0) | kappas)
def test_lateral_force_is_odd_in_slip_angle(name, alpha, load, mu, kappa):
    model = ALL_MODELS[name]
    plus, minus = model.forces(kappa, alpha, load, mu), model.forces(kappa, -alpha, load, mu)
    assert abs(plus.Fy + minus.Fy) <= SYMMETRY_TOLERANCE * (1 + abs(plus.Fy))
    assert abs(plus.Fx - minus.Fx) <= SYMMETRY_TOLERANCE * (1 + abs(plus.Fx))
    assert abs(plus.Mz + minus.Mz) <= SYMMETRY_TOLERANCE * (1 + abs(plus.Mz))


@pytest.mark.parametrize("name", ODD_IN_KAPPA)
@EXAMPLES
@given(kappa=kappas, load=loads, mu=frictions)
def test_longitudinal_force_is_odd_in_slip(name, kappa, load, mu):
    model = ALL_MODELS[name]
    plus, minus = model.forces(kappa, 0.0, load, mu), model.forces(-kappa, 0.0, load, mu)
    assert abs(plus.Fx + minus.Fx) <= SYMMETRY_TOLERANCE * (1 + abs(plus.Fx))


@pytest.mark.parametrize("name", FRICTION_CIRCLE)
@EXAMPLES
@given(kappa=kappas, alpha=alphas, load=loads, mu=frictions)
def test_combined_force_stays_inside_the_friction_circle(name, kappa, alpha, load, mu):
    result = ALL_MODELS[name].forces(kappa, alpha, load, mu)
    assert np.hypot(result.Fx, result.Fy) <= mu * load * (1 + FRICTION_SLACK)


@pytest.mark.parametrize("name", list(ALL_MODELS))
@EXAMPLES
@given(load=loads, mu=frictions)
def test_zero_slip_gives_zero_force(name, load, mu):
    result = ALL_MODELS[name].forces(0.0, 0.0, load, mu)
    assert result.Fx == 0.0 and result.Fy == 0.0 and result.Mz == 0.0


@pytest.mark.parametrize("name", list(ALL_MODELS))
@pytest.mark.parametrize("load", [1500.0, 4000.0, 7000.0])
def test_initial_slope_equals_the_slip_stiffness(name, load):
    model = ALL_MODELS[name]
    stiffness_kappa, stiffness_alpha = model.slip_stiffness(load)
    slope_kappa = model.forces(SLOPE_STEP, 0.0, load, 0.9).Fx / SLOPE_STEP
    slope_alpha = model.forces(0.0, SLOPE_STEP, load, 0.9).Fy / SLOPE_STEP
    assert slope_kappa == pytest.approx(stiffness_kappa, rel=SLOPE_TOLERANCE)
    assert slope_alpha == pytest.approx(stiffness_alpha, rel=SLOPE_TOLERANCE)


@pytest.mark.parametrize("name", list(ALL_MODELS))
@pytest.mark.parametrize(
    ("kappa", "alpha", "load"),
    [(0.0, 0.0, 4000.0), (0.1, 0.1, 0.0), (0.1, 0.1, -300.0), (-1.0, 0.0, 4000.0),
     (-1.0, 0.2, 4000.0), (-1.0, 0.0, 0.0), (-1.5, 0.3, 4000.0), (5.0, 1.2, 4000.0)],
)
def test_degenerate_inputs_give_finite_forces(name, kappa, alpha, load):
    result = ALL_MODELS[name].forces(kappa, alpha, load, 0.9)
    assert all(np.isfinite(value) for value in result)
    if load <= 0:
        assert result.Fx == 0.0 and result.Fy == 0.0 and result.Mz == 0.0


@pytest.mark.parametrize("name", SATURATING)
def test_locked_wheel_slides_and_loses_most_side_force(name):
    """At κ = −1 the tyre slides: a braking force of at least half the sliding-friction
    size, and a side force of the sign of α that is small beside it (lecture slide 20)."""
    result = ALL_MODELS[name].forces(-1.0, 0.05, 4000.0, 0.9)
    assert result.Fx < -0.4 * 0.9 * 4000.0
    assert 0.0 < result.Fy < 0.25 * abs(result.Fx)


def test_broadcasting_over_arrays(model_name):
    model = ALL_MODELS[model_name]
    kappa = np.linspace(-0.3, 0.3, 7)[:, None]
    alpha = np.linspace(-0.1, 0.1, 5)[None, :]
    result = model.forces(kappa, alpha, 4000.0, mu=np.full((7, 5), 0.8))
    assert np.shape(result.Fx) == (7, 5) and np.shape(result.Fy) == (7, 5)


PEAK_SCALING = 0.03
"""Relative gap allowed between the peak on road μ and μ/μ_ref times the peak on the tyre's
reference surface: exact for the similarity method; Dugoff's and the uniform brush's λ
shapes their saturation with μ too (up to 2.2 % at 6 kN, μ = 0.5)."""


@pytest.mark.parametrize("name", SATURATING)
@pytest.mark.parametrize("load", [2000.0, 4000.0, 6000.0])
def test_road_friction_means_the_same_in_every_model(name, load):
    """μ is the road's friction relative to the tyre's reference surface: the tyre's peak on
    μ is μ/μ_ref times its peak on μ_ref = 1, never above μ F_z."""
    tire = ALL_MODELS[name]
    kappa, alpha = np.linspace(-1.0, 1.0, 4001), np.radians(np.linspace(-45.0, 45.0, 3001))

    def peaks(mu):
        return (np.max(np.abs(tire.forces(kappa, 0.0, load, mu).Fx)) / load,
                np.max(np.abs(tire.forces(0.0, alpha, load, mu).Fy)) / load)

    reference = peaks(1.0)
    for mu in (0.2, 0.5, 0.9):
        for on_road, on_reference in zip(peaks(mu), reference, strict=True):
            assert on_road == pytest.approx(mu * on_reference, rel=PEAK_SCALING), mu
            assert on_road <= mu * (1 + 1e-9)
