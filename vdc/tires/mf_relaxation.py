"""Relaxation lengths of a Magic Formula tyre: the distances over which its forces build up.

MF 6.1 / 6.2 (Besselink et al. 2010, eqs. 17–19): the carcass stiffnesses
C_x = c_x0 (1 + PCFX1 df_z + PCFX2 df_z²)(1 + PCFX3 dp_i) and C_y likewise (PCFY*), and
σ_κ = |K_xκ / C_x|, σ_α = |K_yα / C_y|. MF 5.2 (TNO equation manual):
σ_κ = (PTX1 + PTX2 df_z) e^(−PTX3 df_z) λ_σκ R0 F_z/F_z0 and
σ_α = PTY1 sin(2 atan(F_z / (PTY2 F_z0'))) (1 − PKY3 |γ|) R0 λ_Fz0 λ_σα.
These are the lengths a first-order transient tyre (τ = σ / V_x) needs.
"""

from __future__ import annotations

from vdc import backend as bk
from vdc.tires.mf_coefficients import MFCoefficients

__all__ = ["relaxation_lengths"]


def relaxation_lengths(c: MFCoefficients, Fz, gamma, dfz, dpi, Kxk, Kya) -> dict:
    """What the file gives of ``Cx``, ``Cy`` [N/m] (carcass stiffnesses) and ``sigmax``,
    ``sigmay`` [m] (relaxation lengths) at load F_z [N], camber γ [rad], df_z, dp_i [-] and the
    slip stiffnesses K_xκ [N], K_yα [N/rad].

    Parameters
    ----------
    c : MFCoefficients
        The coefficients.
    Fz : float or casadi.SX
        F_z [N].
    gamma : float or casadi.SX
        Camber γ [rad].
    dfz : float or casadi.SX
        Normalised load change df_z [-].
    dpi : float or casadi.SX
        Pressure change dp_i [-].
    Kxk : float or casadi.SX
        K_xκ [N].
    Kya : float or casadi.SX
        K_yα [N/rad].
    """
    out = {}
    if c.is_mf52:
        if c["PTX1"] != 0 and "UNLOADED_RADIUS" in c:
            out["sigmax"] = ((c["PTX1"] + c["PTX2"] * dfz) * bk.exp(-c["PTX3"] * dfz)
                             * c["LSGKP"] * c["UNLOADED_RADIUS"] * Fz / c["FNOMIN"])
        if c["PTY1"] != 0 and c["PTY2"] != 0 and "UNLOADED_RADIUS" in c:
            nominal = c["PTY2"] * c["LFZO"] * c["FNOMIN"]
            out["sigmay"] = (c["PTY1"] * bk.sin(2 * bk.arctan(Fz / nominal))
                             * (1 - c["PKY3"] * bk.abs_(gamma)) * c["UNLOADED_RADIUS"]
                             * c["LFZO"] * c["LSGAL"])
        return out
    for axis, stiffness, slope in (("x", "LONGITUDINAL_STIFFNESS", Kxk),
                                   ("y", "LATERAL_STIFFNESS", Kya)):
        if stiffness not in c:
            continue
        carcass = (c[stiffness] * (1 + c[f"PCF{axis.upper()}1"] * dfz
                                   + c[f"PCF{axis.upper()}2"] * dfz ** 2)
                   * (1 + c[f"PCF{axis.upper()}3"] * dpi))
        out[f"C{axis}"] = carcass
        out[f"sigma{axis}"] = bk.abs_(slope / carcass)
    return out
