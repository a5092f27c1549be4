"""What an exported FMU holds: its variables and the generated functions its C calls.

A plant alone, or a plant closed by controllers that offer a symbolic law, becomes one
sampled model advanced in whole steps of ``T`` (the plant step, or with controllers their
common period):

- at each step the controllers due sample what they measure (the plant outputs at the end of
  the step before) and what they are given (the FMU inputs they read), exactly as the fused
  loop's tick (:meth:`vdc.simulation.fused_loop.FusedLoop.controller_function`);
- the plant advances ``T / h`` fixed steps of ``h`` (RK4 or ETDRK4, with ``substeps`` steps each)
  with those commands held and the FMU inputs as set at each step (a communication step is
  any whole number of plant steps);
- the outputs at a communication point are the plant's outputs at the state reached with the
  inputs applied there (the controllers' commands sampled at that instant included), the
  controllers' published signals and (as ``applied.NAME``) the commands: the row
  :func:`vdc.simulate` logs at that time.

Variables: the inputs no controller drives and the signals the controllers read (their
demands, references) are FMU inputs; the plant outputs, published signals and applied
commands are outputs; the states are ``x.NAME`` (locals: their start is the initial state, to
be set before initialisation); the numbers of the plant's and the controllers' settings are
parameters (``plant.vehicle.mass``, ``controllers.abs.slip_release``) with their values as
start. They are fixed: the physics is generated with them, so the FMU refuses another value
(``fmi2Error``, naming the parameter) instead of running with the old one.
"""

from __future__ import annotations

import dataclasses
import math
import numbers
from dataclasses import dataclass

import casadi as ca
import numpy as np

from vdc.errors import ConfigError
from vdc.plants.base import FIXED_STEP_INTEGRATORS

__all__ = ["FmuModel", "FmuVariable", "fmu_model", "setting_numbers"]

INPUT, OUTPUT, LOCAL, PARAMETER = "input", "output", "local", "parameter"
"""The FMI causalities the FMU uses."""
STORAGE = ("u", "r", "x", "y", "p", "a", "k")
"""Where a variable lives in the C instance: plant inputs, given signals, states, plant
outputs, published signals, applied commands, parameters."""
SETTING_DEPTH = 4
"""How deep :func:`setting_numbers` looks into nested settings (a plant's vehicle's tyre)."""


@dataclass(frozen=True)
class FmuVariable:
    """One FMU variable.

    Parameters
    ----------
    name : str
        Its FMI name.
    causality : str
        ``input``, ``output``, ``local`` or ``parameter``.
    storage : str
        Where it lives in the C instance (:data:`STORAGE`).
    index : int
        Its position there.
    unit : str
        Its SI unit (``-``: dimensionless).
    start : float or None
        Its start value (``None`` for an output: calculated).
    description : str
        What it is.
    """

    name: str
    causality: str
    storage: str
    index: int
    unit: str
    start: float | None
    description: str = ""

    @property
    def variability(self) -> str:
        return "fixed" if self.causality == PARAMETER else "continuous"

    @property
    def initial(self) -> str:
        return "calculated" if self.start is None else "exact"


@dataclass(frozen=True)
class FmuModel:
    """The content of an FMU: variables (value reference = position), functions, sizes.

    Parameters
    ----------
    identifier : str
        The model identifier (a C name: the library's and the functions' prefix).
    description : str
        What the model is.
    variables : tuple of FmuVariable
        Every variable; its value reference is its position.
    functions : dict of str to casadi.Function
        ``step`` (x, u) → (x_next, y), ``outputs`` (x, u) → y and, with controllers,
        ``controllers`` (:meth:`~vdc.simulation.fused_loop.FusedLoop.controller_function`).
    plant_step : float
        h [s], the fixed plant step.
    substeps : int
        Integrator steps inside each plant step.
    steps_per_tick : int
        Plant steps per tick T of the controllers (a communication step is any whole number
        of plant steps).
    initial : dict of str to numpy.ndarray
        Start values of the instance's arrays: ``u``, ``r``, ``x``, ``memory``, ``held`` and
        ``defaults`` (the plant inputs the first measurement is taken with).
    measured_rows : tuple of int
        Rows of the plant outputs the controllers read.
    command_rows : tuple of int
        Rows of the plant inputs the controllers drive, in the order of their held commands.
    roles : dict of str to str
        The plant's role of each FMU input that is a plant input (``control``, ``parameter``,
        ...), written into the model description for :class:`vdc.fmi.FmuPlant`.
    road_friction : dict of str to tuple of str
        The FMU inputs that are the road's friction μ, each with the wheels it is under.
    """

    identifier: str
    description: str
    variables: tuple[FmuVariable, ...]
    functions: dict
    plant_step: float
    substeps: int
    steps_per_tick: int
    initial: dict
    measured_rows: tuple[int, ...]
    command_rows: tuple[int, ...]
    roles: dict
    road_friction: dict
    integrator: str = "rk4"
    """The fixed-step integrator (:data:`vdc.plants.base.FIXED_STEP_INTEGRATORS`)."""

    @property
    def tick(self) -> float:
        """T [s]: the controllers' common period (h without controllers)."""
        return self.plant_step * self.steps_per_tick

    @property
    def has_controllers(self) -> bool:
        return "controllers" in self.functions

    def size(self, storage: str) -> int:
        """Number of variables kept in ``storage``.

        Parameters
        ----------
        storage : str
            One of :data:`STORAGE`.
        """
        return sum(1 for v in self.variables if v.storage == storage)


def setting_numbers(value, prefix: str, depth: int = SETTING_DEPTH) -> dict[str, float]:
    """Every number of a setting object by dotted name: the int and float fields of a
    dataclass, looked into nested dataclasses to ``depth`` (``plant.vehicle.mass``).

    Parameters
    ----------
    value : object
        A plant, controller or parameter set.
    prefix : str
        The name of ``value`` itself.
    depth : int
        How many levels of nested dataclasses to look into.
    """
    found: dict[str, float] = {}
    if not dataclasses.is_dataclass(value) or depth < 0:
        return found
    for field in dataclasses.fields(value):
        if not field.init:
            continue
        item = getattr(value, field.name, None)
        name = f"{prefix}.{field.name}"
        if isinstance(item, numbers.Real) and not isinstance(item, bool):
            if math.isfinite(float(item)):
                found[name] = float(item)
        elif dataclasses.is_dataclass(item):
            found.update(setting_numbers(item, name, depth - 1))
    return found


def _checked_identifier(identifier: str) -> str:
    if not identifier.isidentifier() or not identifier.isascii():
        raise ConfigError(f"an FMU's model identifier is a C name (letters, digits, _); got "
                          f"{identifier!r}")
    return identifier


def _plant_functions(plant, identifier: str, plant_step: float, substeps: int,
                     integrator: str) -> dict:
    n_x, n_u = len(plant.state_names), len(plant.input_names)
    x, u = ca.SX.sym("x", n_x), ca.SX.sym("u", n_u)
    step = plant.step_function(plant_step, integrator, substeps)
    return {
        "step": ca.Function(f"{identifier}_step", [x, u], step(x, u), ["x", "u"],
                            ["x_next", "y"]),
        "outputs": ca.Function(f"{identifier}_outputs", [x, u],
                               [ca.densify(plant.dynamics(x, u)[1])], ["x", "u"], ["y"]),
    }


def fmu_model(plant, controllers=None, *, identifier: str, plant_step: float | None,
              substeps: int = 1, x0=None, speed: float = 0.0,
              integrator: str = "rk4") -> FmuModel:
    """The content of the FMU of ``plant`` (closed by ``controllers`` when given).

    Parameters
    ----------
    plant : Plant
        The plant (a ``series`` with its actuators is one plant).
    controllers : Controller, sequence or mapping, optional
        Controllers that offer a symbolic law (a ConfigError names one that does not).
    identifier : str
        The model identifier (a C name).
    plant_step : float or None
        h [s], the fixed plant step (``None``: the integrator's default,
        :func:`vdc.simulation.wiring.default_plant_step`).
    substeps : int
        Integrator steps inside each plant step.
    x0 : mapping or array_like, optional
        The initial state (as for :func:`vdc.simulate`); default the plant rolling at
        ``speed``.
    speed : float
        [m/s] the initial speed where ``x0`` does not give it.
    integrator : {"rk4", "etdrk4"}
        The fixed-step integrator of the plant inside the FMU.
    """
    from vdc.maneuvers import Maneuver
    from vdc.simulation.controller import named_controllers
    from vdc.simulation.fused_loop import FusedLoop, laws_of
    from vdc.simulation.wiring import default_plant_step, wire

    identifier = _checked_identifier(identifier)
    if integrator not in FIXED_STEP_INTEGRATORS:
        raise ConfigError(f"an FMU steps its plant with a fixed step {FIXED_STEP_INTEGRATORS}; "
                          f"got integrator={integrator!r}")
    if isinstance(substeps, bool) or not isinstance(substeps, int) or substeps < 1:
        raise ConfigError(f"substeps must be a whole number >= 1; got {substeps!r}")
    named = {} if controllers is None else named_controllers(controllers)
    laws = {}
    for name, controller in named.items():
        law = laws_of({name: controller}, plant.output_names, required=False)
        if law is None:
            raise ConfigError(
                f"controller {name!r} ({type(controller).__name__}) offers no symbolic law: an "
                "FMU holds no Python, only controllers written as symbolic laws; export the "
                f"plant alone and close {name!r} around the FMU (vdc.fmi.FmuPlant)")
        if law[name].draws is not None:
            raise ConfigError(
                f"controller {name!r} ({type(controller).__name__}) draws random numbers at "
                "each sample (its noise), which an FMU cannot draw as vdc does; export it with "
                "its noise set to 0, or the plant alone (vdc.fmi.FmuPlant)")
        laws.update(law)
    schedules, references = _given_signals(plant, named, laws)
    if plant_step is None:
        plant_step = default_plant_step(integrator, [c.dt for c in named.values()])
    longest = max((float(c.dt) for c in named.values()), default=plant_step)
    test = Maneuver("fmu", schedules, max(1.0, 10 * longest), speed, references=references)
    wiring = wire(plant, named, test, None, x0, plant_step, integrator, False, False)
    functions = _plant_functions(plant, identifier, plant_step, substeps, integrator)
    units = plant.units
    variables: list[FmuVariable] = []
    commanded = set(wiring.controlled)
    defaults = wiring.defaults
    for row, name in enumerate(plant.input_names):
        if row not in commanded:
            variables.append(FmuVariable(name, INPUT, "u", row, units[name],
                                         float(defaults[row]), "plant input"))
    loop = FusedLoop(wiring, laws, None) if laws else None
    given = tuple(loop.given_schedules) if loop else ()
    given_units = {**units, **wiring.published_units}
    for index, name in enumerate(given):
        variables.append(FmuVariable(name, INPUT, "r", index, _given_unit(name, given_units),
                                     {**schedules, **references}[name],
                                     "given to the controllers (a demand or reference)"))
    for row, name in enumerate(plant.output_names):
        variables.append(FmuVariable(_free(name, variables), OUTPUT, "y", row, units[name],
                                     None, "plant output"))
    if loop is not None:
        functions["controllers"] = loop.controller_function(f"{identifier}_controllers")
        for index, name in enumerate(loop.published_names):
            variables.append(FmuVariable(_free(name, variables), OUTPUT, "p", index,
                                         wiring.published_units[name], None,
                                         "published by a controller"))
        for row in loop.command_rows:
            name = plant.input_names[row]
            variables.append(FmuVariable(f"applied.{name}", OUTPUT, "a", row, units[name],
                                         None, "the controllers' command, as applied"))
    for row, name in enumerate(plant.state_names):
        variables.append(FmuVariable(f"x.{name}", LOCAL, "x", row, units[name],
                                     float(wiring.x0[row]), "state (start: initial state)"))
    settings = setting_numbers(plant, "plant")
    for name, controller in named.items():
        settings.update(setting_numbers(controller, f"controllers.{name}"))
    for index, (name, value) in enumerate(settings.items()):
        variables.append(FmuVariable(name, PARAMETER, "k", index, "", value,
                                     "fixed at export"))
    _require_unique(variables)
    initial = {"u": defaults.copy(), "r": np.zeros(len(given)), "x": wiring.x0.copy(),
               "defaults": defaults.copy(),
               "memory": loop.memory0.copy() if loop else np.zeros(0),
               "held": loop.held0.copy() if loop else np.zeros(0),
               "published": np.zeros(len(loop.published_names) if loop else 0)}
    for variable in variables:
        if variable.storage == "r":
            initial["r"][variable.index] = variable.start
    description = (f"vdc {type(plant).__name__}" + (f" closed by {', '.join(named)}" if named
                                                    else "") +
                   f": fixed-step {integrator.upper()}, h = {plant_step:g} s ({substeps} "
                   "substeps)" +
                   (f", controllers every {plant_step * wiring.period:g} s" if named else "") +
                   "; a communication step is a whole number of h")
    return FmuModel(identifier, description, tuple(variables), functions, plant_step, substeps,
                    wiring.period if loop else 1, initial,
                    tuple(loop.measured_rows) if loop else (),
                    tuple(loop.command_rows) if loop else (),
                    {v.name: (plant.input_roles or {})[v.name] for v in variables
                     if v.storage == "u" and plant.input_roles},
                    {name: wheels for name, wheels in plant.road_friction_inputs.items()
                     if wiring.inputs_index[name] not in commanded}, integrator)


def _given_signals(plant, named: dict, laws: dict) -> tuple[dict, dict]:
    """What the controllers read from ``r``, as constant schedules (plant inputs: their
    demands) and references (the rest), so that the wiring routes each to an FMU input."""
    published = {n for c in named.values() for n in (getattr(c, "published_names", ()) or ())}
    schedules, references = {}, {}
    for law in laws.values():
        for name, default in law.given.items():
            if name in published:
                continue
            value = 0.0 if default is None else float(default)
            (schedules if name in plant.input_names else references)[name] = value
    return schedules, references


def _given_unit(name: str, units: dict) -> str:
    from vdc.signals import signal_unit

    unit = units.get(name) or signal_unit(name)
    if unit is None:
        raise ConfigError(f"the controllers read {name!r}, which has no unit: declare it in "
                          "the plant's or controller's signal_units")
    return unit


def _free(name: str, taken: list[FmuVariable]) -> str:
    """``name``, or ``y.NAME`` where an input already has that name."""
    return f"y.{name}" if any(v.name == name for v in taken) else name


def _require_unique(variables: list[FmuVariable]) -> None:
    seen: dict[str, FmuVariable] = {}
    for variable in variables:
        if variable.name in seen:
            raise ConfigError(f"two FMU variables would be named {variable.name!r} "
                              f"({seen[variable.name].description} and "
                              f"{variable.description}); rename a signal")
        seen[variable.name] = variable
