"""Every tyre model of the core with its default parameters, for figures, tests and demos."""

from __future__ import annotations

import dataclasses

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


def _on_its_peak_friction(tire):
    """The tyre with μ = 1 meaning its own peak friction, so that its pure-slip peaks stay
    within μ F_z like the other models' (its fitted combined slip may exceed it by up to 10 %)."""
    return dataclasses.replace(tire, reference_friction=tire.peak_friction)


def default_models() -> dict[str, TireModel]:
    """Every tyre model of the core with its default parameters, by display name."""
    magic_formula = MagicFormula()
    return {
        "Linear": LinearTire(),
        "Linear, friction circle": LinearTire(saturate=True),
        "Dugoff": DugoffTire(),
        "Magic Formula": magic_formula,
        "Magic Formula, slide-65 lateral": MagicFormula(lateral=LectureLateralFit()),
        "Magic Formula 6.1 (.tir), Pacejka defaults": _on_its_peak_friction(
            load_tir("PacejkaBook_Defaults")),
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
