"""Numbers with units at the edge: a scenario setting as an SI number or a quantity string.

``build_rate = 1.5e8`` and ``build_rate = "1500 bar/s"`` are the same setting; the string is
converted with pint (imported only when a file writes a unit, or to suggest one) into the unit
the setting takes (:mod:`vdc.scenarios.setting_units`). Every value is then checked against
the setting's plausible range, so that ``build_rate = 1500.0`` (meant as bar/s, taken as Pa/s)
is refused with the unit named, and with the unit that would make it plausible.
"""

from __future__ import annotations

import functools
import math

from vdc.scenarios.setting_units import Setting

__all__ = ["QuantityError", "setting_value"]

SUGGESTED_UNITS = ("bar", "bar/s", "kPa", "MPa", "kN", "kN/rad", "N/mm", "kN/m", "mm", "cm",
                   "km/h", "deg", "deg/s", "ms", "g", "t", "kN*m", "kN*m/rad", "kN*s/m")
"""Units a value is tried in when it is implausible in the setting's own unit."""


class QuantityError(ValueError):
    """A value that is no quantity of the setting's unit, or an implausible one."""


@functools.lru_cache(maxsize=1)
def _registry():
    import pint

    return pint.UnitRegistry()


def _unit(text: str):
    registry = _registry()
    return registry.dimensionless if text == "-" else registry.Unit(text)


def _parse(text: str, setting: Setting) -> float:
    import pint

    registry = _registry()
    try:
        quantity = registry.Quantity(text)
    except (pint.errors.PintError, ValueError, TypeError, AttributeError, SyntaxError) as error:
        raise QuantityError(f"{text!r} is no quantity ({error}); write a number in "
                            f"{setting.unit} or a number with its unit") from None
    if not isinstance(quantity, registry.Quantity):  # a plain number in a string
        quantity = registry.Quantity(float(quantity), registry.dimensionless)
    if quantity.unitless and setting.unit != "-":
        raise QuantityError(f"{text!r} is a number without its unit in a string; write "
                            f"the number ({setting.unit}) or the number with its unit")
    try:
        value = float(quantity.to(_unit(setting.unit)).magnitude)
    except pint.errors.DimensionalityError:
        raise QuantityError(f"{text!r} is no {setting.meaning} (a quantity in "
                            f"{setting.unit})") from None
    if not math.isfinite(value):
        raise QuantityError(f"{text!r} is not finite")
    return value


def _plausible_as(value: float, setting: Setting) -> str:
    """', as "<value> <unit>" it would be ... ' for the first suggested unit that makes
    ``value`` plausible (empty where none does)."""
    if setting.unit == "-":
        return ""
    own = _unit(setting.unit)
    for unit in SUGGESTED_UNITS:
        other = _registry().Unit(unit)
        if other.dimensionality != own.dimensionality or other == own:
            continue
        converted = float(_registry().Quantity(value, other).to(own).magnitude)
        if setting.contains(converted):
            return (f"; if {value:g} {unit} was meant, write \"{value:g} {unit}\" "
                    f"(= {converted:g} {setting.unit})")
    return ""


def setting_value(value: float | str, setting: Setting | None) -> float:
    """The setting's value in its own unit: a number as given, a quantity string converted;
    checked against the setting's plausible range.

    Parameters
    ----------
    value : float or str
        A number, or a quantity such as ``"1500 bar/s"``.
    setting : Setting or None
        The setting's unit and plausible range.

    Raises
    ------
    QuantityError
        For a string that is no quantity of the setting's dimension, or a value outside the
        plausible range (the message names the unit and the range, and suggests a unit that
        would make the number plausible).

    """
    if isinstance(value, str):
        if setting is None:
            raise QuantityError(f"{value!r}: this setting takes a plain number")
        number = _parse(value, setting)
    else:
        number = float(value)
    if setting is not None and not setting.contains(number):
        unit = "" if setting.unit == "-" else f" {setting.unit}"
        given = "" if not isinstance(value, str) else f" ({value!r})"
        raise QuantityError(
            f"{number:g}{unit}{given} is implausible for {setting.meaning} (expected "
            f"{setting.describe_range()}){_plausible_as(number, setting)}")
    return number
