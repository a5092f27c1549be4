"""The lecture's saturating lateral models — exponential, tanh and saturation (slides 66–68).

Each is a normalised characteristic f(s) of the normalised slip s = |ψ| / (μ F_z) with
ψ = (C_κ κ, C_α α) and load-proportional stiffnesses C_κ = k_κ F_z, C_α = k_α F_z:

- exponential: f(s) = 1 − e^(−s), i.e. F_y = μ F_z (1 − e^(−k_α |α| / μ)) sgn α (slide 66);
- tanh: f(s) = tanh s, i.e. F_y = μ F_z tanh(C_α α / (μ F_z)) (slide 67);
- saturation: f(s) = min(s, 1), i.e. F_y = min(C_α |α|, μ F_z) sgn α (slide 68).

Combined slip follows :func:`vdc.tires.combined.normalised_slip_forces`: the same
characteristic acts on the resultant, so the friction circle holds exactly. The aligning
moment uses a pneumatic trail that falls linearly from t_0 to zero at full saturation
(s = 1), as the lecture's slide 31 describes; camber is ignored.
"""

from __future__ import annotations

from dataclasses import dataclass

from vdc import backend as bk
from vdc.tires.base import TireForces, check_tire_inputs, positive_load
from vdc.tires.combined import FORCE_EPSILON, normalised_slip_forces
from vdc.validation import (
    known_fields,
    require_finite_fields,
    require_nonnegative,
    require_positive,
)

__all__ = ["ExponentialTire", "SaturationTire", "TanhTire"]


def _exponential_ratio(s):
    """(1 − e^(−s)) / s, computed with expm1 so it stays accurate for small s."""
    return -bk.expm1(-s) / s


def _tanh_ratio(s):
    """tanh(s) / s."""
    return bk.tanh(s) / s


def _saturation_ratio(s):
    """min(s, 1) / s."""
    return bk.minimum(1.0, 1.0 / s)


@dataclass(frozen=True, kw_only=True)
class _SaturatingTire:
    """Shared fields and evaluation of the three lecture characteristics."""

    cornering_stiffness_coefficient: float = 12.0
    """Cornering stiffness per unit load, k_α = C_α / F_z [1/rad] (the lecture's K)."""
    longitudinal_stiffness_coefficient: float = 20.0
    """Longitudinal slip stiffness per unit load, k_κ = C_κ / F_z [-]."""
    pneumatic_trail: float = 0.03
    """Pneumatic trail at zero slip, t_0 [m]."""

    def __post_init__(self) -> None:
        require_finite_fields(self)
        require_positive(
            self, "cornering_stiffness_coefficient", "longitudinal_stiffness_coefficient"
        )
        require_nonnegative(self, "pneumatic_trail")

    @staticmethod
    def _shape_ratio(s):  # pragma: no cover - overridden
        raise NotImplementedError

    def forces(self, kappa, alpha, Fz, mu=1.0, gamma=0.0, speed=0.0) -> TireForces:
        """Tyre forces; see :class:`vdc.tires.base.TireModel` for the arguments."""
        check_tire_inputs(kappa, alpha, Fz, mu, gamma)
        load = positive_load(Fz)
        peak = mu * load
        psi_x = self.longitudinal_stiffness_coefficient * load * kappa
        psi_y = self.cornering_stiffness_coefficient * load * alpha
        Fx, Fy = normalised_slip_forces(psi_x, psi_y, peak, self._shape_ratio)
        saturation = bk.hypot_smooth(psi_x, psi_y, FORCE_EPSILON) / bk.safe_positive(peak)
        trail = self.pneumatic_trail * bk.maximum(1.0 - saturation, 0.0)
        return TireForces(Fx, Fy, -trail * Fy)

    def slip_stiffness(self, Fz):
        """(C_κ [N], C_α [N/rad]) = (k_κ F_z, k_α F_z) at load F_z."""
        load = positive_load(Fz)
        return (
            self.longitudinal_stiffness_coefficient * load,
            self.cornering_stiffness_coefficient * load,
        )


@known_fields
@dataclass(frozen=True, kw_only=True)
class ExponentialTire(_SaturatingTire):
    """Exponential model F = μ F_z (1 − e^(−s)) (lecture slide 66; the lecture's K = k_α,
    8 front and 20 rear in its example)."""

    _shape_ratio = staticmethod(_exponential_ratio)


@known_fields
@dataclass(frozen=True, kw_only=True)
class TanhTire(_SaturatingTire):
    """Hyperbolic-tangent model F = μ F_z tanh(s) (lecture slide 67)."""

    _shape_ratio = staticmethod(_tanh_ratio)


@known_fields
@dataclass(frozen=True, kw_only=True)
class SaturationTire(_SaturatingTire):
    """Linear up to the friction limit, then constant: F = μ F_z min(s, 1) (lecture slide 68)."""

    _shape_ratio = staticmethod(_saturation_ratio)
