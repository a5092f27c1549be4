"""Shared fixtures (every tyre model of the core, by name) and the hypothesis profiles.

Property tests are reproducible in CI: the "ci" profile (chosen when the CI variable is set)
derives every example from the test's name, so a CI failure replays exactly. Elsewhere the
"dev" profile draws new examples each run (``--hypothesis-seed=N`` replays one); the
tolerances are relative to each problem's scale so that both hold.
"""

from __future__ import annotations

import os

import pytest
from figure_checks import axes_without_units
from hypothesis import settings
from matplotlib.figure import Figure

from vdc.tires import default_models

settings.register_profile("ci", derandomize=True, deadline=None, print_blob=True)
settings.register_profile("dev", deadline=None, print_blob=True)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE",
                                     "ci" if os.environ.get("CI") else "dev"))

ALL_MODELS = default_models()
"""Every model (and variant) of the tyre core, by display name."""

SATURATING = [name for name in ALL_MODELS if name != "Linear"]
"""Models whose force saturates (the locked wheel slides)."""

TIR_MODEL = "Magic Formula 6.1 (.tir), Pacejka defaults"
"""The catalogue's .tir tyre: its fitted combined-slip weighting functions let the resultant
exceed the pure-slip peak (by 10 % at most for the Pacejka-book set, as MFeval computes it
too), so it is held to its own bound (test_tir_magic_formula.py), not to the friction circle."""

FRICTION_CIRCLE = [name for name in SATURATING if name != TIR_MODEL]
"""Models whose force is bounded by the friction circle |F| <= μ F_z."""

ODD_IN_KAPPA = ["Linear", "Linear, friction circle", "Exponential", "tanh", "Saturation"]
"""Models written in the practical slip κ (the others use κ/(1+κ) and are not odd in κ)."""


@pytest.fixture(autouse=True, scope="session")
def every_saved_figure_names_its_units():
    """Check the axes of every figure written during the session (``figure_checks``)."""
    save = Figure.savefig

    def checked_save(figure, *args, **kwargs):
        result = save(figure, *args, **kwargs)
        problems = axes_without_units(figure)
        if problems:
            raise AssertionError(f"a figure written to {args[0] if args else '?'} has axes "
                                 f"without a unit: {problems}")
        return result

    Figure.savefig = checked_save
    yield
    Figure.savefig = save


@pytest.fixture(params=list(ALL_MODELS))
def model_name(request) -> str:
    return request.param
