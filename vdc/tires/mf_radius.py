"""Radii of a Magic Formula tyre: free, effective rolling and loaded (MF 6.1 / 6.2 vertical model).

- Free radius growing with spin: R_Ω = R0 (Q_RE0 + Q_V1 (Ω R0 / V0)²).
- Effective rolling radius:
  R_e = R_Ω − (F_z0 / C_z) (D_reff atan(B_reff F_z/F_z0) + F_reff F_z/F_z0),
  with C_z = C_z0 (1 + PFZ1 dp_i) and the spin Ω = (1 + κ) V_x / R_e found by fixed-point
  iteration from R_e = 0.965 R0 (a few steps: R_e depends on Ω only through Q_V1).
- Loaded radius R_l = R_Ω − ρ_z with the deflection ρ_z of the load:
  MF 6.1: F_z = (Q_FZ1 ρ/R0 + Q_FZ2 (ρ/R0)²) f_corr F_z0, a quadratic in ρ solved in closed form
  (linear when Q_FZ2 = 0), f_corr = (1 + Q_V2 (R0/V0)|Ω| − (Q_FCX F_x/F_z0)² − (Q_FCY F_y/F_z0)²)
  (1 + PFZ1 dp_i) and Q_FZ1 = √((C_z0 R0/F_z0)² − 4 Q_FZ2);
  MF 6.2 (and 5.2 files, as MFeval treats them): the 6.2 load law with the camber deflection
  and the F_y − S_fyγ term, solved for R_l by bisection on [0, R_Ω] (monotone in R_l).

MFeval 4.3 reports ρ_z = 0 and R_l = R0 for a 6.1 file with Q_FZ2 = 0 (its quadratic formula
divides 0 by 0 there); this module takes the linear root, ρ_z = F_z R0 / (Q_FZ1 f_corr F_z0).

References
----------
I. J. M. Besselink, A. J. C. Schmeitz, H. B. Pacejka, Vehicle System Dynamics 48 (S1), 2010,
eqs. 1–7; MF-Tyre/MF-Swift 6.2 Equation Manual, TNO, 2013, sec. 2.2; Pacejka (2012) eq. A3.3.
"""

from __future__ import annotations

from vdc import backend as bk
from vdc.tires.mf_coefficients import MFCoefficients

__all__ = ["effective_rolling_radius", "loaded_radius"]

_RADIUS_ITERATIONS = 8
"""Fixed-point steps of Ω ↔ R_e (the change after 8 steps is below 1e-15 m for Q_V1 <= 1e-3)."""
_BISECTION_STEPS = 50
"""Halvings of [0, R_Ω] for the MF 6.2 loaded radius (R_Ω / 2⁵⁰ < 1e-15 m)."""


def _free_radius(c, omega):
    return c["UNLOADED_RADIUS"] * (c["Q_RE0"] + c["Q_V1"] * (omega * c["UNLOADED_RADIUS"]
                                                              / c["LONGVL"]) ** 2)


def effective_rolling_radius(c: MFCoefficients, kappa, Fz, vx, dpi=0.0):
    """(R_e [m], Ω [rad/s], R_Ω [m]) at slip κ, load F_z [N], speed V_x [m/s] and pressure
    change dp_i [-] (the ``dpi`` of :func:`~vdc.tires.mf_steady_state.steady_state`).

    Parameters
    ----------
    c : MFCoefficients
        The coefficients.
    kappa : float or casadi.SX
        κ [-].
    Fz : float or casadi.SX
        F_z [N].
    vx : float or casadi.SX
        V_x [m/s].
    dpi : float or casadi.SX
        Pressure change dp_i [-].
    """
    vertical_stiffness = c["VERTICAL_STIFFNESS"] * (1 + c["PFZ1"] * dpi)
    load_ratio = bk.maximum(Fz, 0.0) / c["FNOMIN"]
    compression = (c["FNOMIN"] / vertical_stiffness) * (
        c["DREFF"] * bk.arctan(c["BREFF"] * load_ratio) + c["FREFF"] * load_ratio)
    radius = 0.965 * c["UNLOADED_RADIUS"] + 0.0 * Fz
    for _ in range(_RADIUS_ITERATIONS):
        omega = (1 + kappa) * vx / radius
        free = _free_radius(c, omega)
        radius = free - compression
    omega = (1 + kappa) * vx / radius
    return radius, omega, _free_radius(c, omega)


def loaded_radius(c: MFCoefficients, Fz, Fx, Fy, gamma, omega, free_radius, dpi=0.0):
    """(R_l [m], ρ_z [m]): loaded radius and vertical deflection under load F_z [N] and
    pressure change dp_i [-].

    Parameters
    ----------
    c : MFCoefficients
        The coefficients.
    Fz : float or casadi.SX
        F_z [N].
    Fx, Fy : float or casadi.SX
        Forces [N].
    gamma : float or casadi.SX
        Camber γ [rad].
    omega : float or casadi.SX
        Spin rate Ω [rad/s].
    free_radius : float or casadi.SX
        R_Ω [m].
    dpi : float or casadi.SX
        Pressure change dp_i [-].
    """
    R0, Fz0 = c["UNLOADED_RADIUS"], c["FNOMIN"]
    q_fz1 = ((c["VERTICAL_STIFFNESS"] * R0 / Fz0) ** 2 - 4 * c["Q_FZ2"]) ** 0.5
    load = bk.maximum(Fz, 0.0)
    if c.fittyp == 61:
        correction = ((1 + c["Q_V2"] * (R0 / c["LONGVL"]) * bk.abs_(omega)
                       - (c["Q_FCX"] * Fx / Fz0) ** 2 - (c["Q_FCY"] * Fy / Fz0) ** 2)
                      * (1 + c["PFZ1"] * dpi))
        target = load / (correction * Fz0)
        if c["Q_FZ2"] == 0:
            relative = target / q_fz1
        else:
            relative = (-q_fz1 + bk.sqrt(q_fz1 ** 2 + 4 * c["Q_FZ2"] * target)) / (2 * c["Q_FZ2"])
        deflection = bk.maximum(relative * R0, 0.0)
        return bk.maximum(free_radius - deflection, 0.0), deflection
    lower, upper = 0.0 * load, free_radius + 0.0 * load
    for _ in range(_BISECTION_STEPS):
        middle = 0.5 * (lower + upper)
        too_high = _load_mf62(c, q_fz1, middle, Fx, Fy, gamma, omega, free_radius, dpi) > load
        lower = bk.where(too_high, middle, lower)
        upper = bk.where(too_high, upper, middle)
    radius = 0.5 * (lower + upper)
    return radius, _deflection_mf62(c, radius, gamma, free_radius)


def _deflection_mf62(c, radius, gamma, free_radius):
    """ρ_z = ρ_zfr + ρ_zγ: free-rolling deflection plus the camber deflection (6.2 manual)."""
    free_rolling = bk.maximum(free_radius - radius, 0.0)
    tread_width = (1.075 - 0.5 * c.get("ASPECT_RATIO", 0.0)) * c.get("WIDTH", 0.0)
    numerator = c["Q_CAM1"] * radius + c["Q_CAM2"] * radius ** 2
    denominator = c["Q_CAM1"] * free_radius + c["Q_CAM2"] * free_radius ** 2
    if c["Q_CAM1"] == 0 and c["Q_CAM2"] == 0:
        camber = 0.0 * radius
    else:
        camber = (numerator / denominator) ** 2 * (tread_width / 8) * bk.abs_(bk.tan(gamma))
    camber = camber - c["Q_CAM3"] * free_rolling * bk.abs_(gamma)
    return bk.maximum(free_rolling + camber, 0.0)


def _load_mf62(c, q_fz1, radius, Fx, Fy, gamma, omega, free_radius, dpi):
    """F_z at loaded radius R_l by the MF 6.2 vertical model [N]."""
    R0, Fz0 = c["UNLOADED_RADIUS"], c["FNOMIN"]
    ratio = radius / free_radius
    camber_force = (c["Q_FYS1"] + c["Q_FYS2"] * ratio + c["Q_FYS3"] * ratio ** 2) * gamma
    deflection = _deflection_mf62(c, radius, gamma, free_radius)
    correction = ((1 + c["Q_V2"] * (R0 / c["LONGVL"]) * bk.abs_(omega)
                   - (c["Q_FCX"] * Fx / Fz0) ** 2
                   - ((deflection / R0) ** c["Q_FCY2"] * c["Q_FCY"] * (Fy - camber_force)
                      / Fz0) ** 2)
                  * (1 + c["PFZ1"] * dpi))
    relative = deflection / R0
    return correction * (q_fz1 * relative + c["Q_FZ2"] * relative ** 2) * Fz0
