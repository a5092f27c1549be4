"""Simulation results with signals by name and unit, a pandas view, files and quick-look plots."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from vdc.errors import ConfigError, did_you_mean
from vdc.signals import axis_label, display_unit, signal_unit
from vdc.simulation.result_files import read_result, write_result

if TYPE_CHECKING:
    from matplotlib.figure import Figure

__all__ = ["LimitLine", "SimResult"]



class LimitLine(NamedTuple):
    """A requirement's limit drawn on a signal's panel by :meth:`SimResult.plot`.

    Parameters
    ----------
    label : str
        The requirement: the metric and its relation (``max_yaw_rate_rad_s <=``); the value
        follows in the panel's unit. A label that starts with ``_`` has no legend entry.
    value : float
        The limit, in the signal's SI unit.
    applies : numpy.ndarray or None
        Where the requirement judges the run, a bool per logged sample (``None``: the whole
        run): the line is drawn there only, the rest of the run shaded.
    condition : str
        When it applies, in words (`` while v_x > 15 km/h``).
    """

    label: str
    value: float
    applies: np.ndarray | None = None
    condition: str = ""


@dataclass(frozen=True)
class SimResult:
    """The logged run: one row per plant step.

    ``result["yaw_rate"]`` returns a signal by name, looked up among the outputs, then the
    states, then the inputs (an input is logged as applied, after the zero-order hold), then
    the signals the controllers published (their references, activation, phase, solver
    status, held between their samples). ``result.units[name]`` is its SI unit.

    Parameters
    ----------
    time : numpy.ndarray
        Time of each row [s].
    states, inputs, outputs : numpy.ndarray
        One row per time, one column per name.
    state_names, input_names, output_names : tuple of str
        The columns' names.
    published_names : tuple of str
        The columns of ``published``.
    """

    time: np.ndarray
    states: np.ndarray
    inputs: np.ndarray
    outputs: np.ndarray
    state_names: tuple[str, ...]
    input_names: tuple[str, ...]
    output_names: tuple[str, ...]
    stop_reason: str = "time"
    """``"time"``, or the stop condition that ended the run."""
    info: dict = field(default_factory=dict)
    """What the manoeuvre recorded (amplitudes, beginning of steer, cones, ...)."""
    substeps: np.ndarray | None = None
    """RK4 substeps taken in each plant step (1 where the plant step was stable; see
    :mod:`vdc.simulation.step_guard`), ``None`` where no guard ran."""
    stability_limit: object = None
    """The stiffest point that needed substeps (a :class:`vdc.simulation.step_guard.StabilityLimit`:
    time, state, eigenvalue, largest stable step), ``None`` if none did."""
    published: np.ndarray | None = None
    """The controllers' published signals, one column per name of ``published_names``."""
    published_names: tuple[str, ...] = ()
    units: Mapping[str, str] = field(default_factory=dict)
    """Signal name → SI unit, for every signal (from the signal table where not given)."""

    def __post_init__(self) -> None:
        if self.published is None:
            object.__setattr__(self, "published", np.empty((self.time.size, 0)))
        units = dict(self.units)
        for name in self.signal_names:
            if name not in units:
                unit = signal_unit(name)
                if unit is None:
                    raise ConfigError(f"signal {name!r} has no unit: vdc's signal table does "
                                      "not know it, so its plant or controller must declare "
                                      "it (signal_units)")
                units[name] = unit
        object.__setattr__(self, "units", {name: units[name] for name in self.signal_names})

    @classmethod
    def from_signals(cls, time, signals: Mapping[str, Sequence[float]], *,
                     units: Mapping[str, str] | None = None, info: Mapping | None = None,
                     stop_reason: str = "time") -> SimResult:
        """A result from measured or synthetic signals (a test track's log, a hand-made run):
        every signal is an output, each of the shape of ``time``.

        Parameters
        ----------
        time : array_like
            Time of each sample [s].
        signals : mapping of str to sequence of float
            The signals by name.
        units : mapping of str to str, optional
            Units of signals the signal table does not know.
        info : mapping, optional
            What the run's test needs to judge it.
        stop_reason : str
            Why the run ended.
        """
        time = np.asarray(time, dtype=float)
        names = tuple(signals)
        columns = []
        for name in names:
            values = np.asarray(signals[name], dtype=float)
            if values.shape != time.shape:
                raise ConfigError(f"signal {name!r} has shape {values.shape}; time has "
                                  f"{time.shape}")
            columns.append(values)
        outputs = np.column_stack(columns) if columns else np.empty((time.size, 0))
        empty = np.empty((time.size, 0))
        return cls(time=time, states=empty, inputs=empty, outputs=outputs, state_names=(),
                   input_names=(), output_names=names, stop_reason=stop_reason,
                   info=dict(info or {}), units=dict(units or {}))

    @property
    def signal_names(self) -> tuple[str, ...]:
        """Every name ``result[name]`` accepts."""
        seen = dict.fromkeys((*self.output_names, *self.state_names, *self.input_names,
                              *self.published_names))
        return tuple(seen)

    def _tables(self):
        return ((self.output_names, self.outputs), (self.state_names, self.states),
                (self.input_names, self.inputs), (self.published_names, self.published))

    def __getitem__(self, name: str) -> np.ndarray:
        for names, table in self._tables():
            if name in names:
                return table[:, names.index(name)]
        hint = did_you_mean(name, self.signal_names)
        raise ConfigError(f"no signal {name!r} in this result.{hint}")

    def __contains__(self, name: object) -> bool:
        return name in self.signal_names

    def decimated(self, every: int) -> SimResult:
        """Every ``every``-th row of the run (the rows of ``simulate(log_every=every)``).

        Parameters
        ----------
        every : int
            Keep every ``every``-th row.
        """
        if isinstance(every, bool) or not isinstance(every, int) or every < 1:
            raise ConfigError(f"every must be a whole number >= 1; got {every!r}")
        return self._rows(slice(None, None, every))

    def since(self, start: float) -> SimResult:
        """The rows of the run from time ``start`` [s] on.

        Parameters
        ----------
        start : float
            The first instant kept [s].
        """
        return self._rows(self.time >= start)

    def _rows(self, rows) -> SimResult:
        """The run with only ``rows`` (a slice or a mask over the rows) of every table."""
        return dataclasses.replace(
            self, time=self.time[rows], states=self.states[rows], inputs=self.inputs[rows],
            outputs=self.outputs[rows], published=self.published[rows],
            substeps=None if self.substeps is None else self.substeps[rows])

    @property
    def final_state(self) -> dict[str, float]:
        """The last logged state by name."""
        return dict(zip(self.state_names, self.states[-1], strict=True))

    def to_pandas(self):
        """A ``pandas.DataFrame`` indexed by time [s] with one column per signal (SI units);
        ``frame.attrs["units"]`` maps each column to its unit."""
        import pandas as pd

        columns = {name: self[name] for name in self.signal_names}
        frame = pd.DataFrame(columns, index=pd.Index(self.time, name="time"))
        frame.attrs["units"] = {"time": "s", **self.units}
        return frame

    # ----------------------------------------------------------------- files
    def save(self, path: str | Path) -> Path:
        """Write the run to ``path`` with every name, unit, table, the stop reason and the
        info, in the format of its suffix (:mod:`vdc.simulation.result_files`): ``.npz``
        (numpy), ``.parquet`` (needs pyarrow: ``pip install "vdc[parquet]"``; units in each
        field's metadata), ``.csv`` (a row of names, a row of units; the rest in the sidecar
        ``PATH.json``) or ``.mat`` (MATLAB: ``time``, ``signals.NAME``, ``units.NAME``).

        The info is stored as JSON: tuples come back as lists, arrays as lists of numbers.

        Parameters
        ----------
        path : str or path
            The file (``.npz``, ``.parquet``, ``.csv`` or ``.mat``).
        """
        return write_result(self, path)

    @classmethod
    def load(cls, path: str | Path) -> SimResult:
        """Read a run written by :meth:`save` (or any CSV with a row of names, ``time``
        first, and a row of units: every column an output).

        Parameters
        ----------
        path : str or path
            The file.
        """
        return cls(**read_result(path))

    # ----------------------------------------------------------------- figures
    def plot(self, signals: Sequence[str], path: str | Path | None = None,
             title: str | None = None,
             limits: Mapping[str, Sequence[tuple[str, float]]] | None = None) -> Figure:
        """One panel per signal against time, each in its display unit (deg, km/h, bar; see
        :func:`vdc.signals.display_unit`); saved to ``path`` when given (never shown).

        ``limits``: signal → :class:`LimitLine` (or ``(label, value in SI)`` pairs) drawn as
        dashed horizontal lines (the requirement limits of a scenario), in the panel's unit and
        only where each applies (the rest of the run shaded).

        Parameters
        ----------
        signals : sequence of str
            The signals, one panel each.
        path : str or path, optional
            Where to save the figure.
        title : str, optional
            The figure's title.
        limits : mapping, optional
            Signal → :class:`LimitLine` (or (label, value in SI) pairs) drawn as dashed lines.
        """
        from matplotlib.figure import Figure  # imported here: matplotlib is slow to import

        from vdc.plots.axes import for_drawing

        shown = for_drawing(self)
        figure = Figure(figsize=(9, 2.2 * len(signals)), layout="constrained")
        axes = np.atleast_1d(figure.subplots(len(signals), 1, sharex=True))
        for axis, name in zip(axes, signals, strict=True):
            unit = self.units.get(name) if name in self else None
            shown_unit, scale = display_unit(name, unit)
            axis.plot(shown.time, shown[name] * scale, linewidth=1.0)
            lines = [LimitLine(*limit) for limit in (limits or {}).get(name, ())]
            for limit in lines:
                _draw_limit(axis, self.time, limit, scale, shown_unit)
            judged = next((line.applies for line in lines if line.applies is not None), None)
            if judged is not None:
                _shade_outside(axis, self.time, np.asarray(judged, dtype=bool))
            if axis.get_legend_handles_labels()[0]:
                axis.legend(fontsize="small", loc="best")
            axis.set_ylabel(axis_label(name, unit))
            axis.grid(True, alpha=0.3)
            axis.ticklabel_format(axis="y", useOffset=False)
        axes[-1].set_xlabel("time [s]")
        if title:
            figure.suptitle(title)
        if path is not None:
            figure.savefig(path, dpi=100)
        return figure


def _draw_limit(axis, time: np.ndarray, limit: LimitLine, scale: float,
                unit: str | None) -> None:
    """A requirement's line on ``axis`` in its display unit, where it applies."""
    value = limit.value * scale
    shown_unit = f" {unit}" if unit and unit != "-" else ""
    text = limit.label if limit.label.startswith("_") else (
        f"{limit.label} {value:.3g}{shown_unit}{limit.condition}")
    if limit.applies is None:
        axis.axhline(value, color="tab:red", linestyle="--", linewidth=1.0, label=text)
    else:
        axis.plot(time, np.where(limit.applies, value, np.nan), color="tab:red",
                  linestyle="--", linewidth=1.0, label=text)


def _shade_outside(axis, time: np.ndarray, judged: np.ndarray) -> None:
    """Shade the stretches of the run where no requirement of the panel judges it."""
    outside = np.concatenate(([False], ~judged, [False])).astype(int)
    changes = np.flatnonzero(np.diff(outside))
    for number, (start, stop) in enumerate(zip(changes[::2], changes[1::2], strict=True)):
        axis.axvspan(time[start], time[min(stop, time.size - 1)], color="0.85", alpha=0.6,
                     linewidth=0, label="not judged" if number == 0 else None)
