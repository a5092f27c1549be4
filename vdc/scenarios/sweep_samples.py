"""Samples of named scenario parameters for :func:`vdc.scenarios.sweep.sweep`: full grids, Latin
hypercube and Monte Carlo designs, reproducible from a seed.

A parameter is named by its path in the scenario file, ``"road.mu"``,
``"maneuver.speed_kph"``, ``"vehicle.mass"``, ``"controllers.abs.slip_release"``; a sample is
a mapping path → value. The Latin hypercube is scipy's (McKay, Beckman, Conover 1979:
each parameter's range cut into n equal strata, one sample in each, the strata paired at
random); Monte Carlo samples are independent and uniform over each range.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Mapping, Sequence

import numpy as np

from vdc.errors import ConfigError, ParameterError

__all__ = ["grid", "latin_hypercube", "monte_carlo", "parse_values"]


def _names(parameters: Mapping) -> list[str]:
    if not parameters:
        raise ConfigError("a sweep needs at least one parameter")
    for name in parameters:
        if not isinstance(name, str) or not name or any(not part for part in name.split(".")):
            raise ConfigError(f"a parameter is a path in the scenario file such as "
                              f"'road.mu'; got {name!r}")
    return list(parameters)


def grid(values: Mapping[str, Sequence]) -> list[dict]:
    """Every combination of the given values, the last parameter varying fastest.

    Parameters
    ----------
    values : mapping of str to sequence
        Parameter path → its values.
    """
    names = _names(values)
    for name in names:
        if isinstance(values[name], str) or not len(values[name]):
            raise ConfigError(f"grid values of {name!r} must be a non-empty sequence; got "
                              f"{values[name]!r}")
    return [dict(zip(names, combination, strict=True))
            for combination in itertools.product(*(values[n] for n in names))]


def _ranges(ranges: Mapping[str, tuple[float, float]]) -> tuple[list[str], np.ndarray]:
    names = _names(ranges)
    bounds = []
    for name in names:
        try:
            low, high = (float(v) for v in ranges[name])
        except (TypeError, ValueError):
            raise ParameterError(f"the range of {name!r} must be (low, high); got "
                                 f"{ranges[name]!r}") from None
        if not (math.isfinite(low) and math.isfinite(high) and low < high):
            raise ParameterError(f"the range of {name!r} must be finite with low < high; got "
                                 f"({low}, {high})")
        bounds.append((low, high))
    return names, np.array(bounds)


def _count(samples: int) -> int:
    if isinstance(samples, bool) or not isinstance(samples, int) or samples < 1:
        raise ParameterError(f"samples must be a whole number >= 1; got {samples!r}")
    return samples


def latin_hypercube(ranges: Mapping[str, tuple[float, float]], samples: int,
                    seed: int | None = 0) -> list[dict]:
    """``samples`` points of a Latin hypercube over the ranges (low, high) of each parameter.

    Parameters
    ----------
    ranges : mapping of str to (float, float)
        Parameter path → (low, high).
    samples : int
        Number of points.
    seed : int or None
        The seed.
    """
    from scipy.stats import qmc

    names, bounds = _ranges(ranges)
    unit = qmc.LatinHypercube(d=len(names), seed=seed).random(_count(samples))
    points = qmc.scale(unit, bounds[:, 0], bounds[:, 1])
    return [dict(zip(names, map(float, row), strict=True)) for row in points]


def monte_carlo(ranges: Mapping[str, tuple[float, float]], samples: int,
                seed: int | None = 0) -> list[dict]:
    """``samples`` independent points, uniform over the ranges (low, high).

    Parameters
    ----------
    ranges : mapping of str to (float, float)
        Parameter path → (low, high).
    samples : int
        Number of points.
    seed : int or None
        The seed.
    """
    names, bounds = _ranges(ranges)
    generator = np.random.default_rng(seed)
    points = generator.uniform(bounds[:, 0], bounds[:, 1], size=(_count(samples), len(names)))
    return [dict(zip(names, map(float, row), strict=True)) for row in points]


def parse_values(text: str) -> list:
    """Values from the command line: ``"0.2:0.9:8"`` (8 values from 0.2 to 0.9), or a list
    ``"60,80,100"`` (whole numbers stay integers, others are floats, else words).

    Parameters
    ----------
    text : str
        The values as written.
    """
    text = text.strip()
    if ":" in text:
        parts = text.split(":")
        try:
            low, high, count = float(parts[0]), float(parts[1]), int(parts[2])
        except (ValueError, IndexError):
            raise ConfigError(f"a range is LOW:HIGH:COUNT such as 0.2:0.9:8; got {text!r}") \
                from None
        if len(parts) != 3 or count < 1:
            raise ConfigError(f"a range is LOW:HIGH:COUNT with COUNT >= 1; got {text!r}")
        if not (np.isfinite(low) and np.isfinite(high)):
            raise ConfigError(f"a range needs finite LOW and HIGH; got {text!r}")
        return [float(v) for v in np.linspace(low, high, count)]
    values = [item.strip() for item in text.split(",") if item.strip()]
    if not values:
        raise ConfigError("no values given")
    try:
        numbers = [int(v) if v.lstrip("+-").isdigit() else float(v) for v in values]
    except ValueError:
        return values
    if not all(np.isfinite(numbers)):
        raise ConfigError(f"values must be finite numbers; got {text!r}")
    return numbers
