"""The coefficients of a Magic Formula 5.2 / 6.1 / 6.2 tyre, read from a ``.tir`` file.

A coefficient the file does not give takes the value for which its term vanishes: 1 for the
scaling factors (``L*``) and the free-radius ratio Q_RE0, 2 for PKY4 (the fixed exponent of
MF 5.2, where the coefficient does not exist), 0 for every other formula coefficient. The
input ranges default to unbounded, the low-speed limit VXLOW to 1 m/s and the reference speed
LONGVL to 16.7 m/s (60 km/h: the TNO measurement speed). The coefficients without which the
formula has no curve are required: the nominal load FNOMIN, the shape, peak and slip-stiffness
coefficients of F_x and F_y (PCX1, PDX1, PKX1, PCY1, PDY1, PKY1) and the load of peak cornering
stiffness PKY2. The moments also need the free radius UNLOADED_RADIUS; a file without it (a
force-only fit) loads, and asking it for a moment is an error.

References
----------
H. B. Pacejka, Tire and Vehicle Dynamics, 3rd ed., Butterworth-Heinemann, 2012, sec. 4.3.2
and appendix 3 (parameter list); MF-Tyre/MF-Swift 6.2 Equation Manual, TNO, 2013.
"""

from __future__ import annotations

import math

from vdc.errors import TirFormatError
from vdc.tires.tir_format import TirFile

__all__ = ["REQUIRED", "MFCoefficients", "coefficients_from_tir"]

_SCALING = ("LFZO", "LCX", "LMUX", "LEX", "LKX", "LHX", "LVX", "LCY", "LMUY", "LEY", "LKY",
            "LHY", "LVY", "LTR", "LRES", "LXAL", "LYKA", "LVYKA", "LS", "LKYC", "LKZC", "LVMX",
            "LMX", "LMY", "LSGKP", "LSGAL")

_FORMULA = (
    # longitudinal force
    "PCX1", "PDX1", "PDX2", "PDX3", "PEX1", "PEX2", "PEX3", "PEX4", "PKX1", "PKX2", "PKX3",
    "PHX1", "PHX2", "PVX1", "PVX2", "PPX1", "PPX2", "PPX3", "PPX4",
    "RBX1", "RBX2", "RBX3", "RCX1", "REX1", "REX2", "RHX1",
    # lateral force
    "PCY1", "PDY1", "PDY2", "PDY3", "PEY1", "PEY2", "PEY3", "PEY4", "PEY5", "PKY1", "PKY2",
    "PKY3", "PKY5", "PKY6", "PKY7", "PHY1", "PHY2", "PHY3", "PVY1", "PVY2", "PVY3", "PVY4",
    "PPY1", "PPY2", "PPY3", "PPY4", "PPY5",
    "RBY1", "RBY2", "RBY3", "RBY4", "RCY1", "REY1", "REY2", "RHY1", "RHY2",
    "RVY1", "RVY2", "RVY3", "RVY4", "RVY5", "RVY6",
    # aligning moment
    "QBZ1", "QBZ2", "QBZ3", "QBZ4", "QBZ5", "QBZ9", "QBZ10", "QCZ1", "QDZ1", "QDZ2", "QDZ3",
    "QDZ4", "QDZ6", "QDZ7", "QDZ8", "QDZ9", "QDZ10", "QDZ11", "QEZ1", "QEZ2", "QEZ3", "QEZ4",
    "QEZ5", "QHZ1", "QHZ2", "QHZ3", "QHZ4", "PPZ1", "PPZ2", "SSZ1", "SSZ2", "SSZ3", "SSZ4",
    # overturning and rolling-resistance moments
    "QSX1", "QSX2", "QSX3", "QSX4", "QSX5", "QSX6", "QSX7", "QSX8", "QSX9", "QSX10", "QSX11",
    "QSX12", "QSX13", "QSX14", "PPMX1",
    "QSY1", "QSY2", "QSY3", "QSY4", "QSY5", "QSY6", "QSY7", "QSY8",
    # vertical model: effective rolling radius and loaded radius
    "Q_V1", "Q_V2", "Q_FZ2", "Q_FCX", "Q_FCY", "Q_FCY2", "PFZ1", "BREFF", "DREFF", "FREFF",
    "Q_CAM1", "Q_CAM2", "Q_CAM3", "Q_FYS1", "Q_FYS2", "Q_FYS3",
    # contact patch and relaxation lengths
    "Q_RA1", "Q_RA2", "Q_RB1", "Q_RB2", "Q_A1", "Q_A2",
    "PCFX1", "PCFX2", "PCFX3", "PCFY1", "PCFY2", "PCFY3", "PTX1", "PTX2", "PTX3", "PTY1", "PTY2",
)

_DEFAULTS = {
    **dict.fromkeys(_SCALING, 1.0),
    **dict.fromkeys(_FORMULA, 0.0),
    "PKY4": 2.0,
    "Q_RE0": 1.0,
    "LONGVL": 16.7,
    "VXLOW": 1.0,
    "FZMIN": 0.0,
    "FZMAX": math.inf,
    "KPUMIN": -math.inf,
    "KPUMAX": math.inf,
    "ALPMIN": -math.inf,
    "ALPMAX": math.inf,
    "CAMMIN": -math.inf,
    "CAMMAX": math.inf,
    "PRESMIN": 0.0,
    "PRESMAX": math.inf,
}
"""Value of each optional coefficient the file does not give (its term then vanishes)."""

REQUIRED = ("FNOMIN", "PCX1", "PDX1", "PKX1", "PCY1", "PDY1", "PKY1", "PKY2")
"""Coefficients without which the Magic Formula has no force curve."""

_POSITIVE = ("FNOMIN", "LFZO", "LONGVL", "VXLOW", "UNLOADED_RADIUS", "NOMPRES",
             "VERTICAL_STIFFNESS")
"""Coefficients that divide: each must be > 0 where given."""

_OPTIONAL_NUMBERS = ("UNLOADED_RADIUS", "NOMPRES", "INFLPRES", "VERTICAL_STIFFNESS", "WIDTH",
                     "ASPECT_RATIO", "RIM_RADIUS", "BOTTOM_OFFST", "LONGITUDINAL_STIFFNESS",
                     "LATERAL_STIFFNESS")
"""Physical values used where the file gives them (no default stands in for them)."""

_SECTION_OF = {
    "FNOMIN": "VERTICAL", "UNLOADED_RADIUS": "DIMENSION", "PKY2": "LATERAL_COEFFICIENTS",
    **dict.fromkeys(("PCX1", "PDX1", "PKX1"), "LONGITUDINAL_COEFFICIENTS"),
    **dict.fromkeys(("PCY1", "PDY1", "PKY1"), "LATERAL_COEFFICIENTS"),
}


class MFCoefficients(dict):
    """Coefficient name (TNO spelling, upper case) → value, SI units, every optional one filled.

    Parameters
    ----------
    values : dict
        Coefficient name → value.
    fittyp : int
        The file's FITTYP (52, 61 or 62: MF 5.2, 6.1, 6.2).
    source : str
        The file.
    tyre_side : str
        ``"left"`` or ``"right"``.

    Attributes
    ----------
    fittyp : int
        6 or 52 (MF 5.2), 61 (MF 6.1) or 62 (MF 6.2).
    source : str
        The file they were read from.
    tyre_side : str
        "left", "right" or "symmetric": the TYRESIDE the file was fitted for ("left" when
        not given, as TNO's default).

    """

    def __init__(self, values: dict, *, fittyp: int, source: str, tyre_side: str) -> None:
        super().__init__(values)
        self.fittyp, self.source, self.tyre_side = fittyp, source, tyre_side

    @property
    def is_mf52(self) -> bool:
        """True for an MF 5.2 file (FITTYP 6 or 52), whose SHy, M_z and M_y differ."""
        return self.fittyp in (6, 52)

    @property
    def nominal_pressure(self) -> float | None:
        """NOMPRES [Pa], or None for a file without pressure dependence (MF 5.2)."""
        return self.get("NOMPRES")

    @property
    def inflation_pressure(self) -> float | None:
        """INFLPRES [Pa] (NOMPRES where only that is given), or None."""
        return self.get("INFLPRES", self.get("NOMPRES"))


def coefficients_from_tir(tir: TirFile) -> MFCoefficients:
    """The Magic Formula coefficients of a read ``.tir`` file, with defaults filled in.

    Parameters
    ----------
    tir : TirFile
        The read file.

    Raises
    ------
    TirFormatError
        A required coefficient missing, or a coefficient the formula uses given as text or
        out of its range (naming file, line and section).

    """
    given = tir.values()
    values = {}
    for name in (*_DEFAULTS, *REQUIRED, *_OPTIONAL_NUMBERS):
        if name not in given:
            continue
        value = given[name]
        if isinstance(value, str):
            raise TirFormatError(f"{name} = {value!r} is not a number", file=tir.path,
                                 line=tir.line_of(name), section=_section(tir, name))
        values[name] = value
    missing = [name for name in REQUIRED if name not in values]
    if missing:
        name = missing[0]
        section = _SECTION_OF[name]
        line = tir.header_line(section)
        place = (f"from the [{section}] section that starts here" if line is not None
                 else f"(the file has no [{section}] section)")
        raise TirFormatError(
            f"required coefficient {name} is missing {place}; the Magic Formula needs "
            f"{', '.join(REQUIRED)}", file=tir.path, line=line, section=section)
    for name in _POSITIVE:
        if name in values and not values[name] > 0:
            raise TirFormatError(f"{name} must be > 0; got {values[name]!r}", file=tir.path,
                                 line=tir.line_of(name), section=_section(tir, name))
    for name, default in _DEFAULTS.items():
        values.setdefault(name, default)
    side = str(given.get("TYRESIDE", "left")).strip().lower()
    if side not in ("left", "right", "symmetric"):
        raise TirFormatError(f"TYRESIDE {given['TYRESIDE']!r}: expected 'LEFT', 'RIGHT' or "
                             "'SYMMETRIC'",
                             file=tir.path, line=tir.line_of("TYRESIDE"), section="MODEL")
    return MFCoefficients(values, fittyp=tir.fittyp, source=tir.path, tyre_side=side)


def _section(tir: TirFile, name: str) -> str | None:
    return next((section for (section, key) in tir.lines if key == name),
                _SECTION_OF.get(name))
