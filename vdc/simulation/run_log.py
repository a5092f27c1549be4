"""The log of a run: every ``log_every``-th plant step of the chosen signals, preallocated.

A plant step of PlanarVehicle logs ~100 numbers (0.8 kB): at 1 kHz an hour of drive cycle is
2.9 GB in full. :func:`vdc.simulate` keeps only the rows k ≡ 0 (mod ``log_every``) and the
columns of the signals named in ``log``; stop conditions, validity limits and the stability
guard still see every plant step, so decimating the log never changes the run, only what is
kept of it (the kept rows equal the full log's rows at the same instants).
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

import numpy as np

from vdc.errors import ConfigError, ParameterError, did_you_mean

__all__ = ["LOOKUP_ORDER", "MAX_PLANT_STEPS", "RunLog"]

MAX_PLANT_STEPS = 100_000_000
"""Plant steps a run may take at most: 1e8 rows of a planar vehicle's log are ~80 GB."""

LOOKUP_ORDER = ("outputs", "states", "inputs", "published")
"""The tables in the order a result looks a name up; a chosen name is kept in the first that
has it."""


class RunLog:
    """Preallocated tables of a run, decimated and restricted to chosen signals.

    Parameters
    ----------
    total : int
        Plant steps of the run.
    every : int
        Keep every ``every``-th plant step (1: all).
    names : mapping
        Table (``states``, ``inputs``, ``outputs``, ``published``) → its signal names.
    keep : sequence of str, optional
        The signals to keep (``None``: all).
    """

    def __init__(self, total: int, every: int, names: Mapping[str, Sequence[str]],
                 keep: Sequence[str] | None = None) -> None:
        if isinstance(every, bool) or not isinstance(every, int | np.integer) or every < 1:
            raise ParameterError(f"log_every must be a whole number of plant steps >= 1; got "
                                 f"{every!r}")
        self.every = int(every)
        self.columns = self._columns(names, keep)
        self.names = {table: tuple(names[table][c] for c in cols)
                      for table, cols in self.columns.items()}
        rows = self.rows(total + 1)  # the state at t_final too (:meth:`finish`)
        self.time = np.empty(rows)
        self.tables = {table: np.empty((rows, len(cols))) for table, cols in
                       self.columns.items()}
        self.substeps = np.ones(rows, dtype=int)
        self.steps = 0
        """Plant steps logged so far (what a run cut short keeps)."""
        self._last: tuple | None = None
        """(state after, inputs, published values) of the last step logged (:meth:`finish`)."""
        self._everything = self.every == 1 and all(
            len(cols) == len(names[table]) for table, cols in self.columns.items())

    @staticmethod
    def _columns(names: Mapping[str, Sequence[str]],
                 keep: Sequence[str] | None) -> dict[str, list[int]]:
        if keep is None:
            return {table: list(range(len(names[table]))) for table in LOOKUP_ORDER}
        if isinstance(keep, str):
            raise ConfigError(f"log must be a sequence of signal names; got the string {keep!r}")
        known = [n for table in LOOKUP_ORDER for n in names[table]]
        unknown = [n for n in keep if n not in known]
        if unknown:
            raise ConfigError(f"log names {unknown[0]!r}, which is no signal of this run."
                              f"{did_you_mean(unknown[0], known)}")
        wanted, columns = set(keep), {}
        for table in LOOKUP_ORDER:
            columns[table] = [i for i, n in enumerate(names[table]) if n in wanted]
            wanted -= {names[table][i] for i in columns[table]}
        return columns

    def record(self, k: int, time: np.ndarray, x: np.ndarray, x_next: np.ndarray,
               u: np.ndarray, y: np.ndarray, published: np.ndarray, substeps: int) -> None:
        """Keep the plant steps k, k+1, ... of one period that fall on the decimation grid.

        ``x`` is the state at step k, ``x_next`` (n_x, steps) the states after each step, ``u``
        and ``y`` (n, steps) the inputs and outputs of each step, ``published`` the published
        values, held over the period (n_p,) or per step (n_p, steps).

        Parameters
        ----------
        k : int
            The period's first plant step.
        time : numpy.ndarray
            The steps' times [s].
        x : numpy.ndarray
            The state at step k.
        x_next : numpy.ndarray
            (n_x, steps) the states after each step.
        u, y : numpy.ndarray
            (n, steps) inputs and outputs.
        published : numpy.ndarray
            The published signals.
        substeps : int
            The RK4 substeps of the period.
        """
        per_step = published.ndim == 2
        end = k + len(time)
        self._last = (x_next[:, -1], u[:, -1], published[:, -1] if per_step else published)
        self.steps = end
        if self._everything:  # the full log: plain slices, no copies or index arrays
            self.time[k:end], self.substeps[k:end] = time, substeps
            states = self.tables["states"]
            states[k], states[k + 1:end] = x, x_next[:, :-1].T
            self.tables["inputs"][k:end] = u.T
            self.tables["outputs"][k:end] = y.T
            self.tables["published"][k:end] = published.T if per_step else published
            return
        offsets = np.arange((-k) % self.every, len(time), self.every)
        if offsets.size == 0:
            return
        rows = (k + offsets) // self.every
        self.time[rows] = time[offsets]
        self.substeps[rows] = substeps
        starts = np.column_stack([x, x_next[:, :-1]])  # the state at the start of each step
        for table, block in (("states", starts), ("inputs", u), ("outputs", y)):
            columns = self.columns[table]
            if columns:
                self.tables[table][rows] = block[np.ix_(columns, offsets)].T
        if self.columns["published"]:
            columns = self.columns["published"]
            self.tables["published"][rows] = (published[np.ix_(columns, offsets)].T if per_step
                                              else published[columns])

    def finish(self, total: int, t_final: float, output: Callable) -> int:
        """Log the state reached after the last of ``total`` plant steps, at ``t_final``,
        with the inputs and published values held from the last step and the outputs
        ``output(t_final, state, inputs)``; returns the rows kept (a run that ran its whole
        time ends where it was asked, the row kept where ``total`` is on the decimation grid).

        Parameters
        ----------
        total : int
            Plant steps run.
        t_final : float
            The end time [s].
        output : callable
            ``output(t, x, u)``.
        """
        if total % self.every:
            return self.rows(total)
        state, inputs, published = self._last
        row = total // self.every
        self.time[row], self.substeps[row] = t_final, self.substeps[row - 1]
        values = {"states": state, "inputs": inputs, "published": published,
                  "outputs": np.asarray(output(t_final, state, inputs), float).ravel()}
        for table, columns in self.columns.items():
            self.tables[table][row] = values[table][columns]
        return row + 1

    def rows(self, end: int) -> int:
        """Rows kept of a run that ended after ``end`` plant steps.

        Parameters
        ----------
        end : int
            Plant steps run.
        """
        return -(-end // self.every)
