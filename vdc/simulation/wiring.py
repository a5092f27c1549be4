"""A run checked and wired once: :class:`Wiring` and :func:`wire`, and the compile policy.

Wiring rule (by name, checked before anything runs):

- a plant input is driven by the controller that lists it in its ``output_names``, else by
  the manoeuvre's ``signals`` schedule of that name, else by the plant's
  :meth:`~vdc.plants.base.Plant.default_input`. A controller thus overrides the open-loop schedule
  (an ABS overrides the driver's brake torque and reads it as its demand);
- a controller output or a schedule signal that names no plant input is an error, and so is
  a plant input driven by two controllers;
- controllers read the plant outputs ``y`` (a name → value mapping, measured at their sample
  instant with the inputs held until then) and ``r``: every schedule value (the driver's
  demands), the manoeuvre's ``references`` and every signal a controller publishes, at the
  same instant;
- a controller **publishes** the signals it names in ``published_names`` (its reference, its
  activation, its phase, its solver status) by returning them from ``step`` beside its
  commands. They are held between its samples, logged in the result beside the plant's
  signals, and read by the controllers after it in ``r``: a reference filter listed before a
  state feedback feeds it ``yaw_rate_reference`` by name. A published name that is also a
  plant signal, a schedule or another controller's is an error, and so is one whose unit
  neither the signal table (:mod:`vdc.signals`) nor the controller's ``signal_units`` gives;
- a controller that names what it reads (``reads``: a sensor, an estimator, a controller
  wired to measurements by :class:`~vdc.simulation.measured.Measured`) is checked before the run:
  each name must be a plant output, a schedule, a reference or a published signal; each of its
  ``required_demands`` (the driver's signals it must not take as 0: a steer) a schedule, a
  reference or a published signal. A signal
  published by a controller listed after the reader is read at its previous sample (0 before
  the first).

Timing: each controller runs at its own ``dt`` (an integer multiple of ``plant_dt``), its outputs
held between samples (zero-order hold). Open-loop schedules are held over each plant step at
their value in the middle of the step, so a schedule with kinks (a sine with dwell) converges at
second order in ``plant_dt`` instead of first. Between controller instants the plant is
advanced by a CasADi function that performs a whole period of RK4 steps in one call
(:meth:`vdc.plants.base.Plant.period_function`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from numbers import Real

import numpy as np

from vdc.conventions import PARAMETER
from vdc.errors import ConfigError, ParameterError, did_you_mean
from vdc.plants.base import INTEGRATORS, Plant, index_map
from vdc.plants.exponential_step import EXPONENTIAL_STEP
from vdc.signals import signal_unit
from vdc.simulation.controller import Controller, named_controllers, published_names
from vdc.simulation.loop_checks import Schedule, evaluate_schedule, require_positive_parameter
from vdc.simulation.road_inputs import road_friction_schedules
from vdc.simulation.run_log import MAX_PLANT_STEPS
from vdc.validation import choice_argument

__all__ = ["AUTO_COMPILE_STEPS", "DEFAULT_PLANT_STEP", "FUSED_AUTO_COMPILE_STEPS",
           "OPEN_LOOP_PERIOD", "Wiring", "batch_of", "default_plant_step", "wire"]

OPEN_LOOP_PERIOD = 0.5
"""[s] Plant time advanced per CasADi call when no controller sets a shorter period."""
TIMING_TOLERANCE = 1e-9
"""Relative mismatch allowed between a controller dt and a whole number of plant steps."""


def _schedules(inputs) -> tuple[dict[str, Schedule], dict[str, Schedule], object]:
    """(plant-input schedules, controller references, the manoeuvre or None)."""
    if inputs is None:
        return {}, {}, None
    if isinstance(inputs, Mapping):
        return dict(inputs), {}, None
    signals = getattr(inputs, "signals", None)
    if signals is None:
        raise TypeError(f"inputs must be a Maneuver or a mapping of schedules; got {inputs!r:.60}")
    return dict(signals), dict(getattr(inputs, "references", {})), inputs


def _check_wiring(plant: Plant, controllers: dict, schedules: dict) -> None:
    """Raise on a signal that names no plant input, or an input driven by two controllers."""
    valid = plant.input_names
    driven: dict[str, str] = {}
    sources = [(f"controller {k!r}", tuple(c.output_names)) for k, c in controllers.items()]
    for source, names in [*sources, ("the schedule", tuple(schedules))]:
        for name in names:
            if name not in valid:
                raise ConfigError(
                    f"{source} drives {name!r}, which is no input of {type(plant).__name__}."
                    f"{did_you_mean(name, valid)}"
                )
            if source != "the schedule":
                if name in driven:
                    raise ConfigError(
                        f"plant input {name!r} is driven by {driven[name]} and {source}"
                    )
                driven[name] = source


def _published_units(plant: Plant, controllers: dict, schedules: dict,
                     references: dict) -> dict[str, str]:
    """Unit of every published signal; ConfigError for a clash or a signal without a unit."""
    taken = {name: f"{type(plant).__name__}" for name in plant.units}
    taken.update({name: "the schedule" for name in (*schedules, *references)})
    units = {}
    for key, controller in controllers.items():
        declared = dict(getattr(controller, "signal_units", {}) or {})
        for name in published_names(controller):
            if name in taken or name in controller.output_names:
                owner = taken.get(name, f"controller {key!r}'s commands")
                raise ConfigError(f"controller {key!r} publishes {name!r}, which is already a "
                                  f"signal of {owner}")
            unit = declared.get(name) or signal_unit(name)
            if unit is None:
                raise ConfigError(f"controller {key!r} publishes {name!r} without a unit; "
                                  "declare it in its signal_units = {name: unit}")
            taken[name], units[name] = f"controller {key!r}", unit
    return units


def _check_reads(plant: Plant, controllers: dict, signals: set[str]) -> None:
    """Raise on a signal a controller ``reads`` that nothing in the run gives, and on one of
    its ``required_demands`` (what it reads of ``r`` and must not take as 0) that no schedule,
    reference or published signal gives."""
    available = {*plant.output_names, *signals}
    for key, controller in controllers.items():
        for name in tuple(getattr(controller, "reads", ()) or ()):
            if name not in available:
                raise ConfigError(
                    f"controller {key!r} reads {name!r}, which is no output of "
                    f"{type(plant).__name__}, schedule, reference or published signal of this "
                    f"run.{did_you_mean(name, sorted(available))}")
        for name in tuple(getattr(controller, "required_demands", ()) or ()):
            if name not in signals:
                raise ConfigError(
                    f"controller {key!r} reads {name!r} from the driver, which no schedule, "
                    f"reference or published signal of this run gives (it would read 0)."
                    f"{did_you_mean(name, sorted(signals))}")


def _steps(value: float, plant_dt: float, what: str) -> int:
    steps = round(value / plant_dt)
    if steps < 1 or abs(steps * plant_dt - value) > TIMING_TOLERANCE * value:
        raise ConfigError(f"{what} = {value!r} s must be a whole multiple of plant_dt = {plant_dt}")
    return steps


def _total_steps(t_final, maneuver, plant_dt: float) -> int:
    """The plant steps of a run that ends at ``t_final``: a whole multiple of ``plant_dt``
    (else a ConfigError naming the nearest ones), or, where ``t_final`` is not given, the first
    plant step at or after the manoeuvre's duration."""
    given = t_final is not None
    if not given:
        t_final = getattr(maneuver, "duration", None)
        if t_final is None:
            raise ParameterError("t_final must be given when the inputs carry no duration")
    if isinstance(t_final, bool) or not isinstance(t_final, Real):
        raise ParameterError(f"t_final must be a time [s]; got {t_final!r:.60}")
    t_final = float(t_final)
    if not (math.isfinite(t_final) and t_final > 0):
        raise ParameterError(f"t_final must be a finite time > 0 [s]; got {t_final!r}")
    steps = t_final / plant_dt
    if steps > MAX_PLANT_STEPS:
        raise ParameterError(
            f"t_final = {t_final:g} s is {steps:.3g} plant steps of {plant_dt:g} s, more than "
            f"the {MAX_PLANT_STEPS:.0e} a run may take (its log alone would not fit in memory); "
            f"split the run or take a longer plant_dt")
    whole = round(steps)
    if abs(whole - steps) <= TIMING_TOLERANCE * max(steps, 1.0) and whole >= 1:
        return whole
    if given:
        nearest = [f"{n * plant_dt:.10g} s" for n in (math.floor(steps), math.ceil(steps)) if n]
        raise ConfigError(
            f"t_final = {t_final!r} s is not a whole multiple of plant_dt = {plant_dt!r} s: the "
            f"run would end elsewhere; take {' or '.join(nearest)}")
    return math.ceil(steps)


@dataclass
class Wiring:
    """Everything a run needs, checked and built once before the loop.

    Parameters
    ----------
    plant : Plant
        The plant.
    controllers : dict of str to Controller
        The controllers by name.
    references : dict of str to schedule
        The schedules given to the controllers as ``r``.
    maneuver : Maneuver or None
        The manoeuvre.
    x0 : numpy.ndarray
        The initial state.
    plant_dt : float
        The plant step [s].
    total : int
        Plant steps of the run.
    period : int
        Plant steps per controller period.
    inputs_index, outputs_index : dict of str to int
        Name → position.
    """

    plant: Plant
    controllers: dict[str, Controller]
    rates: dict[str, int]
    """Controller name → its sample time in plant steps."""
    references: dict[str, Schedule]
    maneuver: object
    x0: np.ndarray
    plant_dt: float
    integrator: str
    """The plant's integrator (:data:`vdc.plants.base.INTEGRATORS`)."""
    total: int
    period: int
    open_loop: list[tuple[int, str, Schedule]]
    """(input row, name, schedule) of the inputs no controller drives."""
    overridden: dict[str, Schedule]
    """Schedules of inputs a controller drives: its demand, read in ``r``."""
    controlled: list[int]
    """Input rows driven by controllers."""
    parameters: frozenset[str]
    """Inputs the plant declares as parameters (road friction): their schedules must be > 0."""
    inputs_index: dict[str, int]
    defaults: np.ndarray
    """The plant's default input vector: the inputs nothing drives."""
    outputs_index: dict[str, int]
    published_units: dict[str, str]
    """Published signal → unit, in the order of the controllers."""
    compiled: bool
    """Whether the run's period functions are compiled to C."""
    fused_compiled: bool | str
    """Whether a fused run's segment function is: True, False or "cached" (where its library
    is already built)."""
    checked: bool
    """The period functions report whether a period is sound (finite, inside the validity
    limits), so that only a period that is not is examined in Python."""
    functions: Callable[[int, int, tuple[int, ...]], object]
    """(steps, substeps, guard's rate columns) → the period function (the full period and the
    tail compiled alike; substepped periods, rare and short, on the CasADi virtual machine)."""

    def sample_schedules(self, time: np.ndarray) -> tuple[np.ndarray, dict[str, np.ndarray]]:
        """The plant inputs over the plant steps starting at ``time`` [s] (each open-loop
        schedule at the step's middle, second-order accurate for a schedule with kinks; the
        plant's default elsewhere), and the controllers' schedules (the overridden ones, the
        references) at each period start. Raises where a schedule fails or a parameter
        leaves its range.

        Parameters
        ----------
        time : numpy.ndarray
            The plant steps' start times [s].
        """
        midpoints = time + self.plant_dt / 2
        inputs = np.repeat(self.defaults[:, None], time.size, axis=1)
        for row, name, schedule in self.open_loop:
            inputs[row] = evaluate_schedule(schedule, midpoints, name)
            if name in self.parameters:
                require_positive_parameter(inputs[row], name, midpoints)
        samples = {}
        if self.controllers:
            starts = time[::self.period]
            samples = {name: evaluate_schedule(schedule, starts, name)
                       for name, schedule in {**self.overridden, **self.references}.items()}
        return inputs, samples


def wire(plant, controllers, inputs, t_final, x0, plant_dt, integrator, compiled,
          validity_limits: bool) -> Wiring:
    """Check and build everything a run needs (the arguments of :func:`vdc.simulate`).

    Parameters
    ----------
    plant : Plant
        The plant.
    controllers : Controller, sequence or mapping, optional
        The controllers.
    inputs : Maneuver or mapping
        The manoeuvre, or schedules by input name.
    t_final : float or None
        The run's end [s].
    x0 : mapping or array_like, optional
        The initial state.
    plant_dt : float or None
        The plant step [s]; ``None``: the integrator's default (:func:`default_plant_step`).
    integrator : str
        The plant's integrator.
    compiled : bool or str
        The compile policy.
    validity_limits : bool
        Check the plant's validity limits.
    """
    choice_argument("integrator", integrator, INTEGRATORS)
    named = named_controllers(controllers)
    schedules, references, maneuver = _schedules(inputs)
    road = road_friction_schedules(plant, getattr(maneuver, "road_friction", None))
    twice = sorted(set(road) & set(schedules))
    if twice:
        raise ConfigError(f"the manoeuvre gives {twice} both as road friction and as "
                          "schedules; give the road's friction once")
    schedules.update(road)
    if plant_dt is None:
        plant_dt = default_plant_step(integrator, [c.dt for c in named.values()], t_final)
    if not (isinstance(plant_dt, Real) and math.isfinite(plant_dt) and plant_dt > 0):
        raise ParameterError(f"plant_dt must be > 0 [s]; got {plant_dt!r}")
    total = _total_steps(t_final, maneuver, plant_dt)
    _check_wiring(plant, named, schedules)
    published = _published_units(plant, named, schedules, references)
    _check_reads(plant, named, {*schedules, *references, *published})
    initial = _initial_state(plant, x0, maneuver)
    rates = {k: _steps(c.dt, plant_dt, f"controller {k!r} dt") for k, c in
             named.items()}
    period = math.gcd(*rates.values()) if rates else max(1, round(OPEN_LOOP_PERIOD / plant_dt))
    period = min(period, total)
    use_compiled = _want_compiled(compiled, total)
    inputs_index = index_map(plant.input_names)
    driven = {name for c in named.values() for name in c.output_names}
    return Wiring(
        plant=plant, controllers=named, rates=rates, references=references,
        maneuver=maneuver, x0=initial, plant_dt=plant_dt, integrator=integrator, total=total,
        period=period,
        open_loop=[(inputs_index[n], n, s) for n, s in schedules.items() if n not in driven],
        overridden={n: s for n, s in schedules.items() if n in driven},
        controlled=[inputs_index[n] for n in driven], inputs_index=inputs_index,
        defaults=plant.input_vector(),
        parameters=frozenset(() if plant.input_roles is None
                             else plant.inputs_with_role(PARAMETER)),
        outputs_index=index_map(plant.output_names), published_units=published,
        compiled=use_compiled, fused_compiled=_fused_compiled(compiled, total),
        checked=validity_limits,
        functions=_period_functions(plant, plant_dt, integrator, use_compiled,
                                    validity_limits))


DEFAULT_PLANT_STEP = 1e-3
"""[s] The default plant step of RK4 and CVODES."""


def default_plant_step(integrator: str, controller_periods: Sequence[float] = (),
                       t_final: float | None = None) -> float:
    """The plant step a run takes when none is given [s]: :data:`DEFAULT_PLANT_STEP` for RK4
    and CVODES; for ETDRK4 the longest of 10 ms / n (n = 1, 2, …;
    :data:`vdc.plants.exponential_step.EXPONENTIAL_STEP`) that divides every controller's
    period and ``t_final`` (1 ms with a 1 kHz controller, 10 ms with a 100 Hz one).

    Parameters
    ----------
    integrator : str
        The integrator.
    controller_periods : sequence of float
        The controllers' sample times [s].
    t_final : float, optional
        The run's end [s], when given.
    """
    if integrator != "etdrk4":
        return DEFAULT_PLANT_STEP
    spans = [float(p) for p in controller_periods
             if isinstance(p, Real) and not isinstance(p, bool) and p > 0]
    if isinstance(t_final, Real) and not isinstance(t_final, bool) and t_final > 0:
        spans.append(float(t_final))
    for parts in range(1, 10_001):
        step = EXPONENTIAL_STEP / parts
        if all(abs(span / step - round(span / step)) <= TIMING_TOLERANCE * span / step
               and round(span / step) >= 1 for span in spans):
            return step
    return DEFAULT_PLANT_STEP


def _period_functions(plant: Plant, plant_dt: float, integrator: str, compiled: bool,
                      checked: bool) -> Callable:
    """(steps, substeps, rate columns) → the period function, looked up once per key."""
    cache: dict[tuple, object] = {}

    def functions(steps: int, substeps: int, rate_columns: tuple[int, ...]):
        key = (steps, substeps, rate_columns)
        function = cache.get(key)
        if function is None:
            function = cache[key] = plant.period_function(
                plant_dt, steps, integrator, compiled=compiled and substeps == 1,
                substeps=substeps, rate_columns=rate_columns, checked=checked)
        return function

    return functions


def _initial_state(plant: Plant, x0, maneuver) -> np.ndarray:
    """The full initial state. A partial ``x0`` by name is completed consistently: the states
    it leaves out come from ``plant.initial_state`` at its ``vx`` if it gives one (wheels
    rolling at that speed), else at the manoeuvre's initial speed."""
    speed = getattr(maneuver, "initial_speed", None) or 0.0
    if x0 is None:
        return plant.initial_state(speed)
    if isinstance(x0, Mapping) and "vx" in x0:
        return plant.state_vector(x0)
    return plant.state_vector(x0, speed)


_RUNS_AHEAD: ContextVar[int] = ContextVar("runs_ahead", default=1)


@contextmanager
def batch_of(runs: int):
    """Runs started inside count as a batch of ``runs`` for the "auto" compile policy: the
    runs of a sweep or tune whose settings differ only in numbers (a mass, μ, a threshold)
    have the same generated code up to its numbers, which are lifted out of it
    (:func:`vdc.compiled.lift_constants`), so what one compiles the others load, and a
    compile pays off once over the batch.

    Parameters
    ----------
    runs : int
        The runs ahead whose settings differ from this one's only in numbers.
    """
    token = _RUNS_AHEAD.set(max(1, int(runs)))
    try:
        yield
    finally:
        _RUNS_AHEAD.reset(token)


def _want_compiled(compiled: bool | str, total_steps: int) -> bool:
    if compiled == "auto":
        from vdc.compiled import compiler

        return (compiler() is not None
                and total_steps * _RUNS_AHEAD.get() >= AUTO_COMPILE_STEPS)
    return bool(compiled)


AUTO_COMPILE_STEPS = 20_000
"""Plant steps (of the batch) from which "auto" compiles: a compile (~1 s) pays off only on
long runs or many."""
FUSED_AUTO_COMPILE_STEPS = 100_000
"""Plant steps (of the batch) from which "auto" compiles a fused loop's segment function
(~2.5 s); from :data:`AUTO_COMPILE_STEPS` on, "auto" uses one already built."""


def _fused_compiled(compiled: bool | str, total_steps: int) -> bool | str:
    if compiled != "auto":
        return bool(compiled)
    from vdc.compiled import compiler

    steps = total_steps * _RUNS_AHEAD.get()
    if compiler() is None or steps < AUTO_COMPILE_STEPS:
        return False
    return True if steps >= FUSED_AUTO_COMPILE_STEPS else "cached"
