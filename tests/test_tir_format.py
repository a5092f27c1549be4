"""Reading .tir files: every published reference file loads (MFeval's samples, shipped with vdc,
and the FSAE fits of tests/data/tir); units are applied; each malformed file raises a
TirFormatError naming file, line and section."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from vdc.errors import TirFormatError
from vdc.tires import builtin_tir_files, load_tir
from vdc.tires.tir_format import read_tir

DATA = Path(__file__).parent / "data" / "tir"
SHIPPED = builtin_tir_files()
PACEJKA = SHIPPED["PacejkaBook_Defaults"]
FILES = sorted([*SHIPPED.values(), *DATA.glob("*.tir")])
EXPECTED_VERSIONS = {
    "FSAE_Defaults": "6.1", "MagicFormula52_Parameters": "5.2",
    "MagicFormula61_Parameters": "6.1", "MagicFormula62_Parameters": "6.2",
    "PacejkaBook_Defaults": "6.1", "NUS_LTS_HoosierR20": "6.1",
    "NUS_LTS_Hoosier_20.5_6_13_R25B": "6.1", "teasit_ttc_obfuscated_mf61": "6.1",
    "teasit_ttc_obfuscated_v52": "5.2",
}


def test_the_test_data_holds_every_reference_file():
    assert {path.stem for path in FILES} == set(EXPECTED_VERSIONS)


@pytest.mark.parametrize("path", FILES, ids=[path.stem for path in FILES])
def test_every_published_file_loads_and_gives_finite_forces(path):
    tire = load_tir(path)
    assert tire.version == EXPECTED_VERSIONS[path.stem]
    kappa, alpha = np.meshgrid(np.linspace(-1, 1, 9), np.radians(np.linspace(-15, 15, 7)))
    result = tire.evaluate(kappa, alpha, tire.coefficients["FNOMIN"], 0.02)
    for name in ("Fx", "Fy", *(("Mx", "My", "Mz") if tire.has_moments else ())):
        assert np.all(np.isfinite(result[name])), name
    # a full slip sweep reaches the friction of the file's curves at its nominal load
    assert np.max(np.abs(result["Fx"])) > 0.5 * tire.coefficients["FNOMIN"]


def test_empty_fields_are_missing_and_take_their_defaults():
    # teasit's fit leaves INFLPRES, WIDTH, the inertias and most limits empty
    tir = read_tir(DATA / "teasit_ttc_obfuscated_mf61.tir")
    assert "INFLPRES" not in tir.sections["OPERATING_CONDITIONS"]
    tire = load_tir(DATA / "teasit_ttc_obfuscated_mf61.tir")
    assert tire.coefficients.inflation_pressure == 97000.0  # NOMPRES stands in
    assert "VERTICAL_STIFFNESS" not in tire.coefficients
    assert "Re" not in tire.evaluate(0.0, 0.0, 2000.0)  # no vertical model, no radius


def test_an_unquoted_word_in_a_parameter_the_formula_does_not_use_is_ignored():
    tir = read_tir(DATA / "NUS_LTS_HoosierR20.tir")
    assert tir.sections["INERTIA"]["MASS"] == "kg"
    assert load_tir(DATA / "NUS_LTS_HoosierR20.tir").version == "6.1"


def test_a_force_only_fit_evaluates_forces_and_refuses_moments_in_a_plant():
    tire = load_tir(DATA / "NUS_LTS_HoosierR20.tir")
    assert not tire.has_moments
    assert set(tire.evaluate(-0.1, 0.05, 1500.0)) >= {"Fx", "Fy"}
    assert "Mz" not in tire.evaluate(-0.1, 0.05, 1500.0)
    with pytest.raises(ValueError, match="UNLOADED_RADIUS"):
        tire.forces(-0.1, 0.05, 1500.0)


def _write(tmp_path, text: str, name: str = "case.tir") -> Path:
    path = tmp_path / name
    path.write_text(text, encoding="utf-8")
    return path


def _with_line(original: str, match: str, replacement: str | None) -> tuple[str, int]:
    """The file with the first line starting with ``match`` replaced (or removed)."""
    lines = original.splitlines()
    number = next(i for i, line in enumerate(lines) if line.startswith(match))
    if replacement is None:
        del lines[number]
    else:
        lines[number] = replacement
    return "\n".join(lines) + "\n", number + 1


PACEJKA_TEXT = PACEJKA.read_text(encoding="utf-8")


@pytest.mark.parametrize(("match", "replacement", "message", "section"), [
    ("[LATERAL_COEFFICIENTS]", "[LATERAL_COEFFICIENTS", "truncated section header", None),
    ("PKY1 ", "PKY1 = -15x   $stiffness", "PKY1 = '-15x' is not a number",
     "LATERAL_COEFFICIENTS"),
    ("FITTYP ", "FITTYP = 7", "unknown FITTYP 7.0", "MODEL"),
    ("PCY1 ", "PCY1 = 1.3 garbage here", "PCY1 = '1.3 garbage here' is not a number",
     "LATERAL_COEFFICIENTS"),
], ids=["truncated section", "non-numeric value", "unknown FITTYP", "trailing text"])
def test_each_malformed_line_is_named_by_file_line_and_section(tmp_path, match, replacement,
                                                               message, section):
    text, line = _with_line(PACEJKA_TEXT, match, replacement)
    path = _write(tmp_path, text)
    with pytest.raises(TirFormatError, match=message) as caught:
        load_tir(path)
    assert caught.value.file == str(path)
    assert caught.value.line == line
    assert f"line {line}" in str(caught.value) and str(path) in str(caught.value)
    if section is not None:
        assert caught.value.section == section


def test_a_missing_required_coefficient_names_it_and_the_line_of_its_section(tmp_path):
    text, _ = _with_line(PACEJKA_TEXT, "PDY1 ", None)
    header = next(i for i, line in enumerate(text.splitlines(), start=1)
                  if line.startswith("[LATERAL_COEFFICIENTS]"))
    with pytest.raises(TirFormatError, match="required coefficient PDY1 is missing") as caught:
        load_tir(_write(tmp_path, text))
    assert (caught.value.line, caught.value.section) == (header, "LATERAL_COEFFICIENTS")


@pytest.mark.parametrize(("text", "message"), [
    ("FITTYP = 61\n", "comes before the first"),
    ("[MODEL]\nFITTYP = 61\nFITTYP = 62\n", "FITTYP is given twice"),
    ("[UNITS]\nLENGTH = 'furlong'\n[MODEL]\nFITTYP = 61\n", "unknown LENGTH unit 'furlong'"),
    ("[MODEL]\nLONGVL = 16\n", "FITTYP is missing"),
    ("[MODEL]\nFITTYP = 61\n[VERTICAL]\nFNOMIN = 4000\n", "required coefficient PCX1"),
], ids=["before a section", "twice", "unknown unit", "no FITTYP", "missing"])
def test_structural_errors_are_named(tmp_path, text, message):
    with pytest.raises(TirFormatError, match=message):
        load_tir(_write(tmp_path, text))


def test_an_unknown_tyre_side_is_refused(tmp_path):
    text, line = _with_line(PACEJKA_TEXT, "TYRESIDE ", "TYRESIDE = 'middle'")
    with pytest.raises(TirFormatError, match="TYRESIDE 'middle'") as caught:
        load_tir(_write(tmp_path, text))
    assert caught.value.line == line


def test_a_file_that_does_not_exist_suggests_the_nearest_builtin_name():
    with pytest.raises(TirFormatError, match="Did you mean 'MagicFormula61_Parameters'"):
        load_tir("MagicFormula61_Parameter")


def test_a_zero_nominal_load_is_refused(tmp_path):
    text, _ = _with_line(PACEJKA_TEXT, "FNOMIN ", "FNOMIN = 0")
    with pytest.raises(TirFormatError, match=r"FNOMIN = 0 is 0 N .*implausible"):
        load_tir(_write(tmp_path, text))


MM_KN_DEG = {
    # name: (value in the file's SI units, factor from SI to mm / kN / deg / s)
    "UNLOADED_RADIUS": 1e3, "WIDTH": 1e3, "RIM_RADIUS": 1e3, "RIM_WIDTH": 1e3,
    "BOTTOM_OFFST": 1e3, "FNOMIN": 1e-3, "FZMIN": 1e-3, "FZMAX": 1e-3,
    "VERTICAL_STIFFNESS": 1e-3 / 1e3, "BOTTOM_STIFF": 1e-3 / 1e3,
    "LONGITUDINAL_STIFFNESS": 1e-3 / 1e3, "LATERAL_STIFFNESS": 1e-3 / 1e3,
    "LONGVL": 1e3, "VXLOW": 1e3, "INFLPRES": 1e-3 / 1e6, "NOMPRES": 1e-3 / 1e6,
    "PRESMIN": 1e-3 / 1e6, "PRESMAX": 1e-3 / 1e6,
    "ALPMIN": 180 / math.pi, "ALPMAX": 180 / math.pi, "CAMMIN": 180 / math.pi,
    "CAMMAX": 180 / math.pi,
}
"""Dimensional parameters of the Pacejka file and the factor to the mm, kN, deg units (kN/mm
for stiffnesses, kN/mm² for pressures, mm/s for speeds), written out by hand."""


def test_a_file_in_mm_kn_and_degrees_gives_the_same_tyre(tmp_path):
    text = PACEJKA_TEXT
    text, _ = _with_line(text, "LENGTH ", "LENGTH = 'mm'")
    text, _ = _with_line(text, "FORCE ", "FORCE = 'kN'")
    text, _ = _with_line(text, "ANGLE ", "ANGLE = 'deg'")
    si = read_tir(PACEJKA).values()
    for name, factor in MM_KN_DEG.items():
        text, _ = _with_line(text, f"{name} ", f"{name} = {si[name] * factor!r}")
    path = _write(tmp_path, text)
    read_back = read_tir(path).values()
    for name in MM_KN_DEG:
        assert read_back[name] == pytest.approx(si[name], rel=1e-12), name
    converted, original = load_tir(path), load_tir(PACEJKA)
    kappa, alpha = np.meshgrid(np.linspace(-0.3, 0.3, 5), np.radians(np.linspace(-10, 10, 5)))
    a = original.evaluate(kappa, alpha, 5000.0, 0.03)
    b = converted.evaluate(kappa, alpha, 5000.0, 0.03)
    for name in ("Fx", "Fy", "Mx", "My", "Mz", "Re", "Rl"):
        np.testing.assert_allclose(b[name], a[name], rtol=1e-12, atol=1e-12, err_msg=name)


def test_windows_line_ends_and_a_dollar_inside_quotes_are_read(tmp_path):
    text = PACEJKA_TEXT.replace("PROPERTY_FILE_FORMAT     =    'USER'",
                                "PROPERTY_FILE_FORMAT     =    'US$ER'   $ a comment")
    path = tmp_path / "windows.tir"
    path.write_bytes(text.replace("\n", "\r\n").encode("utf-8"))
    tir = read_tir(path)
    assert tir.sections["MODEL"]["PROPERTY_FILE_FORMAT"] == "US$ER"
    assert tir.values() == {**read_tir(PACEJKA).values(), "PROPERTY_FILE_FORMAT": "US$ER"}


def test_fortran_exponents_and_signs_are_numbers(tmp_path):
    text, _ = _with_line(PACEJKA_TEXT, "PKY1 ", "PKY1 = -1.5D+01")
    text, _ = _with_line(text, "PKY2 ", "PKY2 = +2.0e0")
    values = read_tir(_write(tmp_path, text)).values()
    assert (values["PKY1"], values["PKY2"]) == (-15.0, 2.0)


@pytest.mark.parametrize(("match", "replacement", "message", "section"), [
    ("FNOMIN ", "FNOMIN = 4", r"FNOMIN = 4 is 4 N in the file's \[UNITS\], implausible for a "
                              r"tyre's nominal load \(expected 100 to 100000 N\)", "VERTICAL"),
    ("LENGTH ", "LENGTH = 'millimeter'", r"LONGVL = 16\.7 is 0\.0167 m/s in the file's "
                                         r"\[UNITS\], implausible for a tyre's reference speed",
     "MODEL"),
    ("PDY1 ", "PDY1 = 1e999", r"PDY1 = inf is not a finite number", "LATERAL_COEFFICIENTS"),
    ("PCX1 ", "PCX1 = 1.65\nPDY1 = 0.9", r"PDY1 belongs to the \[LATERAL_COEFFICIENTS\] "
                                        r"section, not \[LONGITUDINAL_COEFFICIENTS\]",
     "LONGITUDINAL_COEFFICIENTS"),
    ("FNOMIN ", "FNOMIN = 4000\nUNLOADED_RADIUS = 0.3", r"UNLOADED_RADIUS is given in "
                                                        r"\[DIMENSION\] \(line \d+\) and again "
                                                        r"here", "VERTICAL"),
], ids=["kN typed in a file of N", "mm declared on a file in m", "infinite coefficient",
        "coefficient in another section", "a name in two sections"])
def test_a_value_that_cannot_be_meant_is_refused_naming_its_line(tmp_path, match, replacement,
                                                                 message, section):
    """Each of these was accepted before: R0 = 0.39 mm gave F_y = 1e6 N, PDY1 = 1e999 NaN
    forces, and a stray PDY1 replaced the lateral one without a word."""
    text, _ = _with_line(PACEJKA_TEXT, match, replacement)
    path = _write(tmp_path, text)
    with pytest.raises(TirFormatError, match=message) as caught:
        load_tir(path)
    assert caught.value.section == section and caught.value.line is not None
