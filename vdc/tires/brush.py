"""Brush tyre model with uniform or parabolic contact pressure (lecture slides 53, 69–70).

Bristles of stiffness c_p per unit length on a contact patch of half-length a deflect with
the theoretical slip; they stick while the shear stress stays below μ times the pressure
and slide beyond. With the stiffness-weighted slip ψ = (C_κ σ_x, C_α σ_y) and the
normalised slip s = |ψ| / (μ F_z) the resultant force is μ F_z f(s) along ψ, with

- parabolic pressure (Fiala; Pacejka 2012 eq. 3.29–3.31): f(s) = s − s²/3 + s³/27 for
  s <= 3, 1 beyond (full sliding at tan α_sl = 3 μ F_z / C_α);
- uniform pressure: f(s) = s for s <= 1/2, 1 − 1/(4 s) beyond (sliding starts at the trailing
  edge once the deflection force reaches half the friction force; derived in
  ``docs/tire_models.md``).

The pneumatic trail is t = (a/3) h(s): parabolic h = (1 − λ)³ / (1 − λ + λ²/3), λ = s/3
(Pacejka eq. 3.35); uniform h = 1 for s <= 1/2, (3s − 1) / (s (4s − 1)) beyond. Both vanish
at full sliding. The combined-slip moment from F_x times the lateral deflection is left out.
"""

from __future__ import annotations

from dataclasses import dataclass

from vdc import backend as bk
from vdc.tires.base import TireForces, check_tire_inputs, positive_load, theoretical_slip
from vdc.tires.combined import FORCE_EPSILON, normalised_slip_forces
from vdc.validation import choice_argument, known_fields, require_finite_fields, require_positive

__all__ = ["BrushTire", "PRESSURE_DISTRIBUTIONS"]

PRESSURE_DISTRIBUTIONS = ("parabolic", "uniform")
"""Contact-pressure shapes the brush model knows."""


def _parabolic_ratio(s):
    """f(s)/s = 1 − s/3 + s²/27 for s <= 3, 1/s beyond."""
    return bk.where(s <= 3.0, 1.0 - s / 3.0 + s * s / 27.0, 1.0 / s)


def _uniform_ratio(s):
    """f(s)/s = 1 for s <= 1/2, (1 − 1/(4s))/s beyond."""
    return bk.where(s <= 0.5, 1.0, (1.0 - 0.25 / s) / s)


def _parabolic_trail_shape(s):
    """h(s) = (1 − λ)³ / (1 − λ + λ²/3), λ = min(s/3, 1)."""
    lam = bk.minimum(s / 3.0, 1.0)
    return (1.0 - lam) ** 3 / (1.0 - lam + lam * lam / 3.0)


def _uniform_trail_shape(s):
    """h(s) = 1 for s <= 1/2, (3s − 1) / (s (4s − 1)) beyond."""
    wide = bk.maximum(s, 0.5)
    return bk.where(s <= 0.5, 1.0, (3.0 * wide - 1.0) / (wide * (4.0 * wide - 1.0)))


_SHAPES = {
    "parabolic": (_parabolic_ratio, _parabolic_trail_shape),
    "uniform": (_uniform_ratio, _uniform_trail_shape),
}


@known_fields
@dataclass(frozen=True, kw_only=True)
class BrushTire:
    """Brush model with the theoretical slip (σ_x, σ_y) = (κ, tan α) / (1 + κ).

    References
    ----------
    H. B. Pacejka, Tire and Vehicle Dynamics, 3rd ed., 2012, sec. 3.2; lecture slides 69–70.
    """

    cornering_stiffness: float = 60_000.0
    """Cornering stiffness of one tyre, C_α = 2 c_p a² [N/rad]."""
    longitudinal_stiffness: float = 150_000.0
    """Longitudinal slip stiffness of one tyre, C_κ [N]."""
    contact_half_length: float = 0.07
    """Half-length of the contact patch, a [m]; the trail at zero slip is a/3."""
    pressure: str = "parabolic"
    """Contact-pressure distribution, one of :data:`PRESSURE_DISTRIBUTIONS`."""

    def __post_init__(self) -> None:
        choice_argument("BrushTire.pressure", self.pressure, PRESSURE_DISTRIBUTIONS)
        require_finite_fields(self)
        require_positive(
            self, "cornering_stiffness", "longitudinal_stiffness", "contact_half_length"
        )

    def forces(self, kappa, alpha, Fz, mu=1.0, gamma=0.0, speed=0.0) -> TireForces:
        """Tyre forces; see :class:`vdc.tires.base.TireModel` for the arguments."""
        check_tire_inputs(kappa, alpha, Fz, mu, gamma)
        force_ratio, trail_shape = _SHAPES[self.pressure]
        peak = mu * positive_load(Fz)
        sigma_x, sigma_y = theoretical_slip(kappa, alpha)
        psi_x = self.longitudinal_stiffness * sigma_x
        psi_y = self.cornering_stiffness * sigma_y
        Fx, Fy = normalised_slip_forces(psi_x, psi_y, peak, force_ratio)
        s = bk.hypot_smooth(psi_x, psi_y, FORCE_EPSILON) / bk.safe_positive(peak)
        trail = self.contact_half_length / 3.0 * trail_shape(s)
        return TireForces(Fx, Fy, -trail * Fy)

    def slip_stiffness(self, Fz):
        """(C_κ [N], C_α [N/rad]) at any load (constant for this model)."""
        return self.longitudinal_stiffness, self.cornering_stiffness
