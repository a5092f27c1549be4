"""Per-step inputs of the predictive controllers, checked before any solver runs.

Bounds by signal name, state/reference/disturbance vectors and trajectories (by name or as
arrays, every entry finite), and the references over a horizon for a controller step. Shared
by :class:`controllers.predictive.mpc.LinearMPC` and
:class:`controllers.predictive.nmpc.NonlinearMPC`.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence

import numpy as np

from vdc.errors import ConfigError, ParameterError, did_you_mean

__all__ = ["bounds_by_name", "horizon_references", "trajectory", "vector"]


def bounds_by_name(name, spec, names) -> tuple[np.ndarray, np.ndarray]:
    """Lower/upper vectors (default ∓inf) from {name: (low, high)}; lower > upper is an error.

    Parameters
    ----------
    name : str
        What the bounds are of, for the message.
    spec : mapping of str to (float, float) or None
        Name → (low, high).
    names : sequence of str
        The names in vector order.
    """
    lower = np.full(len(names), -np.inf)
    upper = np.full(len(names), np.inf)
    for signal, pair in (spec or {}).items():
        if signal not in names:
            raise ConfigError(f"{name} names {signal!r}, not one of {tuple(names)}."
                              f"{did_you_mean(str(signal), names)}")
        try:
            low, high = (float(v) for v in pair)
        except (TypeError, ValueError) as error:
            raise ParameterError(f"{name}[{signal!r}] must be a (lower, upper) pair; got "
                                 f"{pair!r}") from error
        if math.isnan(low) or math.isnan(high) or low > high:
            raise ParameterError(f"{name}[{signal!r}]: lower {low} must not exceed upper "
                                 f"{high} (and neither may be NaN)")
        index = list(names).index(signal)
        lower[index], upper[index] = low, high
    return lower, upper


def trajectory(name, value, names, length) -> np.ndarray:
    """(length, len(names)) array from None, {name: scalar or sequence}, or an array.

    Every entry must be finite: a NaN reference is an error before any solver runs.

    Parameters
    ----------
    name : str
        What it is, for the message.
    value : None, mapping or array_like
        The trajectory.
    names : sequence of str
        The columns.
    length : int
        The rows.
    """
    if value is None:
        return np.zeros((length, len(names)))
    if isinstance(value, Mapping):
        table = np.zeros((length, len(names)))
        for signal, entry in value.items():
            if signal not in names:
                raise ConfigError(f"{name} names {signal!r}, not one of {tuple(names)}."
                                  f"{did_you_mean(str(signal), names)}")
            column = np.broadcast_to(np.asarray(entry, dtype=float), (length,)) if np.ndim(
                entry) == 0 else np.asarray(entry, dtype=float)
            if column.shape != (length,):
                raise ParameterError(f"{name}[{signal!r}] must be a scalar or hold {length} "
                                     f"values; got shape {column.shape}")
            table[:, list(names).index(signal)] = column
    else:
        table = np.asarray(value, dtype=float)
        if table.ndim == 1:
            if table.shape != (len(names),):
                raise ParameterError(f"{name} must hold {len(names)} values for "
                                     f"{tuple(names)}; got shape {table.shape}")
            table = np.broadcast_to(table, (length, len(names)))
        if table.shape != (length, len(names)):
            raise ParameterError(f"{name} must have shape ({length}, {len(names)}) for "
                                 f"{tuple(names)}; got {table.shape}")
    if not np.all(np.isfinite(table)):
        raise ParameterError(f"{name} holds NaN or inf; every reference must be finite")
    return table


def vector(name: str, value, names: Sequence[str]) -> np.ndarray:
    """One finite value per name, from a vector of that length or a mapping by name.

    Parameters
    ----------
    name : str
        What it is, for the message.
    value : array_like or mapping
        The values.
    names : sequence of str
        The names in vector order.
    """
    if isinstance(value, np.ndarray) and value.shape == (len(names),):
        candidate = value.astype(float, copy=False)
    elif isinstance(value, Mapping) and len(value) == len(names) and all(
            n in value for n in names):
        candidate = np.array([value[n] for n in names], dtype=float)
    else:
        return trajectory(name, value, names, 1)[0]
    if not np.isfinite(candidate).all():
        return trajectory(name, value, names, 1)[0]  # raises, naming the bad entry
    return candidate


def horizon_references(
    reference_trajectory: Callable | None, t: float, dt: float, horizon: int,
    state_names: Sequence[str], input_names: Sequence[str], r: Mapping[str, float],
) -> tuple[dict, dict]:
    """References over the horizon for a controller step, by name.

    With ``reference_trajectory(times) -> {name: values}`` the states are sampled at
    t + k dt, k = 0..N, the inputs at k = 0..N−1; without it the constants
    ``<name>_reference`` of ``r`` are used. A name that is neither a state nor a commanded
    input is an error.

    Parameters
    ----------
    reference_trajectory : callable or None
        ``times → {name: values}``.
    t : float
        The sample's time [s].
    dt : float
        The controller's sample time [s].
    horizon : int
        N.
    state_names, input_names : sequence of str
        The model's names.
    r : mapping of str to float
        The sample's references.
    """
    if reference_trajectory is None:
        return ({k: float(r[f"{k}_reference"]) for k in state_names if f"{k}_reference" in r},
                {k: float(r[f"{k}_reference"]) for k in input_names if f"{k}_reference" in r})
    wanted = dict(reference_trajectory(t + dt * np.arange(horizon + 1)))
    unknown = set(wanted) - set(state_names) - set(input_names)
    if unknown:
        raise ConfigError(f"reference_trajectory gives {sorted(unknown)}, which are neither "
                          f"states {tuple(state_names)} nor commanded inputs {tuple(input_names)}")
    return ({k: np.asarray(v, dtype=float)[:horizon + 1] for k, v in wanted.items()
             if k in state_names},
            {k: np.asarray(v, dtype=float)[:horizon] for k, v in wanted.items()
             if k in input_names})
