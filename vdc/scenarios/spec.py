"""A scenario as data: what a scenario file (TOML) holds, read strictly.

A scenario names its vehicle (a preset or a parameter file, with fields overridden), its
tyres, plant and actuators, the manoeuvre (km/h and degrees, as the test standards give them,
converted once by the manoeuvre), the road, the controllers with their settings, the
simulation's duration and plant step, and the metrics with their requirements. Every key is
checked here or when the scenario is assembled (:mod:`vdc.scenarios.assembly`), before
anything runs; the file format is documented in ``docs/scenarios.md``.
"""

from __future__ import annotations

import dataclasses
import re
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from vdc.conventions import WHEELS
from vdc.errors import ConfigError, TirFormatError, did_you_mean
from vdc.maneuvers import road_friction_settings
from vdc.maneuvers.registry import MANEUVER_TYPES, ON_PLANT, PROCEDURE
from vdc.maneuvers.roads import ISO8608_CLASSES
from vdc.params import load_toml, preset
from vdc.plants.base import INTEGRATORS
from vdc.scenarios.measures import get_measure
from vdc.scenarios.metric import Tolerance
from vdc.scenarios.registry import (
    ACTUATORS,
    CONTROLLERS,
    PLANTS,
    resolve,
)
from vdc.scenarios.tables import Table, check_options, settable_defaults
from vdc.simulation.run_log import MAX_PLANT_STEPS
from vdc.simulation.wiring import DEFAULT_PLANT_STEP
from vdc.tires import MODELS as TIRES
from vdc.tires.mf_tire import tir_path

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python 3.10 only
    import tomli as tomllib

__all__ = ["ComponentSpec", "MetricSpec", "ScenarioSpec", "load_spec", "parse_spec", "read_toml"]

@dataclass(frozen=True)
class ComponentSpec:
    """A named kind of thing (a tyre model, a plant, a controller type) and its settings.

    Parameters
    ----------
    kind : str
        The kind's name (``magic_formula``, ``planar``, ``abs_rule``, ...).
    """

    kind: str
    settings: dict[str, Any] = field(default_factory=dict)
    """Checked and converted (a number is a float, a list a tuple, a sub-table a dataclass)."""
    where: str = ""
    """The table it was read from (for errors raised when it is built)."""


@dataclass(frozen=True)
class MetricSpec:
    """One metric: the measure that computes it, its options, requirement and tolerance.

    Parameters
    ----------
    name : str
        The metric's name in the scenario.
    compute : str
        The measure that computes it (:func:`vdc.scenarios.measures.get_measure`).
    options : dict
        The measure's options.
    at_most, at_least : float, optional
        The requirement's limits.
    """

    name: str
    compute: str
    options: dict[str, Any] = field(default_factory=dict)
    at_most: float | None = None
    at_least: float | None = None
    tolerance: Tolerance | None = None
    """``None``: the measure's own tolerance."""


@dataclass(frozen=True)
class ScenarioSpec:
    """Everything a scenario run needs, checked.

    Parameters
    ----------
    name : str
        The scenario's name.
    description : str
        What it shows.
    source : str
        Its file (or ``built-in``).
    vehicle_preset : str or None
        The vehicle preset it starts from.
    vehicle_file : path or None
        A vehicle TOML file it starts from instead.
    tire, tire_rear : ComponentSpec or None
        The front and rear tyre models (None: the plant's default; the rear as the front).
    plant : ComponentSpec
        The plant.
    actuators : tuple of str
        The actuators put in series before it, by name.
    maneuver : ComponentSpec
        The manoeuvre.
    road_mu : dict of str to float, or None
        The road's friction under each wheel [-].
    road_profile : dict or None
        The road's profile settings (an ISO 8608 class with its seeds, or a bump).
    controllers : dict of str to ComponentSpec
        The controllers by name.
    duration : float or None
        The run's length [s] (default: the manoeuvre's).
    plant_step : float or None
        The plant step [s] (``None``: the integrator's default,
        :func:`vdc.simulation.wiring.default_plant_step`).
    integrator : str
        The plant's integrator.
    stop_at_standstill : bool
        End the run when the car stops.
    metrics : tuple of MetricSpec
        The metrics with their requirements.
    figure_signals : tuple of str
        The signals of the scenario's own figure.
    """

    name: str
    description: str
    source: str
    vehicle_preset: str | None
    vehicle_file: Path | None
    vehicle_settings: dict[str, Any]
    """Checked field overrides of the parameter set."""
    tire: ComponentSpec | None
    tire_rear: ComponentSpec | None
    plant: ComponentSpec
    actuators: tuple[str, ...]
    maneuver: ComponentSpec
    road_mu: dict[str, float] | None
    road_profile: dict[str, Any] | None
    controllers: dict[str, ComponentSpec]
    duration: float | None
    plant_step: float | None
    integrator: str
    stop_at_standstill: bool
    metrics: tuple[MetricSpec, ...]
    figure_signals: tuple[str, ...]


def _component(table: Table | None, kind_key: str, valid, options_of, owner: str
               ) -> ComponentSpec | None:
    """``kind_key`` chosen from ``valid``; the other keys checked against ``options_of(kind)``."""
    if table is None:
        return None
    kind = table.choice(kind_key, valid)
    settings = check_options(table, table.rest(), options_of(kind), f"{owner} {kind!r}")
    return ComponentSpec(kind, settings, table.path)


def _tire(table: Table | None, folder: Path | None) -> ComponentSpec | None:
    """A [tire] table; a ``.tir`` file is found relative to the scenario's folder, else it
    must be the name of a file shipped with vdc."""
    component = _component(table, "model", TIRES, lambda kind: settable_defaults(TIRES[kind]),
                           "tyre model")
    if component is None or component.kind != "tir":
        return component
    file = component.settings.get("file", settable_defaults(TIRES["tir"])["file"])
    beside = (folder or Path.cwd()) / file
    try:
        path = tir_path(beside if beside.is_file() else file)
    except TirFormatError as error:
        raise table.error("file", str(error)) from None
    return ComponentSpec(component.kind, {**component.settings, "file": str(path)},
                         component.where)


def _road(table: Table | None):
    if table is None:
        return None, None
    mu = None
    if table.has("mu") and isinstance(table.data["mu"], dict):
        wheels = table.table("mu")
        mu = {w: wheels.positive(w) for w in WHEELS}
        wheels.finish()
    elif table.has("mu"):
        mu = dict.fromkeys(WHEELS, table.positive("mu"))
    profile = table.table("profile")
    road_profile = None
    if profile is not None and profile.has("bump_height"):  # one cosine bump, both tracks
        road_profile = {
            "bump_height": profile.positive("bump_height"),
            "bump_length": profile.positive("bump_length", 2.0),
            "bump_position": profile.positive("bump_position", 5.0),
            "length": profile.positive("length", 100.0),
        }
        profile.finish()
    elif profile is not None:
        road_profile = {
            "iso8608_class": profile.choice("iso8608_class", ISO8608_CLASSES),
            "length": profile.positive("length", 400.0),
            "seed_left": profile.get("seed_left", "integer", 1),
            "seed_right": profile.get("seed_right", "integer", 2),
        }
        profile.finish()
    table.finish()
    return mu, road_profile


def _metric(name: str, table: Table) -> MetricSpec:
    compute = table.get("compute", "string", name)
    try:
        measure = get_measure(compute)
    except ConfigError as error:
        raise table.error("compute", str(error)) from None
    at_most = table.get("at_most", "number", None)
    at_least = table.get("at_least", "number", None)
    tolerance = None
    limits = table.table("tolerance")
    if limits is not None:
        absolute = limits.get("absolute", "number", 0.0)
        relative = limits.get("relative", "number", 0.0)
        for key, value in (("absolute", absolute), ("relative", relative)):
            if value < 0:
                raise limits.error(key, f"must be >= 0; found {value!r}")
        limits.finish()
        tolerance = Tolerance(absolute=absolute, relative=relative)
    options = check_options(table, table.rest(), measure.options, f"measure {measure.name!r}")
    if "signal" in measure.options and not options.get("signal", measure.options["signal"]):
        raise table.error("signal", f"measure {measure.name!r} needs signal = \"NAME\" (a "
                                    "signal of the run)")
    return MetricSpec(name, measure.name, options, at_most, at_least, tolerance)


def _vehicle(top: Table, plant_kind: str, folder: Path | None):
    """(preset, file, checked field overrides) of the [vehicle] table."""
    vehicle = top.table("vehicle", required=True)
    name = vehicle.get("preset", "string", None)
    file = vehicle.get("file", "string", None)
    if (name is None) == (file is None):
        raise vehicle.error(None, "give exactly one of preset = \"NAME\" or file = \"PATH\"")
    expected = resolve(PLANTS[plant_kind].parameters)
    path = None
    if file is not None:
        path = (folder or Path.cwd()) / file
        if not path.is_file():
            raise vehicle.error("file", f"no such parameter file {str(path)!r}")
    else:
        try:
            found = preset(name)
        except ConfigError as error:
            raise vehicle.error("preset", str(error)) from None
        if not isinstance(found, expected):
            raise vehicle.error("preset", f"{name!r} is a {type(found).__name__}; plant "
                                f"{plant_kind!r} takes a {expected.__name__}")
    given = vehicle.rest()
    overrides = check_options(vehicle, given, settable_defaults(expected), expected.__name__)
    if any(dataclasses.is_dataclass(value) for value in overrides.values()):
        try:
            loaded = found if file is None else load_toml(expected, path)
        except (ValueError, TypeError) as error:  # ConfigError and ParameterError among them
            raise vehicle.error("file", str(error)) from None
        overrides = {key: _onto(getattr(loaded, key), value, given[key])
                     for key, value in overrides.items()}
    return name, path, overrides


def _onto(loaded, checked, given):
    """A sub-table's values on the loaded set's own (``[vehicle.front] damping = 1300`` changes
    the preset's or file's front dampers and keeps its springs), not on the class defaults
    that :func:`check_options` replaced them on."""
    if not dataclasses.is_dataclass(checked):
        return checked
    return dataclasses.replace(loaded, **{name: _onto(getattr(loaded, name),
                                                      getattr(checked, name), given[name])
                                          for name in given})


def _plant(top: Table) -> tuple[ComponentSpec, tuple[str, ...]]:
    plant = top.table("plant", required=True)
    kind = plant.choice("model", PLANTS)
    actuators = plant.strings("actuators", ())
    for actuator in actuators:
        if actuator not in ACTUATORS:
            raise plant.error("actuators", f"unknown actuator {actuator!r}."
                              f"{did_you_mean(actuator, ACTUATORS)} Valid: "
                              f"{', '.join(ACTUATORS)}")
    plant_type = PLANTS[kind]
    wired = (plant_type.parameters_argument, "tire", "tire_rear")
    settings = check_options(plant, plant.rest(),
                             settable_defaults(resolve(plant_type.plant), wired),
                             f"plant {kind!r}")
    return ComponentSpec(kind, settings, plant.path), actuators


def _maneuver_options(kind: str) -> dict[str, object]:
    kind_type = MANEUVER_TYPES[kind]
    if kind_type.form == PROCEDURE:
        return dict(kind_type.options)
    wired = ("plant", "vehicle") if kind_type.form == ON_PLANT else ("vehicle",)
    return settable_defaults(kind_type.function(), wired)


def is_procedure(kind: str) -> bool:
    """Whether the manoeuvre ``kind`` is a test procedure of several runs (FMVSS 126)."""
    return MANEUVER_TYPES[kind].form == PROCEDURE


def _controller_options(kind: str) -> dict[str, object]:
    controller = CONTROLLERS[kind]
    return settable_defaults(resolve(controller.cls), controller.wired)


SCENARIO_NAME = re.compile(r"[A-Za-z0-9_-][A-Za-z0-9_.-]{0,99}")
"""What a scenario's name may be: it becomes file names in the output folder."""


def parse_spec(data: dict[str, Any], source: str, folder: Path | None = None) -> ScenarioSpec:
    """Check a scenario's tables and return its :class:`ScenarioSpec`.

    Parameters
    ----------
    data
        The scenario file's content (as ``tomllib`` reads it).
    source
        Its name in error messages (the file path).
    folder
        Where relative paths (a vehicle ``file``) are resolved (default: the working folder).
    """
    top = Table(data, source)
    name = top.get("name", "string")
    if not SCENARIO_NAME.fullmatch(name):
        raise top.error("name", f"{name!r}: a scenario name names its output files, so it is "
                                f"letters, digits, '_', '-' and '.' only, not starting with "
                                f"'.' (at most 100)")
    description = top.get("description", "string", "")
    plant, actuators = _plant(top)
    preset_name, vehicle_file, vehicle_settings = _vehicle(top, plant.kind, folder)
    tire, tire_rear = (
        _tire(top.table(key), folder) for key in ("tire", "tire_rear"))
    if (tire or tire_rear) and not PLANTS[plant.kind].takes_tires:
        raise top.error("tire", f"plant {plant.kind!r} has no tyre model; remove [tire] "
                                "and [tire_rear]")
    maneuver = _component(top.table("maneuver", required=True), "name",
                          MANEUVER_TYPES, _maneuver_options,
                          "manoeuvre")
    if is_procedure(maneuver.kind) and maneuver.settings.get("direction", 1) not in (1, -1):
        raise top.error("maneuver", "direction must be 1 (left first) or -1 (right first)")

    controllers = {}
    table = top.table("controllers")
    if table is not None:
        for key in list(table.data):
            controllers[key] = _component(table.table(key, required=True), "type",
                                          CONTROLLERS, _controller_options, "controller type")
        table.finish()

    simulation = top.table("simulation") or Table({}, source, "simulation")
    duration = simulation.positive("duration_s", None)
    plant_step = simulation.positive("plant_step_s", None)
    integrator = simulation.choice("integrator", INTEGRATORS, "rk4")
    standstill = simulation.get("stop_at_standstill", "boolean", False)
    shortest = plant_step or DEFAULT_PLANT_STEP  # the default step is never shorter
    if duration is not None and duration / shortest > MAX_PLANT_STEPS:
        raise simulation.error("duration_s", f"{duration:g} s at plant_step_s = {shortest:g} s "
                                             f"is {duration / shortest:.3g} plant steps, more "
                                             f"than the {MAX_PLANT_STEPS:.0e} a run may take")
    if is_procedure(maneuver.kind):
        for key in ("duration_s", "stop_at_standstill"):
            if simulation.has(key):
                raise simulation.error(key, f"the {maneuver.kind} runs each test for as long as "
                                            f"FMVSS 126 says; remove {key}")
    simulation.finish()

    road_table = top.table("road")
    road_mu, road_profile = _road(road_table)
    friction = road_friction_settings(MANEUVER_TYPES[maneuver.kind].function())
    given_twice = [key for key in maneuver.settings if key in friction]
    if road_mu is not None and given_twice:
        raise road_table.error("mu", f"the road friction is given twice: here and as [maneuver] "
                                     f"{given_twice[0]} = {maneuver.settings[given_twice[0]]!r}; "
                                     f"give it in one place")
    given_stiffness = [key for key in vehicle_settings if key.startswith("cornering_stiffness")]
    if plant.settings.get("cornering_stiffness") == "tires" and given_stiffness:
        raise Table(top.data["vehicle"], source, "vehicle").error(
            given_stiffness[0], "given here, and [plant] cornering_stiffness = \"tires\" "
                                "takes it from the tyres; give it in one place")

    metrics_table = top.table("metrics", required=True)
    metrics = tuple(_metric(key, metrics_table.table(key, required=True))
                    for key in list(metrics_table.data))
    if not metrics:
        raise metrics_table.error(None, "a scenario needs at least one metric")
    for item in metrics:
        if get_measure(item.compute).needs_series != is_procedure(maneuver.kind):
            applies = "an FMVSS 126 series" if is_procedure(maneuver.kind) else "one run"
            raise metrics_table.error(item.name, f"measure {item.compute!r} does not apply "
                                                 f"to {applies}")
    metrics_table.finish()

    figures = top.table("figures")
    signals = figures.strings("signals", ()) if figures is not None else ()
    if figures is not None:
        figures.finish()
    top.finish()
    return ScenarioSpec(
        name=name, description=description, source=source, vehicle_preset=preset_name,
        vehicle_file=vehicle_file, vehicle_settings=vehicle_settings, tire=tire,
        tire_rear=tire_rear, plant=plant, actuators=actuators, maneuver=maneuver,
        road_mu=road_mu, road_profile=road_profile, controllers=controllers,
        duration=duration, plant_step=plant_step, integrator=integrator,
        stop_at_standstill=standstill, metrics=metrics, figure_signals=signals)


def read_toml(path: str | Path) -> dict[str, Any]:
    """The tables of the TOML file ``path`` (ConfigError when missing or malformed).

    Parameters
    ----------
    path : str or path
        The TOML file.
    """
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"{path}: no such scenario file")
    try:
        data = tomllib.loads(path.read_text(encoding="utf-8"))
    except tomllib.TOMLDecodeError as error:
        raise ConfigError(f"{path}: not valid TOML: {error}") from None
    except UnicodeDecodeError as error:
        raise ConfigError(f"{path}: not a UTF-8 text file: {error}") from None
    return data


def load_spec(path: str | Path) -> ScenarioSpec:
    """Read and check the scenario file ``path``.

    Parameters
    ----------
    path : str or path
        The scenario file.
    """
    path = Path(path)
    return parse_spec(read_toml(path), str(path), path.parent)
