"""TMeasy (Rill): a C1 steady-state characteristic from a few physical values (slides 54–60).

Per direction (x: longitudinal, y: lateral) the tyre is described by the initial slope dF0,
the maximum F_M at slip s_M and the sliding force F_S reached at slip s_S, each given at the
nominal load F_zN and at 2 F_zN. Loads in between follow Rill's quadratic
X(F_z) = (F_z/F_zN) [2 X1 − X2/2 − (X1 − X2/2) F_z/F_zN] for forces and slopes and a linear
law for slips.

With the theoretical slips s_x, s_y and the normalising slips
ŝ_x = s_xM/(s_xM + s_yM) + (F_xM/dF_x0)/(F_xM/dF_x0 + F_yM/dF_y0) (ŝ_y likewise), the
combined slip s = |(s_x/ŝ_x, s_y/ŝ_y)| gives, with σ = s/s_M,

- 0 <= s <= s_M:   F = dF0 s / (1 + σ (σ + dF0 s_M / F_M − 2))
- s_M < s <= s_S:  F = F_M − (F_M − F_S) τ² (3 − 2τ),  τ = (s − s_M)/(s_S − s_M)
- s > s_S:         F = F_S

with dF0, s_M, F_M, s_S, F_S blended between the x and y values by the direction of the
normalised slip. The curve and its slope are continuous (C1). F_x, F_y are F along the
normalised slip. M_z = −n F_y with the pneumatic trail n = n0 max(0, 1 − |s_y| / s_y0).

Road friction scales F_M and F_S by μ / μ_ref and s_M, s_S by the same factor (dF0 kept),
per direction, with μ_ref the largest F/F_z of the characteristic values over all loads.

At exactly zero slip the combined characteristic has no unique derivative unless
dF_x0 ŝ_x = dF_y0 ŝ_y; the smooth norm picks the mean there. Linearise TMeasy at a small
non-zero slip, or use a model that is differentiable at the origin.

References
----------
G. Rill, Road Vehicle Dynamics: Fundamentals and Modeling, CRC Press, 2012, sec. 3.7;
W. Hirschberg, G. Rill, H. Weinfurter, "Tire model TMeasy", Vehicle System Dynamics 45
(S1), 2007; lecture slides 54–60.
"""

from __future__ import annotations

from dataclasses import dataclass, field

from vdc import backend as bk
from vdc.errors import ParameterError
from vdc.tires.base import (
    SLIP_EPSILON,
    TireForces,
    check_tire_inputs,
    positive_load,
    theoretical_slip,
)
from vdc.validation import (
    known_fields,
    require_finite_fields,
    require_nonnegative,
    require_positive,
)

__all__ = ["TMeasyDirection", "TMeasyTire"]


@known_fields
@dataclass(frozen=True, kw_only=True)
class TMeasyDirection:
    """Characteristic values of one direction at F_zN (suffix 1) and 2 F_zN (suffix 2)."""

    initial_slope_1: float
    """dF0 at F_zN [N]."""
    initial_slope_2: float
    """dF0 at 2 F_zN [N]."""
    peak_slip_1: float
    """s_M at F_zN [-]."""
    peak_slip_2: float
    """s_M at 2 F_zN [-]."""
    peak_force_1: float
    """F_M at F_zN [N]."""
    peak_force_2: float
    """F_M at 2 F_zN [N]."""
    sliding_slip_1: float
    """s_S at F_zN [-]."""
    sliding_slip_2: float
    """s_S at 2 F_zN [-]."""
    sliding_force_1: float
    """F_S at F_zN [N]."""
    sliding_force_2: float
    """F_S at 2 F_zN [N]."""

    def __post_init__(self) -> None:
        require_finite_fields(self)
        names = [
            "initial_slope_1", "initial_slope_2", "peak_slip_1", "peak_slip_2",
            "peak_force_1", "peak_force_2", "sliding_slip_1", "sliding_slip_2",
            "sliding_force_1", "sliding_force_2",
        ]
        require_positive(self, *names)
        for load in ("1", "2"):
            peak_slip = getattr(self, f"peak_slip_{load}")
            sliding_slip = getattr(self, f"sliding_slip_{load}")
            peak_force = getattr(self, f"peak_force_{load}")
            sliding_force = getattr(self, f"sliding_force_{load}")
            if not sliding_slip > peak_slip:
                raise ParameterError(
                    f"TMeasyDirection.sliding_slip_{load} must be > peak_slip_{load} "
                    f"({peak_slip!r}); got {sliding_slip!r}"
                )
            if not sliding_force <= peak_force:
                raise ParameterError(
                    f"TMeasyDirection.sliding_force_{load} must be <= peak_force_{load} "
                    f"({peak_force!r}); got {sliding_force!r}"
                )
        for name in ("peak_force", "sliding_force"):
            one, two = getattr(self, f"{name}_1"), getattr(self, f"{name}_2")
            if two > 2 * one:
                raise ParameterError(
                    f"TMeasyDirection.{name}_2 must be <= 2 * {name}_1 = {2 * one!r} (force "
                    f"per load falling with load); got {two!r}"
                )

    def at_load(self, load_ratio):
        """(dF0, s_M, F_M, s_S, F_S) at F_z = load_ratio · F_zN.

        Parameters
        ----------
        load_ratio : float or casadi.SX
            F_z / F_zN [-].
        """

        def degressive(one, two):
            value = load_ratio * (2 * one - two / 2 - (one - two / 2) * load_ratio)
            return bk.maximum(value, 0.0)

        def linear(one, two):
            return bk.maximum(one + (two - one) * (load_ratio - 1.0), 1e-6)

        peak_slip = linear(self.peak_slip_1, self.peak_slip_2)
        sliding_slip = bk.maximum(
            linear(self.sliding_slip_1, self.sliding_slip_2), peak_slip * (1 + 1e-6)
        )
        return (
            degressive(self.initial_slope_1, self.initial_slope_2),
            peak_slip,
            degressive(self.peak_force_1, self.peak_force_2),
            sliding_slip,
            degressive(self.sliding_force_1, self.sliding_force_2),
        )

    def reference_friction(self, nominal_load: float) -> float:
        """Largest F_M/F_z or F_S/F_z over all loads (reached as F_z → 0) [-].

        Parameters
        ----------
        nominal_load
            F_zN [N] the characteristic values refer to.
        """
        return max(
            2 * self.peak_force_1 - self.peak_force_2 / 2,
            2 * self.sliding_force_1 - self.sliding_force_2 / 2,
        ) / nominal_load


def _default_longitudinal() -> TMeasyDirection:
    return TMeasyDirection(
        initial_slope_1=120_000.0, initial_slope_2=200_000.0,
        peak_slip_1=0.11, peak_slip_2=0.10, peak_force_1=4_400.0, peak_force_2=8_700.0,
        sliding_slip_1=0.50, sliding_slip_2=0.80, sliding_force_1=4_250.0, sliding_force_2=7_600.0,
    )


def _default_lateral() -> TMeasyDirection:
    return TMeasyDirection(
        initial_slope_1=55_000.0, initial_slope_2=80_000.0,
        peak_slip_1=0.20, peak_slip_2=0.22, peak_force_1=4_200.0, peak_force_2=7_500.0,
        sliding_slip_1=0.80, sliding_slip_2=1.00, sliding_force_1=4_150.0, sliding_force_2=7_400.0,
    )


@known_fields
@dataclass(frozen=True, kw_only=True)
class TMeasyTire:
    """TMeasy tyre. Defaults: a passenger-car tyre of the size class of Rill (2012) Table 3.3
    (F_zN = 4 kN); representative values, not a measured tyre."""

    nominal_load: float = 4_000.0
    """Nominal load F_zN [N]."""
    longitudinal: TMeasyDirection = field(default_factory=_default_longitudinal)
    """Longitudinal characteristic values."""
    lateral: TMeasyDirection = field(default_factory=_default_lateral)
    """Lateral characteristic values."""
    pneumatic_trail: float = 0.035
    """Pneumatic trail at zero slip, n0 [m]."""
    trail_zero_slip: float = 0.20
    """Lateral slip at which the pneumatic trail has fallen to zero, s_y0 [-]."""

    def __post_init__(self) -> None:
        require_finite_fields(self)
        require_positive(self, "nominal_load", "trail_zero_slip")
        require_nonnegative(self, "pneumatic_trail")

    def _characteristics(self, Fz, mu):
        ratio = positive_load(Fz) / self.nominal_load
        values = []
        for direction in (self.longitudinal, self.lateral):
            dF0, sM, FM, sS, FS = direction.at_load(ratio)
            scale = mu / direction.reference_friction(self.nominal_load)
            values.append((dF0, sM * scale, FM * scale, sS * scale, FS * scale))
        return values

    def forces(self, kappa, alpha, Fz, mu=1.0, gamma=0.0, speed=0.0) -> TireForces:
        """Tyre forces; see :class:`vdc.tires.base.TireModel` for the arguments."""
        check_tire_inputs(kappa, alpha, Fz, mu, gamma)
        (dFx0, sxM, FxM, sxS, FxS), (dFy0, syM, FyM, syS, FyS) = self._characteristics(Fz, mu)
        sx, sy = theoretical_slip(kappa, alpha)
        safe = bk.safe_positive
        stiffness_share_x = (FxM / safe(dFx0)) / safe(FxM / safe(dFx0) + FyM / safe(dFy0))
        stiffness_share_y = (FyM / safe(dFy0)) / safe(FxM / safe(dFx0) + FyM / safe(dFy0))
        norm_x = sxM / (sxM + syM) + stiffness_share_x
        norm_y = syM / (sxM + syM) + stiffness_share_y
        nx, ny = sx / norm_x, sy / norm_y
        s = bk.hypot_smooth(nx, ny, SLIP_EPSILON)
        weight_x = (nx * nx + SLIP_EPSILON**2 / 2) / (s * s)
        weight_y = 1.0 - weight_x

        def blend(x_value, y_value):
            return bk.sqrt(x_value * x_value * weight_x + y_value * y_value * weight_y)

        dF0 = blend(dFx0 * norm_x, dFy0 * norm_y)
        sM = blend(sxM / norm_x, syM / norm_y)
        FM = safe(blend(FxM, FyM))
        sS = bk.maximum(blend(sxS / norm_x, syS / norm_y), sM * (1 + 1e-6))
        FS = blend(FxS, FyS)

        sigma = s / sM
        rising = dF0 / (1.0 + sigma * (sigma + dF0 * sM / FM - 2.0))
        tau = bk.clip((s - sM) / (sS - sM), 0.0, 1.0)
        falling = (FM - (FM - FS) * tau * tau * (3.0 - 2.0 * tau)) / s
        force_per_slip = bk.where(s <= sM, rising, falling) * bk.where(Fz > 0, 1.0, 0.0)
        Fx = nx * force_per_slip
        Fy = ny * force_per_slip
        trail = self.pneumatic_trail * bk.maximum(1.0 - bk.abs_(sy) / self.trail_zero_slip, 0.0)
        return TireForces(Fx, Fy, -trail * Fy)

    def slip_stiffness(self, Fz):
        """(C_κ [N], C_α [N/rad]): the initial slopes dF_x0, dF_y0 at load F_z."""
        ratio = positive_load(Fz) / self.nominal_load
        return self.longitudinal.at_load(ratio)[0], self.lateral.at_load(ratio)[0]
