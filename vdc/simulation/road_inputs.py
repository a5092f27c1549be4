"""The road's friction written onto a plant's inputs: the one place that does it.

A manoeuvre (or a scenario's road) gives the friction coefficient μ [-] under the wheels, as
``road_friction``: one value or schedule for all of them, or wheel → value or schedule. The
plant declares which of its inputs are the road's friction and under which wheels
(:attr:`vdc.plants.base.Plant.road_friction_inputs`: ``mu_fl`` … of a four-wheel plant,
``mu`` of a bicycle, ``mu_front``/``mu_rear`` of a longitudinal model). No rule reads a role
from a name.
"""

from __future__ import annotations

from collections.abc import Mapping

from vdc.conventions import WHEELS
from vdc.errors import ConfigError
from vdc.plants.base import Plant

__all__ = ["road_friction_schedules"]


def road_friction_schedules(plant: Plant, road_friction) -> dict[str, object]:
    """Plant input → its schedule for the road friction ``road_friction`` (see the module
    text); empty for ``None``.

    ConfigError where the plant has no road friction input (the value would be ignored), where
    a mapping names a wheel that is none of :data:`~vdc.conventions.WHEELS` or leaves out a
    wheel the plant has a road under, and where one input is the road under wheels given
    different values (a split road on a bicycle).

    Parameters
    ----------
    plant : Plant
        The plant.
    road_friction : float, schedule, mapping or None
        The manoeuvre's road friction.
    """
    if road_friction is None:
        return {}
    inputs = plant.road_friction_inputs
    if not inputs:
        raise ConfigError(f"{type(plant).__name__} has no road friction input: the road "
                          f"friction μ = {road_friction!r:.60} would be ignored")
    if not isinstance(road_friction, Mapping):
        return dict.fromkeys(inputs, road_friction)
    unknown = sorted(set(road_friction) - set(WHEELS))
    if unknown:
        raise ConfigError(f"road friction is given for {unknown}; the wheels are {WHEELS}")
    schedules = {}
    for name, wheels in inputs.items():
        missing = [w for w in wheels if w not in road_friction]
        if missing:
            raise ConfigError(f"road friction gives no value for the wheels {missing}, whose "
                              f"road is {type(plant).__name__}'s input {name!r}")
        values = [road_friction[w] for w in wheels]
        if any(value is not values[0] and value != values[0] for value in values[1:]):
            given = dict(zip(wheels, values, strict=True))
            raise ConfigError(f"{type(plant).__name__}'s input {name!r} is one road under the "
                              f"wheels {list(wheels)}, given different friction {given}: it "
                              "needs a plant with a road under each wheel (PlanarVehicle)")
        schedules[name] = values[0]
    return schedules
