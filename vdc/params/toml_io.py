"""Read and write parameter dataclasses as TOML.

Nested dataclass fields become TOML tables. Unknown keys are an error (with the nearest valid
name), never silently ignored; missing keys keep the field's default.
"""

from __future__ import annotations

import dataclasses
import sys
import typing
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import Any, TypeVar

from vdc.errors import ConfigError, did_you_mean

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

__all__ = ["from_dict", "load_toml", "save_toml", "to_dict", "toml_text"]

T = TypeVar("T")


def _nested_types(cls: type) -> dict[str, type]:
    hints = typing.get_type_hints(cls)
    return {
        field.name: hints[field.name]
        for field in dataclasses.fields(cls)
        if dataclasses.is_dataclass(hints[field.name])
    }


def from_dict(cls: type[T], data: Mapping[str, Any], *, where: str = "") -> T:
    """Build the dataclass ``cls`` from a mapping, rejecting unknown keys.

    Parameters
    ----------
    cls
        A parameter dataclass such as ``VehicleParams``.
    data
        Field values; a nested dataclass field takes a nested mapping.
    where
        Context for error messages (a file name or table path).
    """
    if not isinstance(data, Mapping):
        raise ConfigError(f"{where or cls.__name__}: expected a table, got {type(data).__name__}")
    names = [field.name for field in dataclasses.fields(cls)]
    nested = _nested_types(cls)
    values: dict[str, Any] = {}
    for key, value in data.items():
        if key not in names:
            raise ConfigError(
                f"{where or cls.__name__}: unknown key {key!r} for {cls.__name__}."
                f"{did_you_mean(key, names)} Valid keys: {', '.join(names)}"
            )
        if key in nested:
            values[key] = from_dict(nested[key], value, where=f"{where}[{key}]" if where else key)
        elif isinstance(value, list):
            values[key] = tuple(value)
        else:
            values[key] = value
    return cls(**values)


def to_dict(params: object) -> dict[str, Any]:
    """The fields of a parameter dataclass as a plain mapping (nested tables for nested sets).

    Parameters
    ----------
    params : object
        A parameter dataclass.
    """
    result: dict[str, Any] = {}
    for field in dataclasses.fields(params):
        value = getattr(params, field.name)
        if dataclasses.is_dataclass(value):
            result[field.name] = to_dict(value)
        elif isinstance(value, tuple):
            result[field.name] = list(value)
        else:
            result[field.name] = value
    return result


def load_toml(cls: type[T], path: str | Path) -> T:
    """Load the dataclass ``cls`` from a TOML file (unknown keys raise ``ConfigError``).

    Parameters
    ----------
    cls : type
        The parameter dataclass.
    path : str or path
        The TOML file.
    """
    path = Path(path)
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(f"{path}: not valid TOML: {error}") from error
    return from_dict(cls, data, where=str(path))


def _format_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int | float):
        return repr(float(value)) if isinstance(value, float) else repr(value)
    if isinstance(value, str):
        escaped = value.replace("\\", "\\\\").replace('"', '\\"')
        return f'"{escaped}"'
    if isinstance(value, list):
        return "[" + ", ".join(_format_value(item) for item in value) + "]"
    raise ConfigError(f"cannot write a value of type {type(value).__name__} to TOML")


def _write_table(lines: list[str], table: Mapping[str, Any], prefix: str,
                 unit_of: Callable[[str], str | None]) -> None:
    for key, value in table.items():
        if not isinstance(value, Mapping):
            unit = unit_of(key) if isinstance(value, float) else None
            lines.append(f"{key} = {_format_value(value)}" + (f"  # {unit}" if unit else ""))
    for key, value in table.items():
        if isinstance(value, Mapping):
            name = f"{prefix}.{key}" if prefix else key
            if not value or any(not isinstance(v, Mapping) for v in value.values()):
                lines.extend(["", f"[{name}]"])  # a table of tables needs no header of its own
            _write_table(lines, value, name, unit_of)


def toml_text(table: Mapping[str, Any], header: str = "",
              unit_of: Callable[[str], str | None] | None = None) -> str:
    """TOML text of a mapping (nested mappings become tables); floats are written exactly.

    ``unit_of(key)``: the unit written as a comment after a number of that key (None: none).

    Parameters
    ----------
    table : mapping of str to object
        The values.
    header : str
        A comment written first.
    unit_of : callable, optional
        Key → its unit, or None.
    """
    lines = [f"# {line}" for line in header.splitlines()]
    _write_table(lines, table, "", unit_of or (lambda key: None))
    return "\n".join(lines).lstrip("\n") + "\n"


def save_toml(params: object, path: str | Path) -> Path:
    """Write a parameter dataclass to a TOML file that :func:`load_toml` reads back exactly.

    Parameters
    ----------
    params : object
        A parameter dataclass.
    path : str or path
        The file to write.
    """
    path = Path(path)
    path.write_text(toml_text(to_dict(params), f"{type(params).__name__} (vdc)"),
                    encoding="utf-8")
    return path
