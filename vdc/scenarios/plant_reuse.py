"""Plants kept between the runs of one process: a sweep over road μ builds its car once.

A plant object costs about 90 ms to build before its first step (its CasADi functions), and
its compiled functions and fused loops are kept beside it (:mod:`vdc.simulation.object_cache`),
so a new object per run of a sweep pays the build and the compile again every run. A plant
holds no state of a run (its expressions are pure), so two runs whose plants are built from
the same settings may share one object: :func:`reused_plant` keeps the last
:data:`PLANTS_KEPT` by what they are built from — the plant type and settings, the car's
parameters as loaded, the tyre models' settings (a tyre file by its path, size and time of
change, so an edited file builds anew) and the actuators. What a run varies that reaches the
plant as an input (road μ, the manoeuvre, the controllers) leaves the plant as it is; a changed
mass or stiffness is another plant, which inside a sweep runs as a member of its first plant's
family, the numbers in which they differ inputs of one set of expressions
(:mod:`vdc.plants.parametric`, :func:`vdc.scenarios.assembly.numbers_from`), and elsewhere
loads the compiled functions of the first with its own numbers
(:func:`vdc.compiled.lift_constants`).
"""

from __future__ import annotations

import os
from collections import OrderedDict
from collections.abc import Callable
from pathlib import Path

__all__ = ["PLANTS_KEPT", "plant_key", "reused_plant"]

PLANTS_KEPT = 4
"""Plants kept (the most recently used)."""

_KEPT: OrderedDict = OrderedDict()


def _stamped(value):
    """A setting as a key: a file it names with its size and time of change, a table or list
    with its entries stamped, anything else by its representation."""
    if isinstance(value, dict):
        return tuple(sorted((str(k), _stamped(v)) for k, v in value.items()))
    if isinstance(value, (list, tuple)):
        return tuple(_stamped(v) for v in value)
    if isinstance(value, (str, os.PathLike)) and Path(value).is_file():
        status = Path(value).stat()
        return (str(Path(value).resolve()), status.st_size, status.st_mtime_ns)
    return repr(value)


def plant_key(*parts) -> tuple:
    """A hashable key of what a plant is built from (settings, parameters, tyre files).

    Parameters
    ----------
    parts : object
        What the plant is built from: mappings, sequences, dataclasses, file paths.
    """
    return tuple(_stamped(part) for part in parts)


def reused_plant(key: tuple, build: Callable[[], tuple]) -> tuple:
    """The plants ``build()`` makes for ``key``, built once and kept (:data:`PLANTS_KEPT`).

    Parameters
    ----------
    key : tuple
        :func:`plant_key` of what the plants are built from.
    build : callable
        Builds them (called only for a key not kept; an error it raises is not kept).
    """
    if key in _KEPT:
        _KEPT.move_to_end(key)
        return _KEPT[key]
    built = build()
    _KEPT[key] = built
    while len(_KEPT) > PLANTS_KEPT:
        _KEPT.popitem(last=False)
    return built
