"""Checks of a closed-loop run shared by the numeric and the fused loop: schedules sampled and
validated, stop conditions, non-finite states named."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from vdc.errors import ConfigError, SimulationError
from vdc.plants.base import Plant

__all__ = ["Schedule", "evaluate_schedule", "first_stop", "raise_non_finite",
           "require_positive_parameter"]

Schedule = float | Callable[[np.ndarray], np.ndarray]
"""A constant, or a vectorised function of time [s]."""


def evaluate_schedule(schedule: Schedule, time: np.ndarray, name: str) -> np.ndarray:
    """The schedule's values at ``time``: a number, or a function giving one value per time
    (or one value for all); anything else is a ConfigError naming the schedule.

    Parameters
    ----------
    schedule : float or callable
        The schedule.
    time : numpy.ndarray
        The times [s].
    name : str
        Its name, for the message.
    """
    try:
        if not callable(schedule):
            values = np.full(time.shape, float(schedule))
        else:
            values = np.asarray(schedule(time), dtype=float)
            if values.shape != time.shape:
                values = np.broadcast_to(values, time.shape)
    except (TypeError, ValueError) as error:
        raise ConfigError(f"schedule {name!r} must give a number per time of an array of "
                          f"shape {time.shape}; it failed with: {error}") from None
    if not np.isfinite(values).all():
        raise SimulationError(f"schedule {name!r} is not finite at t = {time[0]:.4f} s")
    return values


def require_positive_parameter(values: np.ndarray, name: str, time: np.ndarray) -> None:
    """A parameter input (road friction μ) must stay > 0: at μ ≤ 0 the tyres give no force
    and the states fail far from the cause.

    Parameters
    ----------
    values : numpy.ndarray
        The parameter's values.
    name : str
        Its name.
    time : numpy.ndarray
        Their times [s].
    """
    bad = ~(values > 0)
    if np.any(bad):
        step = int(np.argmax(bad))
        raise SimulationError(f"schedule {name!r} is a parameter of the plant and must be > 0; "
                              f"got {float(values[step])!r} at t = {time[step]:.4f} s")


def raise_non_finite(plant: Plant, states: np.ndarray, time: np.ndarray) -> None:
    """SimulationError naming the first state that is not finite in ``states`` (n_x, steps)
    and the time [s] of its column.

    Parameters
    ----------
    plant : Plant
        The plant.
    states : numpy.ndarray
        (n_x, steps) states.
    time : numpy.ndarray
        The columns' times [s].
    """
    bad = ~np.isfinite(states)
    step = int(np.argmax(bad.any(axis=0)))
    name = plant.state_names[int(np.argmax(bad[:, step]))]
    raise SimulationError(f"state {name!r} became non-finite at t = {time[step]:.4f} s")


def first_stop(stop, time, names, y) -> tuple[int, object] | None:
    """(column, condition) of the first column of outputs ``y`` where one of the ``stop``
    conditions holds, or None.

    Parameters
    ----------
    stop : sequence of callable
        Conditions on the outputs by name.
    time : numpy.ndarray
        The columns' times [s].
    names : sequence of str
        The output names.
    y : numpy.ndarray
        The outputs, one column per step.
    """
    if not stop:
        return None
    signals = {name: y[i] for i, name in enumerate(names)}
    first = None
    for condition in stop:
        hits = np.flatnonzero(np.asarray(condition(time, signals), dtype=bool))
        if hits.size and (first is None or hits[0] < first[0]):
            first = (int(hits[0]), condition)
    return first
