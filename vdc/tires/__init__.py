"""Tyre models: one interface, ``forces(kappa, alpha, Fz, mu, gamma, speed) -> TireForces``.

Every model evaluates on floats, numpy arrays (broadcast) and CasADi symbols, returns finite
forces at zero slip, zero load, negative load (zero force) and a locked wheel, and offers
``slip_stiffness(Fz) -> (C_kappa, C_alpha)``. :func:`tire_model` builds one by name.
:func:`load_tir` reads a TNO ``.tir`` file (Magic Formula 5.2, 6.1, 6.2) into a
:class:`MagicFormulaTire`, which also evaluates every output of the formula in ISO-W axes.
"""

from vdc.tires.axle_tires import CorneringScaled, vehicle_on_tires
from vdc.tires.base import TireForces, TireModel
from vdc.tires.brush import BrushTire
from vdc.tires.carpet import CarpetTire
from vdc.tires.catalog import MODELS, default_models, tire_model
from vdc.tires.dugoff import DugoffTire
from vdc.tires.linear import LinearTire
from vdc.tires.magic_formula import (
    AligningCoefficients,
    LateralCoefficients,
    LectureLateralFit,
    LongitudinalCoefficients,
    MagicFormula,
)
from vdc.tires.mf_tire import MagicFormulaTire, builtin_tir_files, load_tir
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
