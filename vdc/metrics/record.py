"""What every metric of a run shares: reading the run and its test, and records of results.

A metric takes ``(run, test)``: the :class:`~vdc.simulation.results.SimResult` and the
:class:`~vdc.maneuvers.Maneuver` it ran (optional where the run's ``info``, which
:func:`vdc.simulate` copies from the manoeuvre, holds what the metric needs). A metric that
gives several numbers returns a frozen dataclass with :class:`MetricRecord`: ``to_dict()`` and
``to_pandas()`` hold its fields and its verdicts.
"""

from __future__ import annotations

import dataclasses
from typing import ClassVar

import numpy as np

from vdc.errors import MetricError

__all__ = ["MetricRecord", "run_signal", "maneuver_info"]


class MetricRecord:
    """Mixin of a frozen dataclass of metric results: its fields and ``verdicts`` by name."""

    verdicts: ClassVar[tuple[str, ...]] = ()
    """Names of the record's pass/fail properties, included in :meth:`to_dict`."""

    def to_dict(self) -> dict[str, float | bool]:
        """Field name → value, then verdict name → bool."""
        values = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        for name in self.verdicts:
            verdict = getattr(self, name)
            values[name] = bool(verdict() if callable(verdict) else verdict)
        return values

    def to_pandas(self):
        """A ``pandas.Series`` of :meth:`to_dict`, named after the record's class."""
        import pandas as pd

        return pd.Series(self.to_dict(), name=type(self).__name__)


def run_signal(run, name: str, metric: str) -> np.ndarray:
    """Signal ``name`` of ``run`` as floats; MetricError naming the metric if it is missing.

    Parameters
    ----------
    run : SimResult
        The run.
    name : str
        The signal.
    metric : str
        The metric, for the message.
    """
    if name not in run:
        raise MetricError(f"{metric} needs the signal {name!r}, which the run does not log")
    return np.asarray(run[name], dtype=float)


def maneuver_info(run, test, key: str, metric: str) -> float:
    """``key`` from the test's ``info``, else from the run's; MetricError if neither has it.

    Parameters
    ----------
    run : SimResult
        The run.
    test : Maneuver
        Its manoeuvre.
    key : str
        The info's key.
    metric : str
        The metric, for the message.
    """
    for source in (getattr(test, "info", None), getattr(run, "info", None)):
        if source and key in source:
            return float(source[key])
    name = getattr(test, "name", None) or "the run"
    raise MetricError(f"{metric} needs {key!r} of its manoeuvre; {name} does not record it")
