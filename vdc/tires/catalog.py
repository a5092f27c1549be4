"""The tyre models by name, in one registry, and the catalogue of their default variants.

:data:`MODELS` is what a scenario file's ``[tire] model`` and :func:`~vdc.tires.tire_model`
name; :data:`CATALOGUE` names the variants shown in the figures, tests and demos, each a model
of the registry with its settings, so that :func:`default_models` is derived from it.
"""

from __future__ import annotations

from vdc.errors import ConfigError, did_you_mean
from vdc.tires.base import TireModel
from vdc.tires.brush import BrushTire
from vdc.tires.carpet import CarpetTire
from vdc.tires.dugoff import DugoffTire
from vdc.tires.linear import LinearTire
from vdc.tires.magic_formula import LectureLateralFit, MagicFormula
from vdc.tires.mf_tire import tir_tire
from vdc.tires.saturating import ExponentialTire, SaturationTire, TanhTire
from vdc.tires.tmeasy import TMeasyTire

__all__ = ["CATALOGUE", "MODELS", "default_models", "tire_model"]

MODELS = {
    "linear": LinearTire,
    "dugoff": DugoffTire,
    "magic_formula": MagicFormula,
    "brush": BrushTire,
    "tmeasy": TMeasyTire,
    "exponential": ExponentialTire,
    "tanh": TanhTire,
    "saturation": SaturationTire,
    "tir": tir_tire,
}
"""Model name → class (or, for ``tir``, the function that reads a ``.tir`` file), for models
that have default parameters (the carpet plot needs data: :data:`CARPET`)."""

CATALOGUE: dict[str, tuple[str, dict]] = {
    "Linear": ("linear", {}),
    "Linear, friction circle": ("linear", {"saturate": True}),
    "Dugoff": ("dugoff", {}),
    "Magic Formula": ("magic_formula", {}),
    "Magic Formula, slide-65 lateral": ("magic_formula", {"lateral": LectureLateralFit()}),
    "Magic Formula 6.1 (.tir), Pacejka defaults": ("tir", {"file": "PacejkaBook_Defaults"}),
    "Brush, parabolic": ("brush", {}),
    "Brush, uniform": ("brush", {"pressure": "uniform"}),
    "TMeasy": ("tmeasy", {}),
    "Exponential": ("exponential", {}),
    "tanh": ("tanh", {}),
    "Saturation": ("saturation", {}),
}
"""Display name → (model of :data:`MODELS`, its settings)."""
CARPET = ("Carpet plot (of the MF)", "Magic Formula")
"""The carpet plot's display name and the catalogue entry it tabulates."""


def tire_model(name: str, **parameters) -> TireModel:
    """Build the tyre model called ``name`` (a key of :data:`MODELS`) with ``parameters``.

    Parameters
    ----------
    name : str
        A key of :data:`MODELS`.
    parameters : dict
        The model's settings.
    """
    try:
        cls = MODELS[name]
    except KeyError:
        raise ConfigError(
            f"unknown tyre model {name!r}.{did_you_mean(name, MODELS)} "
            f"Valid models: {', '.join(MODELS)}"
        ) from None
    return cls(**parameters)


def default_models() -> dict[str, TireModel]:
    """Every variant of :data:`CATALOGUE` built, and the carpet plot of the Magic Formula, by
    display name."""
    models = {display: tire_model(name, **settings)
              for display, (name, settings) in CATALOGUE.items()}
    carpet, source = CARPET
    tabulated = models[source]
    models[carpet] = CarpetTire.from_model(
        tabulated, reference_friction=tabulated.longitudinal.reference_friction)
    return models
