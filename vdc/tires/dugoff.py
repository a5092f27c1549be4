"""Dugoff tyre model with the road-adhesion reduction factor (lecture slide 45)."""

from __future__ import annotations

from dataclasses import dataclass

from vdc import backend as bk
from vdc.tires.base import LOCK_MARGIN, SLIP_EPSILON, TireForces, check_tire_inputs, positive_load
from vdc.tires.combined import FORCE_EPSILON
from vdc.validation import (
    known_fields,
    require_finite_fields,
    require_nonnegative,
    require_positive,
)

__all__ = ["DugoffTire"]


@known_fields
@dataclass(frozen=True, kw_only=True)
class DugoffTire:
    """Dugoff, Fancher and Segel's combined-slip model.

    .. math::

        F_x = C_κ \\frac{κ}{1+κ} f(λ), \\quad F_y = C_α \\frac{\\tan α}{1+κ} f(λ),

        λ = \\frac{μ_e F_z (1+κ)}{2\\sqrt{(C_κ κ)^2 + (C_α \\tan α)^2}}, \\quad
        f(λ) = (2-λ)λ \\text{ if } λ < 1 \\text{ else } 1,

        μ_e = μ \\max(0, 1 − ε_r v \\sqrt{κ^2 + \\tan^2 α}).

    It is evaluated in the algebraically equal form F = C s · g with g = f(λ)/(1+κ), which
    is finite at zero slip, at a locked wheel (κ = −1) and at zero speed. The aligning moment
    uses a pneumatic trail t_0 · min(1, λ): full trail while the tyre adheres (λ >= 1),
    falling with the sliding share. Camber is ignored.

    References
    ----------
    H. Dugoff, P. S. Fancher, L. Segel, "An analysis of tire traction properties and their
    influence on vehicle dynamic performance", SAE 700377, 1970; Rajamani (2006) sec. 13.6;
    lecture slide 45.
    """

    longitudinal_stiffness: float = 150_000.0
    """Longitudinal slip stiffness of one tyre, C_κ [N]."""
    cornering_stiffness: float = 60_000.0
    """Cornering stiffness of one tyre, C_α [N/rad]."""
    adhesion_reduction: float = 0.015
    """Road-adhesion reduction factor, ε_r [s/m]; acts only when ``speed`` is given."""
    pneumatic_trail: float = 0.03
    """Pneumatic trail while the tyre adheres, t_0 [m]."""

    def __post_init__(self) -> None:
        require_finite_fields(self)
        require_positive(self, "longitudinal_stiffness", "cornering_stiffness")
        require_nonnegative(self, "adhesion_reduction", "pneumatic_trail")

    def forces(self, kappa, alpha, Fz, mu=1.0, gamma=0.0, speed=0.0) -> TireForces:
        """Tyre forces; ``speed`` is the wheel's travel speed v [m/s] for the reduction μ_e."""
        check_tire_inputs(kappa, alpha, Fz, mu, gamma)
        tan_alpha = bk.tan(alpha)
        slip_norm = bk.hypot_smooth(kappa, tan_alpha, SLIP_EPSILON)
        effective_mu = mu * bk.maximum(
            1.0 - self.adhesion_reduction * bk.abs_(speed) * slip_norm, 0.0
        )
        psi_x = self.longitudinal_stiffness * kappa
        psi_y = self.cornering_stiffness * tan_alpha
        psi = bk.hypot_smooth(psi_x, psi_y, FORCE_EPSILON)
        one_plus_kappa = bk.maximum(1.0 + kappa, LOCK_MARGIN)
        # λ = (1+κ) λ0 with λ0 = μ_e F_z / (2 |ψ|); g = f(λ)/(1+κ)
        lambda0 = effective_mu * positive_load(Fz) / (2.0 * psi)
        lam = one_plus_kappa * lambda0
        g = bk.where(lam < 1.0, (2.0 - lam) * lambda0, 1.0 / one_plus_kappa)
        Fx = psi_x * g
        Fy = psi_y * g
        trail = self.pneumatic_trail * bk.minimum(lam, 1.0)
        return TireForces(Fx, Fy, -trail * Fy)

    def slip_stiffness(self, Fz):
        """(C_κ [N], C_α [N/rad]) at any load (constant for this model)."""
        return self.longitudinal_stiffness, self.cornering_stiffness
