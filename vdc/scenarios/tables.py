"""Strict reading of one TOML table: every key checked for its type, unknown keys refused.

Each error is a :class:`~vdc.errors.ConfigError` on one line that names the file, the table
and the key, says what was expected and what was found, and suggests the nearest valid key.
"""

from __future__ import annotations

import dataclasses
import inspect
import math
from collections.abc import Iterable, Mapping
from typing import Any

from vdc.errors import ConfigError, did_you_mean
from vdc.scenarios.quantities import QuantityError, setting_value
from vdc.scenarios.setting_units import Setting, setting_for

__all__ = ["REQUIRED", "Table", "check_options", "settable_defaults"]

REQUIRED = object()
"""Marks a key that must be present."""

KINDS = {
    "string": (str,),
    "number": (int, float),
    "integer": (int,),
    "boolean": (bool,),
    "table": (Mapping,),
    "list": (list, tuple),
}
"""The kinds of value a key of a scenario table may hold, with the Python types each accepts."""


def _describe(value: object) -> str:
    kind = {str: "the string", bool: "the boolean", int: "the integer", float: "the number",
            list: "the list", dict: "a table"}.get(type(value), type(value).__name__)
    shown = "" if isinstance(value, Mapping) else f" {value!r:.40}"
    return f"{kind}{shown}"


def _matches(value: object, kind: str) -> bool:
    if isinstance(value, bool) and kind in ("number", "integer"):
        return False
    return isinstance(value, KINDS[kind])


class Table:
    """One table of a scenario file, read key by key.

    Parameters
    ----------
    data
        The table's content.
    file
        Where it came from (a path, or "built-in scenario NAME").
    path
        The table's dotted name ("" for the top level).
    """

    def __init__(self, data: Mapping[str, Any], file: str, path: str = "") -> None:
        if not isinstance(data, Mapping):
            raise ConfigError(f"{file}: {self._where(path)}: expected a table; found "
                              f"{_describe(data)}")
        self.data, self.file, self.path = dict(data), file, path
        self._read: set[str] = set()

    @staticmethod
    def _where(path: str) -> str:
        return f"[{path}]" if path else "top level"

    def error(self, key: str | None, message: str) -> ConfigError:
        """A ConfigError naming file, table and key.

        Parameters
        ----------
        key : str or None
            The key the error is about (``None``: the table itself).
        message : str
            What is wrong.
        """
        place = self._where(self.path) + (f" {key}" if key else "")
        return ConfigError(f"{self.file}: {place}: {message}")

    def has(self, key: str) -> bool:
        """Whether the table holds ``key`` (without marking it read).

        Parameters
        ----------
        key : str
            The key.
        """
        return key in self.data

    def get(self, key: str, kind: str, default: Any = REQUIRED) -> Any:
        """The value of ``key``, of ``kind`` (see :data:`KINDS`); ``default`` when absent.

        Parameters
        ----------
        key : str
            The key.
        kind : str
            One of :data:`KINDS`.
        default : object, optional
            The value when the key is absent (without: the key is required).
        """
        self._read.add(key)
        if key not in self.data:
            if default is REQUIRED:
                raise self.error(key, f"missing; expected {kind_text(kind)}")
            return default
        value = self.data[key]
        if not _matches(value, kind):
            raise self.error(key, f"expected {kind_text(kind)}; found {_describe(value)}")
        if kind == "number":
            if not math.isfinite(value):
                raise self.error(key, f"expected a finite number; found {value!r}")
            return float(value)
        return value

    def quantity(self, key: str, setting: Setting | None, default: Any = REQUIRED) -> float:
        """A number in the setting's unit, or a quantity string with its unit, inside the
        setting's plausible range (:func:`vdc.scenarios.quantities.setting_value`).

        Parameters
        ----------
        key : str
            The key.
        setting : Setting or None
            The setting's unit and plausible range (``None``: a plain number).
        default : object, optional
            The value when the key is absent (without: the key is required).
        """
        if isinstance(self.data.get(key), str):
            self._read.add(key)
            value = self.data[key]
        else:
            value = self.get(key, "number", default)
            if key not in self.data:
                return value
        try:
            return setting_value(value, setting)
        except QuantityError as error:
            raise self.error(key, str(error)) from None

    def positive(self, key: str, default: Any = REQUIRED) -> float | None:
        """A number > 0.

        Parameters
        ----------
        key : str
            The key.
        default : object, optional
            The value when the key is absent (without: the key is required).
        """
        value = self.get(key, "number", default)
        if key in self.data and not value > 0:
            raise self.error(key, f"must be > 0; found {value!r}")
        return value

    def strings(self, key: str, default: Any = REQUIRED) -> tuple[str, ...]:
        """A list of strings.

        Parameters
        ----------
        key : str
            The key.
        default : object, optional
            The value when the key is absent (without: the key is required).
        """
        value = self.get(key, "list", default)
        if key not in self.data:
            return value
        for item in value:
            if not isinstance(item, str):
                raise self.error(key, f"expected a list of strings; found {_describe(item)} "
                                      "in it")
        return tuple(value)

    def choice(self, key: str, valid: Iterable[str], default: Any = REQUIRED) -> str:
        """A string that is one of ``valid`` (with the nearest one suggested).

        Parameters
        ----------
        key : str
            The key.
        valid : iterable of str
            The valid values.
        default : object, optional
            The value when the key is absent (without: the key is required).
        """
        value = self.get(key, "string", default)
        valid = tuple(valid)
        if value is not default and value not in valid:
            raise self.error(key, f"unknown {value!r}.{did_you_mean(value, valid)} "
                                  f"Valid: {', '.join(valid)}")
        return value

    def table(self, key: str, required: bool = False) -> Table | None:
        """A sub-table (``None`` when absent and not required).

        Parameters
        ----------
        key : str
            The key.
        required : bool
            A ConfigError when the sub-table is absent.
        """
        if key not in self.data and not required:
            self._read.add(key)
            return None
        data = self.get(key, "table")
        return Table(data, self.file, f"{self.path}.{key}" if self.path else key)

    def rest(self) -> dict[str, Any]:
        """The keys not read yet (for settings checked against a function's options)."""
        return {k: v for k, v in self.data.items() if k not in self._read}

    def finish(self, extra: Iterable[str] = ()) -> None:
        """Refuse any key that was not read.

        Parameters
        ----------
        extra : iterable of str
            Keys read elsewhere (not refused).
        """
        valid = sorted(self._read | set(extra))
        for key in self.data:
            if key not in self._read:
                raise self.error(key, f"unknown key.{did_you_mean(key, valid)} "
                                      f"Valid keys: {', '.join(valid)}")


def kind_text(kind: str) -> str:
    return {"integer": "an integer", "list": "a list", "boolean": "true or false"}.get(
        kind, f"a {kind}")


def _kind_of(default: object) -> str | None:
    if isinstance(default, Mapping):
        return "table"
    if isinstance(default, bool):
        return "boolean"
    if isinstance(default, int):
        return "integer"
    if isinstance(default, float):
        return "number"
    if isinstance(default, str):
        return "string"
    if isinstance(default, tuple | list):
        return "list"
    return None


def check_options(table: Table, values: Mapping[str, Any], options: Mapping[str, object],
                  owner: str) -> dict[str, Any]:
    """Check ``values`` against ``options`` (option name → default) and convert them.

    A number goes where the default is a float, an integer where it is an int, a list where
    it is a tuple (converted to a tuple), a sub-table where the default is a dataclass (its
    fields checked the same way, then ``dataclasses.replace`` on the default).

    Parameters
    ----------
    table : Table
        The table the values come from (for the error messages).
    values : mapping of str to object
        The values as the file gives them.
    options : mapping of str to object
        Option name → its default, whose type sets the kind of value allowed.
    owner : str
        What the options belong to (a controller's or manoeuvre's name), for the messages.
    """
    checked: dict[str, Any] = {}
    for key in values:
        if key not in options:
            raise table.error(key, f"unknown setting of {owner}.{did_you_mean(key, options)} "
                                   f"Valid: {', '.join(options)}")
        default = options[key]
        if dataclasses.is_dataclass(default) and not isinstance(default, type):
            sub = table.table(key, required=True)
            fields = {f.name: getattr(default, f.name) for f in dataclasses.fields(default)
                      if f.init}
            checked[key] = dataclasses.replace(
                default, **check_options(sub, sub.data, fields, type(default).__name__))
            continue
        kind = _kind_of(default)
        if default is None and setting_for(key) is not None:
            kind = "number"  # an optional number (None: the owner's own choice)
        if kind is None:
            raise table.error(key, f"{owner}.{key} cannot be set from a scenario file")
        if kind == "number":
            checked[key] = table.quantity(key, setting_for(key))
            continue
        checked[key] = table.get(key, kind)
        if kind == "list":
            checked[key] = tuple(checked[key])
        elif kind == "table":
            checked[key] = _numbers_by_name(table.table(key, required=True))
    return checked


def _numbers_by_name(table: Table) -> dict[str, float | tuple[float, ...]]:
    """A table of numbers or lists of numbers by signal name (weights, limits)."""
    values: dict[str, float | tuple[float, ...]] = {}
    for key, value in table.data.items():
        if isinstance(value, list):
            for item in value:
                if isinstance(item, bool) or not isinstance(item, int | float):
                    raise table.error(key, f"expected a list of numbers; found "
                                           f"{_describe(item)} in it")
            values[key] = tuple(float(item) for item in value)
        else:
            values[key] = table.get(key, "number")
    return values


def settable_defaults(owner: object, wired: Iterable[str] = ()) -> dict[str, object]:
    """Setting → default of a dataclass (its init fields) or a function (its arguments with
    defaults), leaving out the ``wired`` ones that a scenario supplies itself.

    Parameters
    ----------
    owner : object
        A dataclass or a function.
    wired : iterable of str
        The settings the scenario supplies itself (left out).
    """
    wired = set(wired)
    if dataclasses.is_dataclass(owner):
        defaults = {}
        for f in dataclasses.fields(owner):
            if not f.init or f.name in wired:
                continue
            if f.default is not dataclasses.MISSING:
                defaults[f.name] = f.default
            elif f.default_factory is not dataclasses.MISSING:
                defaults[f.name] = f.default_factory()
        return defaults
    return {p.name: p.default for p in inspect.signature(owner).parameters.values()
            if p.name not in wired and p.default is not inspect.Parameter.empty}
