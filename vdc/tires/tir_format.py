"""Reader of TNO/ADAMS tyre property files (``.tir``): sections, values, units and FITTYP.

The format is line based::

    [SECTION]                      a section header
    NAME  =  value   $ comment     a numeric value, a 'quoted string' or nothing
    $ or ! at the start            a comment line
    {header}  and rows of numbers  a table (the [SHAPE] section of MF 5.2 files)

Everything after ``$`` on a value line is a comment. Names are case-insensitive (kept in upper
case). An empty value (``NAME =``) is read as missing, so that the coefficient's default
applies. An unquoted word (``MASS = kg``, found in published files) is kept as text: the reader
of the model (:func:`vdc.tires.load_tir`) refuses it where it needs a number and ignores it in
a parameter it does not use. The [UNITS] section gives the units of the file; every dimensional
parameter (lengths, forces, angles, pressures, stiffnesses, speeds, masses, inertias) is
converted to SI on reading, so a tyre read from a file in mm and kN gives the same numbers as
one in m and N. The Magic Formula coefficients themselves are dimensionless by definition and
are not converted (MF-Tyre/MF-Swift 6.2 Equation Manual, TNO, 2013, sec. 2).

FITTYP names the formula: 6 or 52 is MF 5.2, 61 is MF 6.1, 62 is MF 6.2. Any other value is an
error, as is a line that is neither of the forms above, a section header without its closing
bracket, a value before the first section, or a name given twice in one section. Each
:class:`~vdc.errors.TirFormatError` names the file, the line and the section.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

from vdc.errors import TirFormatError

__all__ = ["MF_VERSIONS", "TirFile", "read_tir"]

MF_VERSIONS = {6: "5.2", 52: "5.2", 61: "6.1", 62: "6.2"}
"""FITTYP value → Magic Formula version it selects."""

_UNIT_SCALES = {
    "LENGTH": {"meter": 1.0, "m": 1.0, "millimeter": 1e-3, "mm": 1e-3, "centimeter": 1e-2,
               "cm": 1e-2, "kilometer": 1e3, "km": 1e3, "inch": 0.0254, "in": 0.0254,
               "foot": 0.3048, "ft": 0.3048, "mile": 1609.344},
    "FORCE": {"newton": 1.0, "n": 1.0, "kilonewton": 1e3, "kn": 1e3,
              "kg_force": 9.80665, "pound_force": 4.4482216152605, "lbf": 4.4482216152605,
              "kpound_force": 4448.2216152605, "dyne": 1e-5, "ounce_force": 0.27801385095378},
    "ANGLE": {"radians": 1.0, "radian": 1.0, "rad": 1.0, "degrees": math.pi / 180.0,
              "degree": math.pi / 180.0, "deg": math.pi / 180.0},
    "MASS": {"kg": 1.0, "kilogram": 1.0, "gram": 1e-3, "g": 1e-3,
             "pound_mass": 0.45359237, "lbm": 0.45359237, "kpound_mass": 453.59237,
             "slug": 14.593902937, "ounce_mass": 0.028349523125},
    "TIME": {"second": 1.0, "sec": 1.0, "s": 1.0, "millisecond": 1e-3, "ms": 1e-3,
             "minute": 60.0, "min": 60.0, "hour": 3600.0, "h": 3600.0},
    "PRESSURE": {"pascal": 1.0, "pa": 1.0, "kpa": 1e3, "kilopascal": 1e3, "bar": 1e5,
                 "mpa": 1e6, "psi": 6894.757293168},
}
"""Factor from each unit a [UNITS] entry may name to SI (ADAMS unit names and abbreviations)."""

_LENGTH, _FORCE, _ANGLE, _MASS, _TIME = "LENGTH", "FORCE", "ANGLE", "MASS", "TIME"

_DIMENSIONS = {
    **dict.fromkeys(("UNLOADED_RADIUS", "WIDTH", "RIM_RADIUS", "RIM_WIDTH", "BOTTOM_OFFST",
                     "ROAD_INCREMENT", "MC_CONTOUR_A", "MC_CONTOUR_B", "ELLIPS_MAX_STEP",
                     "TRANSVERSAL_STIFFNESS_LENGTH"), {_LENGTH: 1}),
    **dict.fromkeys(("FNOMIN", "FZMIN", "FZMAX"), {_FORCE: 1}),
    **dict.fromkeys(("ALPMIN", "ALPMAX", "CAMMIN", "CAMMAX"), {_ANGLE: 1}),
    **dict.fromkeys(("LONGVL", "VXLOW"), {_LENGTH: 1, _TIME: -1}),
    **dict.fromkeys(("VERTICAL_STIFFNESS", "BOTTOM_STIFF", "LONGITUDINAL_STIFFNESS",
                     "LATERAL_STIFFNESS"), {_FORCE: 1, _LENGTH: -1}),
    "VERTICAL_DAMPING": {_FORCE: 1, _TIME: 1, _LENGTH: -1},
    "YAW_STIFFNESS": {_FORCE: 1, _LENGTH: 1, _ANGLE: -1},
    **dict.fromkeys(("INFLPRES", "NOMPRES", "PRESMIN", "PRESMAX"), {"PRESSURE": 1}),
    **dict.fromkeys(("MASS", "BELT_MASS"), {_MASS: 1}),
    **dict.fromkeys(("IXX", "IYY", "BELT_IXX", "BELT_IYY"), {_MASS: 1, _LENGTH: 2}),
    "GRAVITY": {_LENGTH: 1, _TIME: -2},
}
"""Parameters that carry a unit, as exponents of the [UNITS] base units (all others are
dimensionless). ``PRESSURE`` is the file's pressure unit, or FORCE/LENGTH² where none is given."""

_FILE_SECTIONS = ("MDI_HEADER", "UNITS")

PLAUSIBLE = {
    "FNOMIN": ("nominal load", 100.0, 1e5, "N"),
    "UNLOADED_RADIUS": ("unloaded radius", 0.1, 2.0, "m"),
    "WIDTH": ("tyre width", 0.03, 2.0, "m"),
    "RIM_RADIUS": ("rim radius", 0.05, 1.5, "m"),
    "VERTICAL_STIFFNESS": ("vertical stiffness", 1e4, 1e8, "N/m"),
    "LONGITUDINAL_STIFFNESS": ("longitudinal carcass stiffness", 1e3, 1e8, "N/m"),
    "LATERAL_STIFFNESS": ("lateral carcass stiffness", 1e3, 1e8, "N/m"),
    "LONGVL": ("reference speed", 0.5, 100.0, "m/s"),
    "NOMPRES": ("nominal pressure", 1e4, 2e6, "Pa"),
    "INFLPRES": ("inflation pressure", 1e4, 2e6, "Pa"),
}
"""Parameter → (meaning, low, high, SI unit): the range a road tyre's value lies in, checked
after the [UNITS] conversion, so that a value typed in another unit than the file declares
(FNOMIN = 4 meant as kN in a file of newtons; LENGTH = 'millimeter' on a file written in
metres, an unloaded radius of 0.39 mm) is refused instead of giving forces off by 1000."""

_HOME_SECTIONS = (
    (re.compile(r"^(P[CDEKHVPT]X|R[BCEH]X)\d+$"), "LONGITUDINAL_COEFFICIENTS"),
    (re.compile(r"^(P[CDEKHVPT]Y|R[BCEHV]Y)\d+$"), "LATERAL_COEFFICIENTS"),
    (re.compile(r"^(Q[BCDEHT]Z|PPZ|SSZ)\d+$"), "ALIGNING_COEFFICIENTS"),
    (re.compile(r"^(QSX|PPMX)\d+$"), "OVERTURNING_COEFFICIENTS"),
    (re.compile(r"^QSY\d+$"), "ROLLING_COEFFICIENTS"),
)
"""Coefficient families and the section each belongs to (TNO's layout, as every shipped and
reference file has it): a coefficient written in another section is a misplaced line."""

_SECTION = re.compile(r"^\[(?P<name>[A-Za-z0-9_]+)\]\s*(?:\$.*)?$")
_ASSIGNMENT = re.compile(r"^(?P<name>[A-Za-z][A-Za-z0-9_]*)\s*=\s*(?P<value>.*?)\s*$")
_QUOTED = re.compile(r"^'(?P<text>[^']*)'$")
_NUMBER = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)([eEdD][+-]?\d+)?$")


@dataclass(frozen=True)
class TirFile:
    """The contents of a ``.tir`` file, in SI units.

    Attributes
    ----------
    path : str
        Where it was read from.
    sections : dict
        Section name → {parameter name → value}; numbers are floats (in SI where the parameter
        has a unit), quoted strings and unquoted words are str, empty values are left out.
    tables : dict
        Section name → list of rows of floats, for sections holding a table (MF 5.2 [SHAPE]).
    lines : dict
        (section, parameter name) → line number where it was given, and (section, None) → the
        line of the section's header (for error messages).
    """

    path: str
    sections: dict = field(repr=False)
    tables: dict = field(default_factory=dict, repr=False)
    lines: dict = field(default_factory=dict, repr=False)

    @property
    def fittyp(self) -> int:
        """FITTYP of the [MODEL] section (6 or 52: MF 5.2, 61: MF 6.1, 62: MF 6.2)."""
        return int(self.sections["MODEL"]["FITTYP"])

    @property
    def version(self) -> str:
        """The Magic Formula version the file's FITTYP selects ("5.2", "6.1" or "6.2")."""
        return MF_VERSIONS[self.fittyp]

    def values(self) -> dict:
        """Every parameter of the model's sections in one mapping (the [MDI_HEADER] and
        [UNITS] sections describe the file, not the tyre, and are left out)."""
        merged = {}
        for name, entries in self.sections.items():
            if name not in _FILE_SECTIONS:
                merged.update(entries)
        return merged

    def line_of(self, name: str) -> int | None:
        """The line where parameter ``name`` was given, if it was.

        Parameters
        ----------
        name : str
            The parameter (TNO spelling).
        """
        return next((line for (_, key), line in self.lines.items() if key == name), None)

    def header_line(self, section: str) -> int | None:
        """The line of the ``[section]`` header, if the file has that section.

        Parameters
        ----------
        section : str
            The section, without brackets.
        """
        return self.lines.get((section, None))


def read_tir(path) -> TirFile:
    """Read a TNO/ADAMS ``.tir`` tyre property file.

    Parameters
    ----------
    path : str or os.PathLike
        The file.

    Returns
    -------
    TirFile
        Its sections in SI units, with FITTYP checked.

    Raises
    ------
    TirFormatError
        A malformed line, a truncated section header, a name given twice in a section, an
        unknown unit, a missing or unknown FITTYP; naming file, line and section.
    """
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8", errors="replace")
    except OSError as error:
        raise TirFormatError(f"cannot read the tyre property file: {error.strerror}",
                             file=str(path)) from None
    raw_sections, tables, lines = _parse(text.splitlines(), str(path))
    _check_sections(raw_sections, lines, str(path))
    scales = _unit_scales(raw_sections.get("UNITS", {}), lines, str(path))
    sections = {
        name: {key: _to_si(key, value, scales) for key, value in entries.items()}
        for name, entries in raw_sections.items()
    }
    tir = TirFile(str(path), sections, tables, lines)
    _check_fittyp(tir)
    _check_plausible(tir, raw_sections)
    return tir


def _check_sections(sections, lines, path) -> None:
    """Every coefficient of a known family in its own section, and no name in two model
    sections (the second would replace the first without a word)."""
    seen = {}
    for section, entries in sections.items():
        if section in _FILE_SECTIONS:
            continue
        for name in entries:
            home = next((home for pattern, home in _HOME_SECTIONS if pattern.match(name)), None)
            if home is not None and section != home:
                raise TirFormatError(f"{name} belongs to the [{home}] section, not "
                                     f"[{section}]", file=path, line=lines[section, name],
                                     section=section)
            if name in seen:
                raise TirFormatError(f"{name} is given in [{seen[name]}] (line "
                                     f"{lines[seen[name], name]}) and again here",
                                     file=path, line=lines[section, name], section=section)
            seen[name] = section


def _check_plausible(tir: TirFile, raw_sections) -> None:
    """Every number finite, and the dimensions, loads and stiffnesses in a road tyre's range."""
    for section, entries in tir.sections.items():
        for name, value in entries.items():
            if isinstance(value, float) and not math.isfinite(value):
                raise TirFormatError(f"{name} = {value} is not a finite number", file=tir.path,
                                     line=tir.lines.get((section, name)), section=section)
            if name not in PLAUSIBLE or isinstance(value, str) or value is None:
                continue
            meaning, low, high, unit = PLAUSIBLE[name]
            if not low <= value <= high:
                written = raw_sections[section][name]
                raise TirFormatError(
                    f"{name} = {written:g} is {value:g} {unit} in the file's [UNITS], "
                    f"implausible for a tyre's {meaning} (expected {low:g} to {high:g} {unit});"
                    f" is it written in the units the file declares?", file=tir.path,
                    line=tir.lines.get((section, name)), section=section)


def _parse(lines, path):
    sections, tables, where = {}, {}, {}
    section = None
    for number, raw in enumerate(lines, start=1):
        line = raw.strip()
        if not line or line[0] in "$!":
            continue
        if line.startswith("["):
            match = _SECTION.match(line)
            if match is None:
                raise TirFormatError(f"truncated section header {line!r}: expected [NAME]",
                                     file=path, line=number, section=section)
            section = match["name"].upper()
            sections.setdefault(section, {})
            where.setdefault((section, None), number)
            continue
        if section is None:
            raise TirFormatError(f"{line!r} comes before the first [SECTION] header",
                                 file=path, line=number)
        if line.startswith("{"):
            tables.setdefault(section, [])
            continue
        assignment = _ASSIGNMENT.match(_without_comment(line))
        if assignment is None:
            tables.setdefault(section, []).append(_table_row(line, path, number, section))
            continue
        name = assignment["name"].upper()
        if name in sections[section]:
            raise TirFormatError(f"{name} is given twice in one section (first on line "
                                 f"{where[section, name]})", file=path, line=number,
                                 section=section)
        value = _value(assignment["value"])
        if value is not None:
            sections[section][name] = value
            where[section, name] = number
    return sections, tables, where


def _without_comment(line: str) -> str:
    """The line up to its ``$`` comment (a ``$`` inside a 'quoted string' is text)."""
    quoted = False
    for position, character in enumerate(line):
        if character == "'":
            quoted = not quoted
        elif character == "$" and not quoted:
            return line[:position].strip()
    return line.strip()


def _value(text):
    """A float, the text of a quoted string or unquoted word, or None for an empty value."""
    if text == "":
        return None
    quoted = _QUOTED.match(text)
    if quoted is not None:
        return quoted["text"].strip()
    if _NUMBER.match(text) is None:
        return text
    return float(text.replace("d", "e").replace("D", "e"))


def _table_row(line, path, number, section):
    try:
        return [float(item) for item in _without_comment(line).split()]
    except ValueError:
        raise TirFormatError(f"expected NAME = value or a row of numbers; got {line!r}",
                             file=path, line=number, section=section) from None


def _unit_scales(units, lines, path):
    scales = {}
    for quantity, choices in _UNIT_SCALES.items():
        if quantity not in units:
            continue
        unit = str(units[quantity]).lower()
        if unit not in choices:
            raise TirFormatError(
                f"unknown {quantity} unit {units[quantity]!r}; known: {', '.join(choices)}",
                file=path, line=lines.get(("UNITS", quantity)), section="UNITS")
        scales[quantity] = choices[unit]
    scales.setdefault("PRESSURE",
                      scales.get(_FORCE, 1.0) / scales.get(_LENGTH, 1.0) ** 2)
    return scales


def _to_si(name, value, scales):
    dimension = _DIMENSIONS.get(name)
    if dimension is None or isinstance(value, str):
        return value
    factor = 1.0
    for quantity, exponent in dimension.items():
        factor *= scales.get(quantity, 1.0) ** exponent
    return value * factor


def _check_fittyp(tir: TirFile) -> None:
    model = tir.sections.get("MODEL", {})
    if "FITTYP" not in model:
        raise TirFormatError("FITTYP is missing: expected it in the [MODEL] section",
                             file=tir.path, section="MODEL")
    fittyp = model["FITTYP"]
    if isinstance(fittyp, str) or fittyp not in MF_VERSIONS:
        raise TirFormatError(
            f"unknown FITTYP {fittyp!r}: expected 6 or 52 (MF 5.2), 61 (MF 6.1) or 62 (MF 6.2)",
            file=tir.path, line=tir.line_of("FITTYP"), section="MODEL")
