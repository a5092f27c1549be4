"""Steady-state Magic Formula 5.2 / 6.1 / 6.2: forces and moments in the TNO ISO-W axes.

Written once on :mod:`vdc.backend`, so the same expressions evaluate numpy arrays and build
CasADi graphs. Equation numbers (4.E*) are those of Pacejka (2012), sec. 4.3.2; where the
book and TNO's solver differ, the form that matches TNO (and MFeval, M. Furlan's open MATLAB
implementation checked against it) is used, as noted at each place:

- trail peak D_t and slope B_t with γ (not |γ|) per Besselink et al. (2010), eqs. A58, A60;
- the equivalent slips α_t,eq, α_r,eq as atan(√(tan²α + (K_xκ/K_yα')² κ²)) (eqs. A54, A55), the
  F_x moment arm s on F_z0 (A56) and the trail t scaled by LFZO;
- M_x by Besselink's draft eq. 49 (with QSX12–14) and M_y by eq. A48 (the book's 4.E70 has
  the wrong sign in ISO and F_z for F_z0);
- MF 5.2 files: S_Hy = (PHY1 + PHY2 df_z) λ_Hy + PHY3 γ λ_Kyγ, M_z = −t (F_y − S_Vyκ) + M_zr + s F_x
  and M_y = −R0 F_z λ_My (QSY1 + QSY2 F_x/F_z0 + QSY3 |V_x/V0| + QSY4 (V_x/V0)⁴) (TNO MF-Tyre
  5.2 equation manual); the rest is shared with 6.x, where the 6.x terms vanish in a 5.2 file.

Inputs outside the file's ranges are clipped to them when ``limits`` is on (FZMAX, KPU*, ALP*,
CAM*, PRES*; the moments use at least FZMIN), and the curvature factors are held at E <= 1.
Below VXLOW the low-speed model of TNO applies: κ reduced linearly in |V_x|/VXLOW, α in
(|V_x| + |V_sy|)/VXLOW, and the shifts, S_Vyκ, the trail and M_zr by (1 − cos(π V_x/VXLOW))/2.
Turn slip is not modelled (φ_t = 0: a straight path) and α* = α (no "alpha star"), as in
TNO's default use mode (MFeval use mode 111). Singular points are protected with ε = 1e-6
(4.E6a): B_x = K_xκ/(C_x D_x + ε), B_y = K_yα/(C_y D_y + ε), K_yα' = K_yα + ε sgn K_yα.

References
----------
- H. B. Pacejka, Tire and Vehicle Dynamics, 3rd ed., 2012, sec. 4.3.2 (eqs. 4.E1–4.E78);
- I. J. M. Besselink, A. J. C. Schmeitz, H. B. Pacejka, "An improved Magic Formula/Swift
  tyre model that can handle inflation pressure changes", Vehicle System Dynamics 48 (S1),
  2010;
- MF-Tyre/MF-Swift 6.2 Equation Manual, TNO, 2013; M. Furlan, MFeval 4 (MATLAB), 2020.
"""

from __future__ import annotations

import math
from types import SimpleNamespace

from vdc import backend as bk
from vdc.tires.mf_coefficients import MFCoefficients

__all__ = ["EPSILON", "MOMENTS", "magic_formula_curve", "steady_state"]

EPSILON = 1e-6
"""Singularity protection ε of the slip stiffness factors and velocities (4.E6a) [-]."""


_ROOT_EPSILON = 1e-9
"""Offset inside the equivalent-slip square root, keeping its Jacobian finite at zero [rad]."""


def magic_formula_curve(x, B, C, D, E):
    """y = D sin(C atan(B x − E (B x − atan(B x)))) (4.E9, 4.E19).

    Parameters
    ----------
    x : float or casadi.SX
        The slip.
    B, C, D, E : float or casadi.SX
        Stiffness, shape, peak and curvature factors.
    """
    bx = B * x
    return D * bk.sin(C * bk.arctan(bx - E * (bx - bk.arctan(bx))))


def _sign_or_one(x):
    """sgn(x) with sgn(0) = 1: the sign that keeps ε additions from cancelling."""
    return bk.where(x < 0, -1.0, 1.0)


def _curvature_limit(op, E):
    """E held at <= 1 (beyond it the curve folds back) when the limits are applied."""
    return bk.minimum(E, 1.0) if op.limits else E


def _weighting(B, C, E, x, shift):
    """cos(C atan(B x − E (B x − atan(B x)))) / the same at x = shift (4.E51, 4.E59)."""
    def curve(value):
        bx = B * value
        return bk.cos(C * bk.arctan(bx - E * (bx - bk.arctan(bx))))
    return curve(x) / curve(shift)


def _operating_point(c: MFCoefficients, kappa, alpha, Fz, gamma, vx, pressure, limits,
                     low_speed):
    """Inputs after the low-speed model and the file's limits; df_z, dp_i (4.E1, 4.E2)."""
    op = SimpleNamespace()
    op.Fz_input = bk.maximum(Fz, 0.0)
    op.kappa_input = kappa
    op.vx = vx
    p = pressure
    op.smooth = 1.0
    if low_speed:
        speed = bk.abs_(vx)
        vxlow = c["VXLOW"]
        slow = speed <= vxlow
        op.smooth = bk.where(slow, 0.5 * (1.0 - bk.cos(math.pi * vx / vxlow)), 1.0)
        kappa = kappa * bk.where(slow, speed / vxlow, 1.0)
        speed_sum = speed + bk.abs_(bk.tan(alpha) * vx)
        alpha = alpha * bk.where(speed_sum < vxlow, speed_sum / vxlow, 1.0)
    op.kappa_output = kappa
    op.limits = limits
    Fz = op.Fz_input
    op.Fz_moment = Fz
    if limits:
        kappa = bk.clip(kappa, c["KPUMIN"], c["KPUMAX"])
        alpha = bk.clip(alpha, c["ALPMIN"], c["ALPMAX"])
        gamma = bk.clip(gamma, c["CAMMIN"], c["CAMMAX"])
        Fz = bk.minimum(Fz, c["FZMAX"])
        op.Fz_moment = bk.where(op.Fz_input > 0, bk.maximum(Fz, c["FZMIN"]), 0.0)
        if p is not None:
            p = bk.clip(p, c["PRESMIN"], c["PRESMAX"])
    op.kappa, op.alpha, op.gamma, op.Fz, op.pressure = kappa, alpha, gamma, Fz, p
    op.Fz0 = c["FNOMIN"]
    op.Fz0_scaled = c["LFZO"] * op.Fz0
    op.dfz = (Fz - op.Fz0_scaled) / op.Fz0_scaled
    nominal = c.nominal_pressure
    op.dpi = 0.0 * Fz if (p is None or nominal is None) else (p - nominal) / nominal
    # cos α' = V_cx / V_c' with V_cy = V_sy = tan α |V_cx| (4.E6, 4.E6a)
    contact_speed = bk.sqrt(vx * vx + (bk.tan(alpha) * bk.abs_(vx)) ** 2)
    op.cos_alpha_prime = vx / (contact_speed + EPSILON)
    return op


def _pure_longitudinal(c, op):
    """F_x0(κ) (4.E9–4.E18): returns (F_x0, μ_x, K_xκ)."""
    Fz, dfz, dpi = op.Fz, op.dfz, op.dpi
    Cx = c["PCX1"] * c["LCX"]
    mux = ((c["PDX1"] + c["PDX2"] * dfz) * (1 + c["PPX3"] * dpi + c["PPX4"] * dpi ** 2)
           * (1 - c["PDX3"] * op.gamma ** 2) * c["LMUX"])
    Dx = mux * Fz
    Kxk = (Fz * (c["PKX1"] + c["PKX2"] * dfz) * bk.exp(c["PKX3"] * dfz)
           * (1 + c["PPX1"] * dpi + c["PPX2"] * dpi ** 2) * c["LKX"])
    Bx = Kxk / (Cx * Dx + EPSILON * _sign_or_one(Dx))
    SHx = (c["PHX1"] + c["PHX2"] * dfz) * c["LHX"] * op.smooth
    SVx = Fz * (c["PVX1"] + c["PVX2"] * dfz) * c["LVX"] * c["LMUX"] * op.smooth
    kappa_x = op.kappa + SHx
    Ex = ((c["PEX1"] + c["PEX2"] * dfz + c["PEX3"] * dfz ** 2)
          * (1 - c["PEX4"] * bk.sign(kappa_x)) * c["LEX"])
    Ex = _curvature_limit(op, Ex)
    Fx0 = magic_formula_curve(kappa_x, Bx, Cx, Dx, Ex) + SVx
    Fx0 = bk.where(op.vx < 0, -Fx0, Fx0)
    return Fx0, bk.where(Fz > 0, mux, 0.0), Kxk


def _pure_lateral(c, op, gamma):
    """F_y0(α) at camber γ (4.E19–4.E30) and the factors M_z reuses."""
    Fz, dfz, dpi, Fz0s = op.Fz, op.dfz, op.dpi, op.Fz0_scaled
    out = SimpleNamespace()
    out.Kya = (c["PKY1"] * Fz0s * (1 + c["PPY1"] * dpi) * (1 - c["PKY3"] * bk.abs_(gamma))
               * bk.sin(c["PKY4"] * bk.arctan(
                   (Fz / Fz0s) / ((c["PKY2"] + c["PKY5"] * gamma ** 2) * (1 + c["PPY2"] * dpi))))
               * c["LKY"])
    SVyg = Fz * (c["PVY3"] + c["PVY4"] * dfz) * gamma * c["LKYC"] * c["LMUY"]
    sign_kya = _sign_or_one(out.Kya)
    if c.is_mf52:
        SHy = (c["PHY1"] + c["PHY2"] * dfz) * c["LHY"] + c["PHY3"] * gamma * c["LKYC"]
    else:
        Kyg0 = Fz * (c["PKY6"] + c["PKY7"] * dfz) * (1 + c["PPY5"] * dpi) * c["LKYC"]
        SHy = ((c["PHY1"] + c["PHY2"] * dfz) * c["LHY"]
               + (Kyg0 * gamma - SVyg) / (out.Kya + EPSILON * sign_kya))
    out.SHy = SHy * op.smooth
    out.SVy = (Fz * (c["PVY1"] + c["PVY2"] * dfz) * c["LVY"] * c["LMUY"] + SVyg) * op.smooth
    alpha_y = op.alpha + out.SHy
    out.Cy = c["PCY1"] * c["LCY"]
    muy = ((c["PDY1"] + c["PDY2"] * dfz) * (1 + c["PPY3"] * dpi + c["PPY4"] * dpi ** 2)
           * (1 - c["PDY3"] * gamma ** 2) * c["LMUY"])
    Dy = muy * Fz
    Ey = ((c["PEY1"] + c["PEY2"] * dfz)
          * (1 + c["PEY5"] * gamma ** 2 - (c["PEY3"] + c["PEY4"] * gamma) * _sign_or_one(alpha_y))
          * c["LEY"])
    Ey = _curvature_limit(op, Ey)
    out.By = out.Kya / (out.Cy * Dy + EPSILON * _sign_or_one(Dy))
    out.Fy0 = magic_formula_curve(alpha_y, out.By, out.Cy, Dy, Ey) + out.SVy
    out.muy = bk.where(Fz > 0, muy, 0.0)
    return out


def _kappa_induced_side_force(c, op, muy):
    """S_Vyκ (4.E66, 4.E67), faded at low speed."""
    DVyk = (muy * op.Fz * (c["RVY1"] + c["RVY2"] * op.dfz + c["RVY3"] * op.gamma)
            * bk.cos(bk.arctan(c["RVY4"] * op.alpha)))
    return DVyk * bk.sin(c["RVY5"] * bk.arctan(c["RVY6"] * op.kappa)) * c["LVYKA"] * op.smooth


def _lateral_weighting(c, op):
    """G_yκ, the reduction of F_y by κ (4.E59–4.E65)."""
    SHyk = c["RHY1"] + c["RHY2"] * op.dfz
    Eyk = _curvature_limit(op, c["REY1"] + c["REY2"] * op.dfz)
    Byk = ((c["RBY1"] + c["RBY4"] * op.gamma ** 2)
           * bk.cos(bk.arctan(c["RBY2"] * (op.alpha - c["RBY3"]))) * c["LYKA"])
    return _weighting(Byk, c["RCY1"], Eyk, op.kappa + SHyk, SHyk)


def _longitudinal_weighting(c, op):
    """G_xα, the reduction of F_x by α (4.E51–4.E57)."""
    Exa = _curvature_limit(op, c["REX1"] + c["REX2"] * op.dfz)
    SHxa = c["RHX1"]
    Bxa = ((c["RBX1"] + c["RBX3"] * op.gamma ** 2) * bk.cos(bk.arctan(c["RBX2"] * op.kappa))
           * c["LXAL"])
    return _weighting(Bxa, c["RCX1"], Exa, op.alpha + SHxa, SHxa)


def _overturning_moment(c, op, Fy):
    """M_x (Besselink's draft eq. 49); below FZMIN the load is taken as F_z³/FZMIN²."""
    R0, Fz0, gamma = c["UNLOADED_RADIUS"], op.Fz0, op.gamma
    fzmin = bk.safe_positive(c["FZMIN"])
    Fz = bk.where(op.Fz < c["FZMIN"], op.Fz * (op.Fz / fzmin) ** 2, op.Fz)
    return (R0 * Fz * c["LMX"] * (
        c["QSX1"] * c["LVMX"] - c["QSX2"] * gamma * (1 + c["PPMX1"] * op.dpi)
        - c["QSX12"] * gamma * bk.abs_(gamma) + c["QSX3"] * Fy / Fz0
        + c["QSX4"] * bk.cos(c["QSX5"] * bk.arctan((c["QSX6"] * Fz / Fz0) ** 2))
        * bk.sin(c["QSX7"] * gamma + c["QSX8"] * bk.arctan(c["QSX9"] * Fy / Fz0))
        + c["QSX10"] * bk.arctan(c["QSX11"] * Fz / Fz0) * gamma)
        + R0 * Fy * c["LMX"] * (c["QSX13"] + c["QSX14"] * bk.abs_(gamma)))


def _rolling_resistance_moment(c, op, Fx):
    """M_y (eq. A48; MF 5.2 manual), negative when rolling forward, with TNO's low-speed
    fade: between κ = −1 and VXLOW/|V_x| − 1 it is scaled by sin of a linear ramp from 0 to π/2,
    and it changes sign below −1 − VXLOW − (VXLOW/|V_x| − 1) (the wheel turning backwards)."""
    R0, Fz0, V0, vx = c["UNLOADED_RADIUS"], op.Fz0, c["LONGVL"], op.vx
    fzmin = bk.safe_positive(c["FZMIN"])
    Fz = bk.where(op.Fz_input < c["FZMIN"], op.Fz_input * op.Fz_input / fzmin, op.Fz_input)
    speed = vx / V0
    terms = (c["QSY1"] + c["QSY2"] * Fx / Fz0 + c["QSY3"] * bk.abs_(speed)
             + c["QSY4"] * speed ** 4)
    if c.is_mf52:
        My = -R0 * Fz * c["LMY"] * terms
    else:
        load_ratio = Fz / Fz0
        load_factor = bk.where(load_ratio > 0, bk.safe_positive(load_ratio) ** c["QSY7"],
                               0.0 if c["QSY7"] > 0 else 1.0)
        nominal = c.nominal_pressure
        pressure_factor = (1.0 if op.pressure is None or nominal is None
                           else (op.pressure / nominal) ** c["QSY8"])
        My = (-R0 * Fz0 * c["LMY"]
              * (terms + (c["QSY5"] + c["QSY6"] * load_ratio) * op.gamma ** 2)
              * load_factor * pressure_factor)
    My = bk.where(vx < 0, -My, My)
    kappa = op.kappa_input
    high = c["VXLOW"] / bk.safe_positive(bk.abs_(vx)) - 1.0
    low = -1.0 - c["VXLOW"] - high
    ramp = (math.pi / 2) * (kappa + 1.0) / bk.safe_positive(high + 1.0)
    My = bk.where(kappa >= low, bk.where(kappa <= high, My * bk.sin(ramp), My), My)
    My = bk.where(kappa < low, -My, My)
    return bk.where(vx == 0, 0.0, My)


def _aligning_moment(c, op, lateral, lateral_uncambered, Kxk, Fx, Fy, Gyk):
    """M_z = −t F_y' + M_zr + s F_x (4.E31–4.E48, 4.E71–4.E78, A54–A60); returns (M_z, t, M_zr)."""
    R0, Fz, dfz, dpi, gamma = c["UNLOADED_RADIUS"], op.Fz_moment, op.dfz, op.dpi, op.gamma
    SHt = c["QHZ1"] + c["QHZ2"] * dfz + (c["QHZ3"] + c["QHZ4"] * dfz) * gamma
    Kya_prime = lateral.Kya + EPSILON * _sign_or_one(lateral.Kya)
    alpha_r = op.alpha + lateral.SHy + lateral.SVy / Kya_prime
    alpha_t = op.alpha + SHt
    Dt = ((c["QDZ1"] + c["QDZ2"] * dfz) * (1 - c["PPZ1"] * dpi)
          * (1 + c["QDZ3"] * gamma + c["QDZ4"] * gamma ** 2)
          * Fz * (R0 / op.Fz0_scaled) * c["LTR"])
    Bt = ((c["QBZ1"] + c["QBZ2"] * dfz + c["QBZ3"] * dfz ** 2)
          * (1 + c["QBZ4"] * gamma + c["QBZ5"] * bk.abs_(gamma)) * c["LKY"] / c["LMUY"])
    Ct = c["QCZ1"]
    Et = ((c["QEZ1"] + c["QEZ2"] * dfz + c["QEZ3"] * dfz ** 2)
          * (1 + (c["QEZ4"] + c["QEZ5"] * gamma) * (2 / math.pi) * bk.arctan(Bt * Ct * alpha_t)))
    Et = _curvature_limit(op, Et)
    Dr = (Fz * R0 * ((c["QDZ6"] + c["QDZ7"] * dfz) * c["LRES"]
                     + ((c["QDZ8"] + c["QDZ9"] * dfz) * (1 + c["PPZ2"] * dpi)
                        + (c["QDZ10"] + c["QDZ11"] * dfz) * bk.abs_(gamma)) * gamma * c["LKZC"])
          * c["LMUY"] * bk.sign(op.vx) * bk.cos(op.alpha))
    Br = c["QBZ9"] * c["LKY"] / c["LMUY"] + c["QBZ10"] * lateral.By * lateral.Cy
    stiffness_ratio_sq = (Kxk / Kya_prime) ** 2 * op.kappa ** 2

    def equivalent(angle):
        # + ε²: the square root's derivative stays finite at zero slip (value change < 1e-18)
        return (bk.arctan(bk.sqrt(bk.tan(angle) ** 2 + stiffness_ratio_sq + _ROOT_EPSILON ** 2))
                * bk.sign(angle))

    alpha_r_eq, alpha_t_eq = equivalent(alpha_r), equivalent(alpha_t)
    s = R0 * (c["SSZ1"] + c["SSZ2"] * Fy / op.Fz0 + (c["SSZ3"] + c["SSZ4"] * dfz) * gamma) * c["LS"]
    Mzr = Dr * bk.cos(bk.arctan(Br * alpha_r_eq)) * op.smooth
    bt = Bt * alpha_t_eq
    t = (Dt * bk.cos(Ct * bk.arctan(bt - Et * (bt - bk.arctan(bt)))) * op.cos_alpha_prime
         * c["LFZO"] * op.smooth)
    if c.is_mf52:  # F'_y = F_y − S_Vyκ (Pacejka 2006, 4.E74): the same S_Vyκ as in F_y,
        # with the camber's μ_y; taking it at γ = 0 left a camber residue of S_Vyκ in M_z
        Mz = -t * Gyk * lateral.Fy0 + Mzr + s * Fx
    else:  # MF 6.x: F'_y = G_yκ F_y0 at γ = 0 (Pacejka 2012, 4.E74)
        Mz = -t * Gyk * lateral_uncambered.Fy0 + Mzr + s * Fx
    return Mz, t, Mzr


MOMENTS = ("Mx", "My", "Mz")
"""The moments :func:`steady_state` can compute."""


def steady_state(c: MFCoefficients, kappa, alpha, Fz, gamma=0.0, vx=None, pressure=None, *,
                 limits: bool = True, low_speed: bool = True, moments=MOMENTS) -> dict:
    """Steady-state forces and moments of a Magic Formula tyre in ISO-W axes.

    Parameters
    ----------
    c : MFCoefficients
        The tyre's coefficients (:func:`~vdc.tires.mf_coefficients.coefficients_from_tir`).
    kappa : array_like or casadi.SX
        Longitudinal slip κ = −V_sx/|V_x| [-] (−1: locked wheel).
    alpha : array_like or casadi.SX
        Slip angle [rad], ISO-W: positive α gives negative F_y.
    Fz : array_like or casadi.SX
        Vertical load [N] (<= 0: lifted off, zero forces).
    gamma : array_like or casadi.SX
        Inclination angle [rad].
    vx : array_like or casadi.SX, optional
        Forward speed of the wheel centre [m/s]; LONGVL when None.
    pressure : array_like or casadi.SX, optional
        Inflation pressure [Pa]; INFLPRES when None.
    limits : bool
        Clip the inputs to the file's ranges (and hold E <= 1).
    low_speed : bool
        Apply the low-speed model below VXLOW.
    moments : sequence of str
        The moments to compute, of :data:`MOMENTS` (they need UNLOADED_RADIUS).

    Returns
    -------
    dict
        Fx, Fy, Fz [N]; Mx, My, Mz [N m] (those asked for); kappa, alpha, gamma [-, rad, rad]
        as used after the limits; mux, muy [-]; Kxk [N], Kya [N/rad] (slip stiffnesses,
        K_yα < 0 in ISO-W); dfz, dpi [-] (the normalised load and pressure changes after the
        limits, 4.E2); t [m] (pneumatic trail) and Mzr [N m] (residual torque).
    """
    vx = c["LONGVL"] + 0.0 * Fz if vx is None else vx
    if pressure is None:
        pressure = c.inflation_pressure
    op = _operating_point(c, kappa, alpha, Fz, gamma, vx, pressure, limits, low_speed)
    Fx0, mux, Kxk = _pure_longitudinal(c, op)
    lateral = _pure_lateral(c, op, op.gamma)
    Gyk = _lateral_weighting(c, op)
    Fx = _longitudinal_weighting(c, op) * Fx0
    Fy = Gyk * lateral.Fy0 + _kappa_induced_side_force(c, op, lateral.muy)
    result = {"Fx": Fx, "Fy": Fy, "Fz": op.Fz_input, "kappa": op.kappa_output,
              "alpha": op.alpha, "gamma": op.gamma, "mux": mux, "muy": lateral.muy,
              "Kxk": Kxk, "Kya": lateral.Kya, "dfz": op.dfz, "dpi": op.dpi}
    if "Mz" in moments:
        uncambered = _pure_lateral(c, op, 0.0 * op.gamma)
        result["Mz"], result["t"], result["Mzr"] = _aligning_moment(
            c, op, lateral, uncambered, Kxk, Fx, Fy, Gyk)
    if "Mx" in moments:
        result["Mx"] = _overturning_moment(c, op, Fy)
    if "My" in moments:
        result["My"] = _rolling_resistance_moment(c, op, Fx)
    return result
