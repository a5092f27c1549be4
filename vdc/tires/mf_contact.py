"""Contact patch of a Magic Formula tyre: half length a and half width b under load.

MF 6.1 / 6.2 (Besselink et al. 2010, eqs. 9, 10), with the pressure-corrected vertical stiffness
C_z = C_z0 (1 + PFZ1 dp_i) and ρ = F_z / (C_z R0):

    a = R0 (Q_RA2 ρ + Q_RA1 √ρ),    b = w (Q_RB2 ρ + Q_RB1 ρ^(1/3)).

When the approximate loaded radius R0 − F_z/C_z reaches the rim plus BOTTOM_OFFST the load is
held at the bottoming load (R0 − R_rim − BOTTOM_OFFST) C_z (as MFeval does). MF 5.2 (TNO
equation manual): a = R0 (Q_A2 F_z/F_z0 + Q_A1 √(F_z/F_z0)), b = w/2, given Q_A1 or Q_A2.
"""

from __future__ import annotations

from vdc import backend as bk
from vdc.tires.mf_coefficients import MFCoefficients

__all__ = ["contact_patch", "has_contact_patch"]


def has_contact_patch(c: MFCoefficients) -> bool:
    """True when the file gives what the contact patch needs (radius, width and its law).

    Parameters
    ----------
    c : MFCoefficients
        The coefficients.
    """
    needed = all(name in c for name in ("UNLOADED_RADIUS", "WIDTH", "VERTICAL_STIFFNESS"))
    law = ("Q_A1", "Q_A2") if c.is_mf52 else ("Q_RA1", "Q_RA2")
    return needed and any(c[name] != 0 for name in law)


def contact_patch(c: MFCoefficients, Fz, dpi):
    """(2a, 2b): contact length and width [m] at load F_z [N] and pressure change dp_i [-].

    Parameters
    ----------
    c : MFCoefficients
        The coefficients.
    Fz : float or casadi.SX
        F_z [N].
    dpi : float or casadi.SX
        Pressure change dp_i [-].
    """
    R0, width = c["UNLOADED_RADIUS"], c["WIDTH"]
    load = bk.maximum(Fz, 0.0)
    if c.is_mf52:
        ratio = load / c["FNOMIN"]
        return 2 * R0 * (c["Q_A2"] * ratio + c["Q_A1"] * bk.sqrt(ratio)), width + 0.0 * load
    stiffness = c["VERTICAL_STIFFNESS"] * (1 + c["PFZ1"] * dpi)
    if "RIM_RADIUS" in c:
        bottoming = (R0 - c["RIM_RADIUS"] - c.get("BOTTOM_OFFST", 0.0)) * stiffness
        load = bk.minimum(load, bottoming)
    relative = load / (stiffness * R0)
    half_length = R0 * (c["Q_RA2"] * relative + c["Q_RA1"] * bk.sqrt(relative))
    half_width = width * (c["Q_RB2"] * relative + c["Q_RB1"] * relative ** (1 / 3))
    return 2 * half_length, 2 * half_width
