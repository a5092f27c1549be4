"""Tyre models: one interface, ``forces(kappa, alpha, Fz, mu, gamma, speed) -> TireForces``.

Every model evaluates on floats, numpy arrays (broadcast) and CasADi symbols, returns finite
forces at zero slip, zero load, negative load (zero force) and a locked wheel, and offers
``slip_stiffness(Fz) -> (C_kappa, C_alpha)``. :func:`tire_model` builds one by name.
:func:`load_tir` reads a TNO ``.tir`` file (Magic Formula 5.2, 6.1, 6.2) into a
:class:`MagicFormulaTire`, which also evaluates every output of the formula in ISO-W axes.
"""

from vdc.errors import ConfigError, did_you_mean
from vdc.tires.axle_tires import CorneringScaled, vehicle_on_tires
from vdc.tires.base import TireForces, TireModel
from vdc.tires.brush import BrushTire
from vdc.tires.carpet import CarpetTire
from vdc.tires.catalog import default_models
from vdc.tires.dugoff import DugoffTire
from vdc.tires.linear import LinearTire
from vdc.tires.magic_formula import (
    AligningCoefficients,
    LateralCoefficients,
    LectureLateralFit,
    LongitudinalCoefficients,
    MagicFormula,
)
from vdc.tires.mf_tire import MagicFormulaTire, builtin_tir_files, load_tir, tir_tire
from vdc.tires.saturating import ExponentialTire, SaturationTire, TanhTire
from vdc.tires.tmeasy import TMeasyDirection, TMeasyTire

__all__ = [
    "MODELS",
    "AligningCoefficients",
    "BrushTire",
    "CarpetTire",
    "CorneringScaled",
    "DugoffTire",
    "ExponentialTire",
    "LateralCoefficients",
    "LectureLateralFit",
    "LinearTire",
    "LongitudinalCoefficients",
    "MagicFormula",
    "MagicFormulaTire",
    "SaturationTire",
    "TMeasyDirection",
    "TMeasyTire",
    "TanhTire",
    "TireForces",
    "TireModel",
    "builtin_tir_files",
    "default_models",
    "load_tir",
    "tire_model",
    "vehicle_on_tires",
]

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
that have default parameters (the carpet plot needs data)."""


def tire_model(name: str, **parameters) -> TireModel:
    """Build the tyre model called ``name`` (a key of :data:`MODELS`) with ``parameters``."""
    try:
        cls = MODELS[name]
    except KeyError:
        raise ConfigError(
            f"unknown tyre model {name!r}.{did_you_mean(name, MODELS)} "
            f"Valid models: {', '.join(MODELS)}"
        ) from None
    return cls(**parameters)
