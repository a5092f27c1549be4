"""Every tyre model of the core with its default parameters, for figures, tests and demos."""

from __future__ import annotations

from vdc.tires.base import TireModel
from vdc.tires.brush import BrushTire
from vdc.tires.carpet import CarpetTire
from vdc.tires.dugoff import DugoffTire
from vdc.tires.linear import LinearTire
from vdc.tires.magic_formula import LectureLateralFit, MagicFormula
from vdc.tires.mf_tire import load_tir
from vdc.tires.saturating import ExponentialTire, SaturationTire, TanhTire
from vdc.tires.tmeasy import TMeasyTire

__all__ = ["default_models"]


def default_models() -> dict[str, TireModel]:
    """Every tyre model of the core with its default parameters, by display name."""
    magic_formula = MagicFormula()
    return {
        "Linear": LinearTire(),
        "Linear, friction circle": LinearTire(saturate=True),
        "Dugoff": DugoffTire(),
        "Magic Formula": magic_formula,
        "Magic Formula, slide-65 lateral": MagicFormula(lateral=LectureLateralFit()),
        "Magic Formula 6.1 (.tir), Pacejka defaults": load_tir("PacejkaBook_Defaults"),
        "Brush, parabolic": BrushTire(),
        "Brush, uniform": BrushTire(pressure="uniform"),
        "TMeasy": TMeasyTire(),
        "Exponential": ExponentialTire(),
        "tanh": TanhTire(),
        "Saturation": SaturationTire(),
        "Carpet plot (of the MF)": CarpetTire.from_model(
            magic_formula, reference_friction=magic_formula.longitudinal.reference_friction
        ),
    }
