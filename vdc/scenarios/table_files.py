"""Sweep and tune tables with their units, as CSV or Parquet files.

``.csv``
    a row of column names, a row of units (``-``: dimensionless, a count, a verdict or a text;
    empty: not known, such as a key of a weights table), then the rows.
    ``pandas.read_csv(path, header=[0, 1])`` gives (name, unit) columns.
``.parquet``
    each field's Arrow metadata holds its ``unit`` (needs pyarrow).

:func:`read_table` gives the frame back with ``frame.attrs["units"]`` (column → unit).
A parameter column's unit is its setting's (:mod:`vdc.scenarios.setting_units`: ``road.mu`` is
``-``, ``vehicle.mass`` ``kg``); a metric's is the metric's.
"""

from __future__ import annotations

import csv
from collections.abc import Mapping
from pathlib import Path

from vdc.errors import ConfigError
from vdc.files import write_atomically
from vdc.scenarios.setting_units import setting_for
from vdc.simulation.result_files import csv_header, pyarrow_modules

__all__ = ["NO_UNIT", "TABLE_FORMATS", "parameter_unit", "read_table", "write_table"]

TABLE_FORMATS = (".parquet", ".csv")
"""What sweep and tune tables are written as."""
NO_UNIT = "-"
"""The unit of a column without one (written so that every column has a unit cell)."""
UNIT_KEY = b"unit"
"""Key of each Parquet field's metadata that holds its unit."""
MISSING = "nan"
"""A missing value in a CSV table (a metric a run that raised has none), so that an empty text
cell (no error) reads back as an empty text, not as missing."""


def parameter_unit(path: str) -> str | None:
    """The unit of a scenario parameter by its path (``maneuver.speed_kph`` → ``km/h``,
    ``road.mu`` → ``-``): its setting's (the last part of the path), ``None`` where no setting
    has that name (a key of a weights table): unknown, never guessed.

    Parameters
    ----------
    path : str
        The parameter's path in the scenario file.
    """
    setting = setting_for(path.rsplit(".", 1)[-1])
    return None if setting is None else setting.unit


def _units(frame, units: Mapping[str, str | None]) -> dict[str, str]:
    return {str(name): units.get(name) or "" for name in frame.columns}


def write_table(frame, units: Mapping[str, str], path: str | Path) -> Path:
    """Write ``frame`` with a unit per column to ``path`` (``.csv`` or ``.parquet``).

    Parameters
    ----------
    frame : pandas.DataFrame
        The table (its index is not written).
    units : mapping of str to str or None
        Column → unit; a column left out, or ``None``, has no known unit (an empty cell).
    path : str or path
        The file.
    """
    path = Path(path)
    if path.suffix not in TABLE_FORMATS:
        raise ConfigError(f"a table file is {' or '.join(TABLE_FORMATS)}; got {str(path)!r}")
    by_column = _units(frame, units)
    if path.suffix == ".csv":
        rows = frame.to_csv(index=False, header=False, na_rep=MISSING)
        return write_atomically(path, csv_header(by_column) + rows)
    pa, pq = pyarrow_modules()
    table = pa.Table.from_pandas(frame, preserve_index=False)
    fields = [table.schema.field(name).with_metadata({UNIT_KEY: by_column[name].encode()})
              for name in table.schema.names]
    table = table.cast(pa.schema(fields, metadata=table.schema.metadata))
    sink = pa.BufferOutputStream()
    pq.write_table(table, sink)
    return write_atomically(path, sink.getvalue().to_pybytes())


def read_table(path: str | Path):
    """A table written by :func:`write_table`, with ``frame.attrs["units"]``.

    Parameters
    ----------
    path : str or path
        The ``.csv`` or ``.parquet`` file.
    """
    import pandas as pd

    path = Path(path)
    if path.suffix not in TABLE_FORMATS:
        raise ConfigError(f"a table file is {' or '.join(TABLE_FORMATS)}; got {str(path)!r}")
    if not path.is_file():
        raise ConfigError(f"no table file {str(path)!r}")
    if path.suffix == ".csv":
        with path.open(encoding="utf-8", newline="") as handle:
            rows = csv.reader(handle)
            names, units = next(rows, []), next(rows, [])
        if not names or len(units) != len(names):
            raise ConfigError(f"{str(path)!r}: a table starts with a row of names and a row of "
                              "as many units")
        frame = pd.read_csv(path, skiprows=2, header=None, names=names,
                            keep_default_na=False, na_values=[MISSING])
        frame.attrs["units"] = dict(zip(names, units, strict=True))
        return frame
    _, pq = pyarrow_modules()
    table = pq.read_table(path)
    frame = table.to_pandas()
    frame.attrs["units"] = {field.name: (field.metadata or {}).get(UNIT_KEY, b"").decode()
                            for field in table.schema}
    return frame
