"""From a checked :class:`~vdc.scenarios.spec.ScenarioSpec` to the objects that run it.

Everything is built here once, before any scenario of a suite runs, so that a value out of its
range anywhere (a negative gain, a friction of zero, a manoeuvre setting the manoeuvre refuses)
stops the suite before the first run, with the file and table in the message. Controllers are
made by a factory, so that every run (each run of an FMVSS 126 series) starts from fresh ones.
"""

from __future__ import annotations

import copy
import dataclasses
import inspect
from collections.abc import Callable, Mapping
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from functools import partial

import numpy as np

from vdc.errors import ConfigError, did_you_mean
from vdc.maneuvers import Maneuver
from vdc.maneuvers.registry import MANEUVER_TYPES, ON_PLANT, PROCEDURE
from vdc.maneuvers.roads import RoadProfile, bump, iso8608_profile, wheel_road_inputs
from vdc.params import FullCarParams, load_toml, preset
from vdc.params.suspension import ROLL_FIELDS
from vdc.scenarios.plant_reuse import plant_key, reused_plant
from vdc.scenarios.registry import (
    ACTUATORS,
    CONTROLLERS,
    PLANTS,
    resolve,
)
from vdc.scenarios.spec import ComponentSpec, ScenarioSpec
from vdc.simulation.road_inputs import road_friction_schedules
from vdc.tires import MODELS as TIRES

__all__ = ["Assembled", "ScenarioRoad", "assemble", "level_road_plant", "numbers_from",
           "road_profiles"]

BUILD_ERRORS = (ValueError, TypeError)
"""What a constructor raises on a value out of range (ParameterError, ConfigError are
ValueErrors)."""


@dataclass
class Assembled:
    """A scenario ready to run.

    Parameters
    ----------
    spec : ScenarioSpec
        The scenario.
    tire : TireModel or None
        Its tyre.
    plant : Plant
        The plant with its actuators.
    make_controllers : callable
        Returns fresh controllers (by name) for a run.
    """

    spec: ScenarioSpec
    parameters: object
    """The vehicle (``VehicleParams``) or ride (``FullCarParams``) parameters."""
    tire: object | None
    vehicle_plant: object
    """The plant without actuators."""
    plant: object
    maneuver: Maneuver | None
    """``None`` for a procedure of several runs."""
    make_controllers: Callable[[], dict[str, object]]


def _fail(spec: ScenarioSpec, where: str, error: Exception | str) -> ConfigError:
    table = f"[{where}]" if where else "top level"
    return ConfigError(f"{spec.source}: {table}: {error}")


def _parameters(spec: ScenarioSpec):
    expected = resolve(PLANTS[spec.plant.kind].parameters)
    try:
        if spec.vehicle_file is not None:
            loaded = load_toml(expected, spec.vehicle_file)
        else:
            loaded = preset(spec.vehicle_preset)
        return _roll_following_suspension(loaded,
                                          dataclasses.replace(loaded, **spec.vehicle_settings))
    except BUILD_ERRORS as error:
        raise _fail(spec, "vehicle", error) from None


def _roll_following_suspension(loaded, parameters):
    """``parameters`` with its vehicle's roll values those of its suspension, where the car as
    loaded was one car (its roll values its suspension's) and the overrides left the roll
    values alone: a changed spring, bar or damper carries the roll with it (a sweep of the
    14-DOF car's dampers), a roll value set by the scenario stays (and the 14-DOF car refuses
    it if the suspension disagrees)."""
    if not isinstance(parameters, FullCarParams):
        return parameters
    one_car = not loaded.roll_disagreements()
    untouched = all(getattr(parameters.vehicle, f) == getattr(loaded.vehicle, f)
                    for f in ROLL_FIELDS)
    return parameters.with_roll_from_suspension() if one_car and untouched else parameters


def _tire(spec: ScenarioSpec, component: ComponentSpec | None):
    if component is None:
        return None
    try:
        return TIRES[component.kind](**component.settings)
    except BUILD_ERRORS as error:
        raise _fail(spec, component.where, error) from None


def _plant(spec: ScenarioSpec, parameters):
    """(the vehicle plant, the plant with its actuators), kept for the next run built from
    the same settings (:func:`vdc.scenarios.plant_reuse.reused_plant`); inside
    :func:`numbers_from`, the plant with actuators as the member of its template's family
    where one holds (:func:`vdc.plants.parametric.parametric_member`)."""
    vehicle_plant, plant = _own_plant(spec, parameters)
    template = _TEMPLATE.get()
    if template is None:
        return vehicle_plant, plant
    from vdc.plants.parametric import parametric_member

    try:
        _, template_plant = _own_plant(template, _parameters(template))
    except ConfigError:  # a template the scenario refuses: each run its own plant
        return vehicle_plant, plant
    member = parametric_member(template_plant, plant, _unit_of)
    return vehicle_plant, plant if member is None else member


def _own_plant(spec: ScenarioSpec, parameters):
    road = spec.road_profile if PLANTS[spec.plant.kind].takes_road else None
    key = plant_key(spec.plant.kind, spec.plant.settings, parameters,
                    *((None, None) if c is None else (c.kind, c.settings)
                      for c in (spec.tire, spec.tire_rear)), spec.actuators, road)
    return reused_plant(key, lambda: _built_plant(spec, parameters))


def _unit_of(path) -> str | None:
    """The unit of a plant's number by its path: its setting's, by the last name on the path
    (``("downstream", "vehicle", "mass")`` → ``kg``); ``None`` where no setting has it."""
    from vdc.scenarios.setting_units import setting_for

    name = next((part for part in reversed(path) if isinstance(part, str)), None)
    setting = None if name is None else setting_for(name)
    return None if setting is None else setting.unit


_TEMPLATE: ContextVar[ScenarioSpec | None] = ContextVar("numbers_from", default=None)


@contextmanager
def numbers_from(template: ScenarioSpec | None):
    """Scenarios assembled inside whose plant has ``template``'s structure with other numbers
    run as members of one family (:mod:`vdc.plants.parametric`): the numbers in which they
    differ are inputs of one set of expressions, so a sweep over a mass or a stiffness builds
    and compiles its plant once. What a sweep or a tune sets around its runs, the template its
    first sample (``None``: every plant its own).

    Parameters
    ----------
    template : ScenarioSpec or None
        The scenario whose plant is the family's template.
    """
    token = _TEMPLATE.set(template)
    try:
        yield
    finally:
        _TEMPLATE.reset(token)


def _built_plant(spec: ScenarioSpec, parameters):
    plant_type = PLANTS[spec.plant.kind]
    arguments = {plant_type.parameters_argument: parameters, **spec.plant.settings}
    if plant_type.takes_road and spec.road_profile is not None:
        arguments["road"] = road_profiles(spec)
    for key, component in (("tire", spec.tire), ("tire_rear", spec.tire_rear)):
        tire = _tire(spec, component)
        if tire is not None:
            arguments[key] = tire
    try:
        vehicle_plant = resolve(plant_type.plant)(**arguments)
    except BUILD_ERRORS as error:
        raise _fail(spec, "plant", error) from None
    from vdc.plants import series

    plant = vehicle_plant
    for name in reversed(spec.actuators):
        plant = series(resolve(ACTUATORS[name])(), plant)
    return vehicle_plant, plant


def level_road_plant(spec: ScenarioSpec):
    """The scenario's plant (with its actuators) on a level road: where FMVSS 126 measures
    the base amplitude A of a car whose series runs on the scenario's ``[road.profile]``
    (S7.6 characterises the car on the test surface, not on the road it is judged on).

    Parameters
    ----------
    spec : ScenarioSpec
        The checked scenario.
    """
    level = dataclasses.replace(spec, road_profile=None)
    return _plant(level, _parameters(level))[1]


def _on_road(spec: ScenarioSpec, test: Maneuver, plant, parameters) -> Maneuver:
    """The manoeuvre with the road's friction per wheel and its profile under the wheels."""
    signals, info, friction = dict(test.signals), dict(test.info), test.road_friction
    if spec.road_mu is not None:  # the road's friction replaces the manoeuvre's
        friction = dict(spec.road_mu)
        try:
            road_friction_schedules(plant, friction)
        except ConfigError as error:
            raise _fail(spec, "road", error) from None
        info["road_mu"] = dict(spec.road_mu)
    if spec.road_profile is not None:
        if not PLANTS[spec.plant.kind].takes_road:  # else the plant reads it under its wheels
            signals.update(_road_schedules(spec, test, plant, parameters))
        if "iso8608_class" in spec.road_profile:
            info["iso8608_class"] = str(spec.road_profile["iso8608_class"]).upper()
    return dataclasses.replace(test, signals=signals, info=info, road_friction=friction)


def _road_schedules(spec: ScenarioSpec, test: Maneuver, plant, parameters) -> dict:
    """The road-displacement schedules of a ride plant, which runs at the start speed."""
    left, right = road_profiles(spec)
    vehicle = getattr(parameters, "vehicle", parameters)
    quarter = "road_displacement" in plant.input_names
    roads = wheel_road_inputs(left, test.initial_speed, 0.0 if quarter else vehicle.wheelbase,
                              right, **({"corners": ("",)} if quarter else {}))
    absent = [name for name in roads if name not in plant.input_names]
    if absent:
        raise _fail(spec, "road.profile", f"the plant has no road inputs {absent}")
    return roads


def road_profiles(spec: ScenarioSpec) -> tuple[RoadProfile, RoadProfile]:
    """The left and right road profiles of ``spec`` (an ISO 8608 road from its seeds, or one
    cosine bump on a flat road, the same on both tracks).

    Parameters
    ----------
    spec : ScenarioSpec
        The checked scenario.
    """
    profile = spec.road_profile
    try:
        if "bump_height" in profile:
            shape = bump(profile["bump_height"], profile["bump_length"],
                         profile["bump_position"])
            flat = RoadProfile(np.concatenate([[0.0], shape.distance, [profile["length"]]]),
                               np.concatenate([[0.0], shape.height, [0.0]]))
            return flat, flat
        return tuple(iso8608_profile(profile["iso8608_class"], length=profile["length"],
                                     seed=profile[seed]) for seed in ("seed_left", "seed_right"))
    except BUILD_ERRORS as error:
        raise _fail(spec, "road.profile", error) from None


@dataclass(frozen=True)
class ScenarioRoad:
    """The road a previewing controller looks at: the left track and the speed [m/s].

    Parameters
    ----------
    profile : RoadProfile
        The left track.
    speed : float
        The speed [m/s].
    """

    profile: RoadProfile
    speed: float


def _maneuver(spec: ScenarioSpec, plant, parameters) -> Maneuver | None:
    component = spec.maneuver
    kind_type = MANEUVER_TYPES[component.kind]
    if kind_type.form == PROCEDURE:
        if spec.road_mu is not None and len(set(spec.road_mu.values())) != 1:
            raise _fail(spec, "road", "the FMVSS 126 series runs on one friction under all "
                                      "wheels")
        return None
    function = kind_type.function()
    if kind_type.form == ON_PLANT:  # measured on the plant (the fishhook's amplitude)
        function = partial(function, plant)
    takes_vehicle = "vehicle" in inspect.signature(function).parameters
    try:
        test = function(**component.settings,
                        **({"vehicle": parameters} if takes_vehicle else {}))
    except BUILD_ERRORS as error:
        raise _fail(spec, component.where, error) from None
    return _on_road(spec, test, plant, parameters)


def _controller_factory(spec: ScenarioSpec, parameters, vehicle_plant, test):
    """A function that builds fresh controllers of ``spec`` at each call."""
    classes = {name: resolve(CONTROLLERS[c.kind].cls) for name, c in spec.controllers.items()}
    road: list[ScenarioRoad] = []  # built on first use, shared by every run's controllers

    def wiring(name: str) -> dict[str, object]:
        component = spec.controllers[name]
        wired = CONTROLLERS[component.kind].wired
        supplied: dict[str, object] = {}
        if "vehicle" in wired:
            design = CONTROLLERS[component.kind].design_vehicle
            supplied["vehicle"] = vehicle_plant.bicycle_parameters() if design else parameters
        if "path" in wired:
            if test is None or test.path is None:
                raise _fail(spec, component.where, "a path-following driver needs a "
                                                   "manoeuvre with a path")
            supplied["path"] = test.path
        if "params" in wired:  # the ride parameters (the 14-DOF car's own, not its vehicle)
            supplied["params"] = getattr(vehicle_plant, "params", parameters)
        if "plant" in wired:
            supplied["plant"] = vehicle_plant
        if "road" in wired:
            if spec.road_profile is None or test is None:
                raise _fail(spec, component.where, "a previewing controller needs a [road."
                                                   "profile] and a manoeuvre")
            if not road:
                road.append(ScenarioRoad(road_profiles(spec)[0], test.initial_speed))
            supplied["road"] = road[0]
        return supplied

    def make() -> dict[str, object]:
        controllers = {}
        for name, cls in classes.items():
            component = spec.controllers[name]
            try:  # settings copied: a nested settings object may carry run-time state
                built = cls(**wiring(name), **copy.deepcopy(component.settings))
            except BUILD_ERRORS as error:
                raise _fail(spec, component.where, error) from None
            if isinstance(built, Mapping):  # a chain: sensors, estimators, the controller
                controllers.update({f"{name}.{block}": c for block, c in built.items()})
            else:
                controllers[name] = built
        return controllers

    return make


def _check_figure_signals(spec: ScenarioSpec, plant, controllers) -> None:
    """Every signal ``[figures]`` names is one of the run's (a ConfigError before any run)."""
    known = {*plant.state_names, *plant.input_names, *plant.output_names,
             *(name for c in controllers.values()
               for name in getattr(c, "published_names", ()) or ())}
    for name in spec.figure_signals:
        if name not in known:
            raise ConfigError(f"{spec.source}: [figures] signals: {name!r} is no signal of "
                              f"this run.{did_you_mean(name, sorted(known))}")


def assemble(spec: ScenarioSpec) -> Assembled:
    """Build the parameters, tyres, plant, manoeuvre and controllers of ``spec``.

    Parameters
    ----------
    spec : ScenarioSpec
        The checked scenario.

    Raises
    ------
    ConfigError
        Naming the file and table of the first thing that does not fit.

    """
    given = _parameters(spec)
    vehicle_plant, plant = _plant(spec, given)
    # the car as the plant runs it (its cornering stiffness its tyres' where they rule): what
    # the manoeuvres, drivers and controllers know of it
    parameters = getattr(vehicle_plant, "vehicle", given)
    test = _maneuver(spec, plant, parameters)
    make = _controller_factory(spec, parameters, vehicle_plant, test)
    _check_figure_signals(spec, plant, make())  # every controller once: a bad setting
    return Assembled(spec, parameters, getattr(vehicle_plant, "tire", None), vehicle_plant,
                     plant, test, make)
