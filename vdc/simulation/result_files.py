"""A run's files in the formats other tools read: numpy's archive, Parquet, CSV and MAT.

Every format keeps the run whole: each signal by name with its SI unit, which table it belongs
to (states, inputs, outputs, published), the stop reason, the manoeuvre's info and the
guard's substeps. :meth:`vdc.simulation.results.SimResult.save` and ``load`` choose the format
by the file's suffix:

``.npz``
    numpy's compressed archive (always available).
``.parquet``
    one column per signal, indexed by time; each field's Arrow metadata holds its ``unit``, the
    schema's ``vdc`` entry the rest (needs pyarrow, ``pip install "vdc[parquet]"``).
``.csv``
    a row of names (``time`` first), a row of units, then one row per sample at 17 significant
    digits (a double read back is the same double). ``pandas.read_csv(path, header=[0, 1])``
    gives (name, unit) columns. The vdc metadata is in the sidecar ``PATH.json``; a CSV without
    one (a log from a test track or another tool) loads with every column as an output.
``.mat``
    MATLAB 5 (``scipy.io.savemat``): ``time`` (a column), the struct ``signals`` with one field
    per signal, the struct ``units`` with its unit, and ``vdc_metadata`` (JSON text). A name
    MATLAB cannot take as a field (not a letter first, then letters, digits and ``_``, at most
    63 characters) is written with its other characters as ``_``; the metadata keeps the name.
"""

from __future__ import annotations

import csv
import io
import json
import re
import zipfile
from collections.abc import Callable, Mapping
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from vdc.errors import ConfigError
from vdc.files import replacing, write_atomically

if TYPE_CHECKING:
    from vdc.simulation.results import SimResult

__all__ = ["FILE_FORMATS", "csv_header", "matlab_name", "pyarrow_modules", "read_result",
           "sidecar_of", "write_result"]

TABLES = {"states": "state_names", "inputs": "input_names", "outputs": "output_names",
          "published": "published_names"}
"""The logged tables and the attribute that names their columns."""
METADATA_KEY = b"vdc"
"""Key of the Parquet schema metadata that holds the names, units and info."""
UNIT_KEY = b"unit"
"""Key of each Parquet field's metadata that holds its SI unit."""
CSV_DIGITS = "%.17g"
"""17 significant digits: enough for any double to be read back as itself."""
MATLAB_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]{0,62}")
"""A name MATLAB takes as a variable or struct field."""


def sidecar_of(path: Path) -> Path:
    """The JSON file beside a CSV result that holds its vdc metadata (``run.csv.json``).

    Parameters
    ----------
    path : pathlib.Path
        The CSV file.
    """
    return path.with_name(path.name + ".json")


def matlab_name(name: str) -> str:
    """``name`` as MATLAB can take it for a struct field: every character but letters, digits
    and ``_`` replaced by ``_``, an ``x`` before a first character that is not a letter, at
    most 63 characters.

    Parameters
    ----------
    name : str
        A signal name.
    """
    text = re.sub(r"[^A-Za-z0-9_]", "_", name)
    if not text[:1].isalpha() or not text[:1].isascii():
        text = "x" + text
    return text[:63]


# ----------------------------------------------------------------------------- shared parts
def _metadata(result: SimResult) -> dict:
    substeps = None if result.substeps is None else result.substeps.tolist()
    return {**{key: list(getattr(result, key)) for key in TABLES.values()},
            "units": dict(result.units), "stop_reason": result.stop_reason,
            "info": result.info, "substeps": substeps}


def _metadata_text(result: SimResult) -> str:
    return json.dumps(_metadata(result), default=_json_value)


def _json_value(value):
    """JSON form of the numpy values a manoeuvre's info holds."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"info value {value!r:.60} cannot be stored in a result file")


def _columns(result: SimResult) -> dict[str, np.ndarray]:
    """Every signal once, by name (a name in two tables is one column)."""
    if "time" in result.signal_names:
        raise ConfigError("a signal named 'time' cannot be saved: the files name the time "
                          "column so")
    return {name: result[name] for name in result.signal_names}


def _tables(meta: dict, column: Callable[[str], np.ndarray], rows: int) -> dict:
    """Each logged table of the metadata, built from the columns by name."""
    return {table: (np.column_stack([column(n) for n in meta[names_key]]).astype(float)
                    if meta[names_key] else np.empty((rows, 0)))
            for table, names_key in TABLES.items()}


def _arguments(meta: dict, time: np.ndarray, tables: dict) -> dict:
    """The keyword arguments of a SimResult from its metadata, time and tables."""
    substeps = meta.get("substeps")
    return {"time": np.asarray(time, dtype=float), **tables,
            **{names_key: tuple(meta[names_key]) for names_key in TABLES.values()},
            "stop_reason": meta["stop_reason"], "info": meta["info"], "units": meta["units"],
            "substeps": None if substeps is None else np.asarray(substeps, dtype=int)}


def _incomplete(path: Path, error: Exception) -> ConfigError:
    return ConfigError(f"{str(path)!r} is no complete vdc result ({error}); was its writing "
                       "cut short?")


# ----------------------------------------------------------------------------- .npz
def _write_npz(result: SimResult, path: Path) -> None:
    with replacing(path) as temporary:  # whole or not at all (a full disk, Ctrl-C)
        np.savez_compressed(temporary, time=result.time, metadata=np.array(
            _metadata_text(result)), **{t: getattr(result, t) for t in TABLES})


def _read_npz(path: Path) -> dict:
    try:
        with path.open("rb") as handle, np.load(handle, allow_pickle=False) as archive:
            meta = json.loads(str(archive["metadata"]))
            arrays = {name: archive[name] for name in (*TABLES, "time")}
            legacy = archive["substeps"] if "substeps" in archive.files else None
    except (zipfile.BadZipFile, EOFError, KeyError, ValueError, OSError) as error:
        raise _incomplete(path, error) from None
    if "substeps" not in meta:  # written before the substeps moved into the metadata
        meta["substeps"] = legacy.tolist() if legacy is not None and legacy.size else None
    return _arguments(meta, arrays["time"], {table: arrays[table] for table in TABLES})


# ----------------------------------------------------------------------------- .parquet
def pyarrow_modules():
    """``(pyarrow, pyarrow.parquet)``, or a ConfigError saying how to install them."""
    try:
        import pyarrow as pa
        import pyarrow.parquet as pq
    except ImportError:
        raise ConfigError("Parquet files need pyarrow: pip install \"vdc[parquet]\" "
                          "(or save as .csv)") from None
    return pa, pq


def csv_header(units: Mapping[str, str]) -> str:
    """The two first lines of a CSV with units: the names, then their units.

    Parameters
    ----------
    units : mapping of str to str
        Column name → its unit, in column order.
    """
    text = io.StringIO()
    writer = csv.writer(text, lineterminator="\n")
    writer.writerow(units)
    writer.writerow(units.values())
    return text.getvalue()


def _write_parquet(result: SimResult, path: Path) -> None:
    pa, pq = pyarrow_modules()
    columns = {"time": result.time, **_columns(result)}
    units = {"time": "s", **result.units}
    fields = [pa.field(name, pa.float64(), metadata={UNIT_KEY: units[name].encode()})
              for name in columns]
    schema = pa.schema(fields, metadata={METADATA_KEY: _metadata_text(result).encode()})
    table = pa.table({name: np.asarray(values, dtype=float) for name, values in
                      columns.items()}, schema=schema)
    with replacing(path) as temporary:
        pq.write_table(table, temporary)


def _read_parquet(path: Path) -> dict:
    _, pq = pyarrow_modules()
    try:
        table = pq.read_table(path)
    except (OSError, ValueError) as error:  # pyarrow's ArrowInvalid is a ValueError
        raise _incomplete(path, error) from None
    metadata = table.schema.metadata or {}
    if METADATA_KEY not in metadata:
        raise ConfigError(f"{str(path)!r} is a Parquet file but no vdc result (no 'vdc' "
                          "metadata)")
    meta = json.loads(metadata[METADATA_KEY])
    if "time" not in table.schema.names:
        raise ConfigError(f"{str(path)!r} has no 'time' column")
    time = table.column("time").to_numpy()
    return _arguments(meta, time, _tables(meta, lambda name: table.column(name).to_numpy(),
                                          time.size))


# ----------------------------------------------------------------------------- .csv
def _write_csv(result: SimResult, path: Path) -> None:
    columns = _columns(result)
    header = csv_header({"time": "s", **{name: result.units[name] for name in columns}})
    data = io.StringIO()
    np.savetxt(data, np.column_stack([result.time, *columns.values()]), fmt=CSV_DIGITS,
               delimiter=",")
    write_atomically(sidecar_of(path), _metadata_text(result))
    write_atomically(path, header + data.getvalue())


def _read_csv(path: Path) -> dict:
    with path.open(encoding="utf-8", newline="") as handle:
        rows = csv.reader(handle)
        try:
            names, units = next(rows), next(rows)
        except StopIteration:
            raise ConfigError(f"{str(path)!r}: a result CSV starts with a row of names and "
                              "a row of units") from None
    if len(names) != len(units) or not names or names[0] != "time":
        raise ConfigError(f"{str(path)!r}: a result CSV starts with a row of names, 'time' "
                          f"first, and a row of as many units; got {names[:3]}… and "
                          f"{len(units)} units")
    try:
        data = np.loadtxt(path, delimiter=",", skiprows=2, ndmin=2, encoding="utf-8")
    except ValueError as error:
        raise _incomplete(path, error) from None
    if data.shape[1] != len(names):
        raise _incomplete(path, f"{data.shape[1]} values per row for {len(names)} names")
    by_name = dict(zip(names, data.T, strict=True))
    sidecar = sidecar_of(path)
    if sidecar.is_file():
        meta = json.loads(sidecar.read_text(encoding="utf-8"))
        described = set().union(*(meta[key] for key in TABLES.values()))
        if described != set(names[1:]):
            raise ConfigError(f"{str(sidecar)!r} describes other signals than {str(path)!r} "
                              f"has: {sorted(described ^ set(names[1:]))[:5]}")
    else:  # a log from elsewhere: every column an output, with the units of its second row
        meta = {"state_names": [], "input_names": [], "published_names": [],
                "output_names": names[1:], "units": dict(zip(names[1:], units[1:], strict=True)),
                "stop_reason": "time", "info": {}, "substeps": None}
    return _arguments(meta, by_name["time"], _tables(meta, by_name.__getitem__,
                                                     by_name["time"].size))


# ----------------------------------------------------------------------------- .mat
def _matlab_names(names) -> dict[str, str]:
    """Signal name → its MATLAB field name; ConfigError where two would be one."""
    fields: dict[str, str] = {}
    for name in names:
        field = matlab_name(name)
        clash = next((other for other, f in fields.items() if f == field), None)
        if clash is not None:
            raise ConfigError(f"signals {clash!r} and {name!r} are both {field!r} in MATLAB; "
                              "rename one to save a .mat file")
        fields[name] = field
    return fields


def _write_mat(result: SimResult, path: Path) -> None:
    from scipy.io import savemat

    columns = _columns(result)
    fields = _matlab_names(columns)
    content = {
        "time": np.asarray(result.time, dtype=float),
        "signals": {fields[name]: np.asarray(values, dtype=float)
                    for name, values in columns.items()},
        "units": {"time": "s", **{fields[name]: result.units[name] for name in columns}},
        "vdc_metadata": _metadata_text(result),
    }
    with replacing(path) as temporary:
        savemat(temporary, content, long_field_names=True, do_compression=True,
                oned_as="column")


def _read_mat(path: Path) -> dict:
    from scipy.io import loadmat

    try:
        content = loadmat(path, simplify_cells=True)
    except (ValueError, OSError, TypeError) as error:
        raise _incomplete(path, error) from None
    if "vdc_metadata" not in content:
        raise ConfigError(f"{str(path)!r} is a MAT file but no vdc result (no vdc_metadata)")
    meta = json.loads(content["vdc_metadata"])
    signals = content.get("signals") or {}
    names = dict.fromkeys(n for key in TABLES.values() for n in meta[key])
    fields = _matlab_names(names)
    time = np.atleast_1d(np.asarray(content["time"], dtype=float))
    return _arguments(meta, time, _tables(
        meta, lambda name: np.atleast_1d(np.asarray(signals[fields[name]], float)), time.size))


WRITERS = {".npz": _write_npz, ".parquet": _write_parquet, ".csv": _write_csv,
           ".mat": _write_mat}
READERS = {".npz": _read_npz, ".parquet": _read_parquet, ".csv": _read_csv, ".mat": _read_mat}
FILE_FORMATS = tuple(WRITERS)
"""The suffixes :meth:`~vdc.simulation.results.SimResult.save` writes and ``load`` reads."""


def _file_format(path: Path) -> str:
    if path.suffix not in FILE_FORMATS:
        raise ConfigError(f"a result file is {', '.join(FILE_FORMATS)}; got {str(path)!r}")
    return path.suffix


def write_result(result: SimResult, path: str | Path) -> Path:
    """Write ``result`` to ``path`` in the format of its suffix (the module text).

    Parameters
    ----------
    result : SimResult
        The run.
    path : str or path
        The file: ``.npz``, ``.parquet``, ``.csv`` or ``.mat``.
    """
    path = Path(path)
    WRITERS[_file_format(path)](result, path)
    return path


def read_result(path: str | Path) -> dict:
    """The keyword arguments of the :class:`~vdc.simulation.results.SimResult` in ``path``.

    Parameters
    ----------
    path : str or path
        A file written by :func:`write_result` (or, for ``.csv``, any table with a row of
        names, ``time`` first, and a row of units).
    """
    path = Path(path)
    suffix = _file_format(path)
    if not path.is_file():
        raise ConfigError(f"no result file {str(path)!r}")
    return READERS[suffix](path)
