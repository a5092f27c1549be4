"""The sampled-data closed loop: sampled controllers around a continuous nonlinear plant.

Wiring rule (by name, checked before anything runs):

- a plant input is driven by the controller that lists it in its ``output_names``, else by
  the manoeuvre's ``signals`` schedule of that name, else by the plant's
  :meth:`~vdc.system.Plant.default_input`. A controller thus overrides the open-loop schedule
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
  wired to measurements by :class:`~vdc.measured.Measured`) is checked before the run: each
  name must be a plant output, a schedule, a reference or a published signal. A signal
  published by a controller listed after the reader is read at its previous sample (0 before
  the first).

Timing: each controller runs at its own ``dt`` (an integer multiple of ``plant_dt``), its outputs
held between samples (zero-order hold). Open-loop schedules are held over each plant step at
their value in the middle of the step, so a schedule with kinks (a sine with dwell) converges at
second order in ``plant_dt`` instead of first. Between controller instants the plant is
advanced by a CasADi function that performs a whole period of RK4 steps in one call
(:meth:`vdc.system.Plant.period_function`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from numbers import Real
from typing import Protocol, runtime_checkable

import numpy as np

from vdc import interrupts
from vdc.conventions import PARAMETER
from vdc.errors import (
    ConfigError,
    ParameterError,
    RunInterrupted,
    SimulationError,
    did_you_mean,
)
from vdc.loop_checks import (
    Schedule,
    evaluate_schedule,
    first_stop,
    raise_non_finite,
    require_positive_parameter,
)
from vdc.progress import ProgressBar
from vdc.results import SimResult
from vdc.run_log import MAX_PLANT_STEPS, RunLog
from vdc.signals import signal_unit
from vdc.step_guard import StepGuard
from vdc.system import NamedValues, Plant, index_map
from vdc.validity import ValidityCheck

__all__ = ["Controller", "Standstill", "simulate"]

OPEN_LOOP_PERIOD = 0.5
"""[s] Plant time advanced per CasADi call when no controller sets a shorter period."""
TIMING_TOLERANCE = 1e-9
"""Relative mismatch allowed between a controller dt and a whole number of plant steps."""


@runtime_checkable
class Controller(Protocol):
    """A sampled controller: ``dt`` [s], the plant inputs it drives, ``reset()`` and ``step``.

    Optional: ``published_names``, the signals ``step`` also returns for the log and for the
    controllers after it, and ``signal_units`` (name → unit) for those the signal table does
    not know.
    """

    dt: float
    output_names: tuple[str, ...]

    def reset(self) -> None: ...

    def step(self, t: float, y: Mapping[str, float], r: Mapping[str, float]) -> Mapping: ...


@dataclass(frozen=True)
class Standstill:
    """Stop when ``signal`` (default the forward speed ``vx``) falls below ``below`` [m/s]."""

    signal: str = "vx"
    below: float = 0.3

    def __call__(self, time: np.ndarray, signals: Mapping[str, np.ndarray]) -> np.ndarray:
        return signals[self.signal] < self.below

    def __str__(self) -> str:
        return f"standstill ({self.signal} < {self.below})"


def _controllers(controllers) -> dict[str, Controller]:
    if controllers is None:
        return {}
    if isinstance(controllers, Mapping):
        named = dict(controllers)
    elif isinstance(controllers, Sequence):
        named = {f"{type(c).__name__}_{i}": c for i, c in enumerate(controllers)}
    else:
        named = {type(controllers).__name__: controllers}
    for name, controller in named.items():
        if not isinstance(controller, Controller):
            raise TypeError(
                f"controller {name!r} must have dt, output_names, reset() and step(t, y, r); "
                f"got {type(controller).__name__}"
            )
    return named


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


def _published_names(controller) -> tuple[str, ...]:
    """The signals a controller publishes (none unless it names them)."""
    return tuple(getattr(controller, "published_names", ()) or ())


def _published_units(plant: Plant, controllers: dict, schedules: dict,
                     references: dict) -> dict[str, str]:
    """Unit of every published signal; ConfigError for a clash or a signal without a unit."""
    taken = {name: f"{type(plant).__name__}" for name in plant.units}
    taken.update({name: "the schedule" for name in (*schedules, *references)})
    units = {}
    for key, controller in controllers.items():
        declared = dict(getattr(controller, "signal_units", {}) or {})
        for name in _published_names(controller):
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
    """Raise on a signal a controller ``reads`` that nothing in the run gives."""
    available = {*plant.output_names, *signals}
    for key, controller in controllers.items():
        for name in tuple(getattr(controller, "reads", ()) or ()):
            if name not in available:
                raise ConfigError(
                    f"controller {key!r} reads {name!r}, which is no output of "
                    f"{type(plant).__name__}, schedule, reference or published signal of this "
                    f"run.{did_you_mean(name, sorted(available))}")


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


def simulate(
    plant: Plant, controllers=None, inputs=None, t_final: float | None = None, *,
    x0=None, plant_dt: float = 1e-3, integrator: str = "rk4", stop: Sequence = (),
    compiled: bool | str = "auto", progress: bool = False, stability_guard: bool = True,
    validity_limits: bool = True, log_every: int = 1, log: Sequence[str] | None = None,
    fused: bool | str = "auto",
) -> SimResult:
    """Run a plant with sampled controllers and open-loop input schedules.

    Parameters
    ----------
    plant : Plant
    controllers : Controller, sequence or mapping name → Controller, optional
    inputs : Maneuver or mapping name → schedule, optional
        A schedule is a constant or a vectorised function of time [s]. A
        :class:`~vdc.maneuvers.Maneuver` brings ``signals`` (plant inputs), ``references``
        (for controllers), a duration and an initial speed.
    t_final : float
        End time [s] > 0, a whole multiple of ``plant_dt`` (default: the manoeuvre's
        duration, rounded up to a whole plant step). A run that is not stopped early logs
        ``t_final`` as its last row: the state reached there, with the inputs and published
        values held from the last step.
    x0 : mapping or array, optional
        Initial state by name or a full vector. By name, the states left out are made
        consistent with the given ones: ``plant.initial_state(speed)`` at the given ``vx``
        (wheels rolling at that speed), else at the manoeuvre's initial speed.
    plant_dt : float
        Plant step [s]; every controller dt must be a multiple of it.
    integrator : {"rk4", "cvodes"}
        Fixed-step RK4, or the stiff CVODES solver per plant step (low-speed work).
    stop : sequence of callables
        ``condition(time, signals) -> bool array``, e.g. :class:`Standstill`; the run ends at
        the first sample where one holds.
    compiled : bool or "auto"
        Compile the plant to C ("auto": when a compiler exists and the run is long enough:
        20 000 plant steps, and for a fused loop 100 000 or a library built before).
    progress : bool
        Draw a progress bar on standard error.
    stability_guard : bool
        With RK4, read the plant's declared stiff modes every 10 ms and its Jacobian's
        eigenvalues at the start and every 0.5 s, and split the plant step into substeps
        where it exceeds RK4's stability limit (:mod:`vdc.step_guard`); ``SimulationError``
        where 256 substeps would not do.
        ``SimResult.substeps`` records the substeps of each plant step.
    validity_limits : bool
        Stop with :class:`~vdc.errors.ValidityError` at the first step where an output leaves
        the range the plant's model holds in (:meth:`~vdc.system.Plant.validity_limits`: a
        rollover of a planar vehicle, a roll angle beyond a linear roll model).
    log_every : int
        Keep every ``log_every``-th plant step in the result (1: all). The run itself, its stop
        conditions and its checks still see every step; the kept rows are the full log's at the
        same instants.
    log : sequence of str, optional
        The signals to keep (states, inputs, outputs or published, by name); default all.
    fused : bool or "auto"
        Run plant and controllers as one generated function per segment of the run
        (:mod:`vdc.fused_loop`), with no Python per control period: possible when every
        controller offers a ``symbolic_law`` and the integrator is RK4. "auto": whenever
        possible; ``True``: a ConfigError where it is not; ``False``: the numeric loop, which
        calls each controller's ``step``. Both give the same run to rounding.

    Returns
    -------
    SimResult
        Time, states, inputs and outputs by name, the stop reason and the manoeuvre info.
    """
    if not isinstance(plant, Plant):
        raise TypeError(f"plant must be a vdc Plant; got {type(plant).__name__}")
    wiring = _wire(plant, controllers, inputs, t_final, x0, plant_dt, integrator, compiled,
                   validity_limits)
    guard = (StepGuard(plant, wiring.plant_dt, compiled=wiring.compiled)
             if stability_guard and integrator == "rk4" else None)
    laws = _fused_laws(wiring, fused, integrator)
    return _run(wiring, stop, progress, guard, log_every, log, laws)


def _fused_laws(wiring: _Wiring, fused: bool | str, integrator: str) -> dict | None:
    """The controllers' symbolic laws when the run is fused, else None."""
    if fused not in (True, False, "auto"):
        raise ParameterError(f"fused must be True, False or 'auto'; got {fused!r}")
    if fused is False or not wiring.controllers:
        return None
    if integrator != "rk4":
        if fused is True:
            raise ConfigError(f"a fused loop integrates with RK4; integrator={integrator!r} "
                              "runs in the numeric loop (fused=False)")
        return None
    from vdc.fused_loop import laws_of

    return laws_of(wiring.controllers, wiring.plant.output_names, required=fused is True)


@dataclass
class _Wiring:
    """Everything a run needs, checked and built once before the loop."""

    plant: Plant
    controllers: dict[str, Controller]
    rates: dict[str, int]
    """Controller name → its sample time in plant steps."""
    references: dict[str, Schedule]
    maneuver: object
    x0: np.ndarray
    plant_dt: float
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
        leaves its range."""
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


def _wire(plant, controllers, inputs, t_final, x0, plant_dt, integrator, compiled,
          validity_limits: bool) -> _Wiring:
    named_controllers = _controllers(controllers)
    schedules, references, maneuver = _schedules(inputs)
    if not (isinstance(plant_dt, Real) and math.isfinite(plant_dt) and plant_dt > 0):
        raise ParameterError(f"plant_dt must be > 0 [s]; got {plant_dt!r}")
    total = _total_steps(t_final, maneuver, plant_dt)
    _check_wiring(plant, named_controllers, schedules)
    published = _published_units(plant, named_controllers, schedules, references)
    _check_reads(plant, named_controllers, {*schedules, *references, *published})
    initial = _initial_state(plant, x0, maneuver)
    rates = {k: _steps(c.dt, plant_dt, f"controller {k!r} dt") for k, c in
             named_controllers.items()}
    period = math.gcd(*rates.values()) if rates else max(1, round(OPEN_LOOP_PERIOD / plant_dt))
    period = min(period, total)
    use_compiled = _want_compiled(compiled, total)
    inputs_index = index_map(plant.input_names)
    driven = {name for c in named_controllers.values() for name in c.output_names}
    return _Wiring(
        plant=plant, controllers=named_controllers, rates=rates, references=references,
        maneuver=maneuver, x0=initial, plant_dt=plant_dt, total=total, period=period,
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


@dataclass(frozen=True)
class _ScheduleBlock:
    """The schedules of a stretch of the run from plant step ``start``, sampled in one call
    each (:meth:`_Wiring.sample_schedules`)."""

    start: int
    inputs: np.ndarray
    samples: dict[str, np.ndarray]


def _schedule_block(wiring: _Wiring, time: np.ndarray, start: int) -> _ScheduleBlock | None:
    """The schedules over ``time`` (whole periods from plant step ``start``), or None where
    one fails or a parameter leaves its range: the periods are then sampled one by one, so
    that the error comes where the numeric loop meets it (or a stop ends the run first)."""
    try:
        return _ScheduleBlock(start, *wiring.sample_schedules(time))
    except (ConfigError, SimulationError):
        return None


def _sample_controllers(wiring: _Wiring, k: int, time: np.ndarray, u: np.ndarray,
                        measured_now: np.ndarray, held: np.ndarray,
                        published: dict[str, float], sampled: dict[str, float]) -> None:
    """Step every controller due at plant step ``k``; hold its commands in ``held`` and ``u``
    and its published signals in ``published`` (read by the controllers after it).
    ``sampled``: the overridden schedules and references at this instant."""
    measured = NamedValues(wiring.outputs_index, measured_now)
    demands = {name: float(u[row, 0]) for row, name, _ in wiring.open_loop}
    demands.update(sampled)
    for name, controller in wiring.controllers.items():
        if k % wiring.rates[name] == 0:
            try:
                command = controller.step(float(time[0]), measured, {**demands, **published})
            except (SimulationError, ConfigError):
                raise
            except Exception as error:  # the user's controller: named, with the run so far
                raise SimulationError(
                    f"controller {name!r} raised at t = {time[0]:.4f} s: "
                    f"{type(error).__name__}: {error}") from error
            if k == 0:
                _check_first_command(controller, command, name)
            _apply_command(held, wiring.inputs_index, controller, command, name, time[0],
                           published)
    for row in wiring.controlled:
        u[row] = held[row]


def _integrate(wiring: _Wiring, guard: StepGuard | None, k: int, x: np.ndarray,
               u: np.ndarray, substeps: int):
    """One period from plant step ``k`` with the inputs ``u``.

    Returns (X, Y, y_next, the substeps used, the substeps to start the next period with,
    whether the period is sound: every value finite and inside the validity limits, ``False``
    where it was not checked). Where the guard finds that the period needed more substeps than
    it had, the period is integrated again with them.
    """
    steps = u.shape[1]
    columns = () if guard is None else guard.rate_columns(steps)
    while True:
        results = wiring.functions(steps, substeps, columns).views(x, u)
        x_next, y, measured_next = results[:3]
        sound = wiring.checked and bool(results[-1].item() == 1.0)
        if guard is None:
            return x_next, y, measured_next, substeps, substeps, sound
        needed, following = guard.after_period(k, x, u, x_next,
                                               results[3] if columns else None, finite=sound)
        if needed <= substeps:
            return x_next, y, measured_next, substeps, following, sound
        substeps = needed


def _run(wiring: _Wiring, stop: Sequence, progress: bool, guard: StepGuard | None,
         log_every: int, log_signals: Sequence[str] | None, laws: dict | None) -> SimResult:
    """Log every ``log_every``-th plant step of the chosen signals (:class:`RunLog`) of the
    numeric loop, or of the fused one when the controllers' ``laws`` are given."""
    plant = wiring.plant
    for controller in wiring.controllers.values():
        controller.reset()
    log = RunLog(wiring.total, log_every, {
        "states": plant.state_names, "inputs": plant.input_names,
        "outputs": plant.output_names, "published": tuple(wiring.published_units)},
        log_signals)
    try:
        with interrupts.watching():
            if laws is None:
                end, stop_reason = _numeric_loop(wiring, stop, progress, guard, log)
            else:
                from vdc.fused_loop import run_fused

                end, stop_reason = run_fused(wiring, laws, stop, progress, guard, log,
                                             wiring.fused_compiled)
    except BaseException as error:
        steps = log.steps
        if interrupts.interrupted(error):  # also where CasADi turned Ctrl-C into an error
            raise RunInterrupted(f"interrupted at t = {steps * wiring.plant_dt:.4f} s; the run "
                                 f"so far is in .result", _result(
                                     wiring, guard, log, log.rows(steps), "interrupted")
                                 ) from error
        if isinstance(error, SimulationError):
            error.result = _result(wiring, guard, log, log.rows(steps), f"error: {error}")
        raise
    rows = (log.finish(end, end * wiring.plant_dt, plant.output) if stop_reason == "time"
            else log.rows(end))
    return _result(wiring, guard, log, rows, stop_reason)


def _result(wiring: _Wiring, guard: StepGuard | None, log: RunLog, rows: int,
            stop_reason: str) -> SimResult:
    """The first ``rows`` rows of ``log`` as the run's result."""
    plant = wiring.plant
    tables, names = {t: v[:rows] for t, v in log.tables.items()}, log.names
    return SimResult(
        time=log.time[:rows], states=tables["states"], inputs=tables["inputs"],
        outputs=tables["outputs"], state_names=names["states"],
        input_names=names["inputs"], output_names=names["outputs"],
        stop_reason=stop_reason, info=dict(getattr(wiring.maneuver, "info", {}) or {}),
        substeps=log.substeps[:rows], stability_limit=None if guard is None else guard.limit,
        published=tables["published"], published_names=names["published"],
        units={**plant.units, **wiring.published_units},
    )


def _numeric_loop(wiring: _Wiring, stop: Sequence, progress: bool, guard: StepGuard | None,
                  log: RunLog) -> tuple[int, str]:
    """One controller period per CasADi call, each controller's ``step`` called in Python;
    returns (the plant steps run, the stop reason)."""
    plant, plant_dt, total, period = wiring.plant, wiring.plant_dt, wiring.total, wiring.period
    held = plant.input_vector()
    x = wiring.x0
    measured_now = plant.output(0.0, x, held)
    log_time = np.arange(total) * plant_dt
    published = dict.fromkeys(wiring.published_units, 0.0)
    stop_reason, bar = "time", ProgressBar(total * plant_dt, enabled=progress)
    k = end = 0
    substeps = None
    check = ValidityCheck(plant) if wiring.checked else None
    block, block_end = None, 0
    block_steps = -(-max(round(OPEN_LOOP_PERIOD / plant_dt), period) // period) * period
    while k < total:
        interrupts.raise_if_requested()
        steps = min(period, total - k)
        end = k + steps
        time = log_time[k:end]
        if k >= block_end:  # the schedules of the next 0.5 s in one call each
            block_end = min(k + block_steps, total)
            block = _schedule_block(wiring, log_time[k:block_end], k)
        if block is not None:
            u = block.inputs[:, k - block.start:end - block.start].copy()
            samples, index = block.samples, (k - block.start) // period
        else:  # this period alone: a failing schedule raises here, where the loop meets it
            u, samples = wiring.sample_schedules(time)
            index = 0
        sampled = {name: float(values[index]) for name, values in samples.items()}
        if wiring.controllers:
            _sample_controllers(wiring, k, time, u, measured_now, held, published, sampled)
        if substeps is None:
            substeps = 1 if guard is None else guard.at_start(x, u[:, 0])
        x_next, y, measured_next, used, substeps, sound = _integrate(wiring, guard, k, x, u,
                                                                     substeps)
        if not sound and not np.isfinite(x_next).all():
            raise_non_finite(plant, x_next, time + plant_dt)
        log.record(k, time, x, x_next, u, y, np.fromiter(published.values(), float,
                                                        len(published)), used)
        x, measured_now = x_next[:, -1].copy(), measured_next.ravel().copy()
        if progress:
            bar.update(end * plant_dt)
        hit = first_stop(stop, time, plant.output_names, y) if stop else None
        if check is not None and not sound:  # a sound period is inside every limit
            checked = slice(None) if hit is None else slice(0, hit[0] + 1)
            check(time[checked], y[:, checked])
        if hit is not None:
            index, condition = hit
            end = k + index + 1
            stop_reason = str(condition)
            break
        k = end
    bar.close()
    return end, stop_reason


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


def _want_compiled(compiled: bool | str, total_steps: int) -> bool:
    if compiled == "auto":
        from vdc.compiled import compiler

        return compiler() is not None and total_steps >= AUTO_COMPILE_STEPS
    return bool(compiled)


AUTO_COMPILE_STEPS = 20_000
"""Plant steps from which "auto" compiles: a compile (~1 s) pays off only on long runs."""
FUSED_AUTO_COMPILE_STEPS = 100_000
"""Plant steps from which "auto" compiles a fused loop's segment function (~2.5 s, and once
per controller setting: its constants are in the code); from :data:`AUTO_COMPILE_STEPS` on,
"auto" uses one already built."""


def _fused_compiled(compiled: bool | str, total_steps: int) -> bool | str:
    if compiled != "auto":
        return bool(compiled)
    from vdc.compiled import compiler

    if compiler() is None or total_steps < AUTO_COMPILE_STEPS:
        return False
    return True if total_steps >= FUSED_AUTO_COMPILE_STEPS else "cached"


def _check_first_command(controller, command, name: str) -> None:
    """A controller's first command sets every output it declares (later ones may hold some):
    an output never set would stay at 0 without a word."""
    if isinstance(command, Mapping):
        unset = [signal for signal in controller.output_names if signal not in command]
        if unset:
            raise ConfigError(f"controller {name!r} returned no value for {unset} at its first "
                              f"sample; step() must command each of its output_names "
                              f"{tuple(controller.output_names)} then (later samples may leave "
                              f"one out to hold it)")


def _apply_command(held, index, controller, command, name, t,
                   published: dict[str, float]) -> None:
    if type(command) is not dict and not isinstance(command, Mapping):
        raise ConfigError(f"controller {name!r} returned a {type(command).__name__} at "
                          f"t = {t:.4f} s; step() must return a mapping of its output names "
                          f"{tuple(controller.output_names)} to numbers")
    own = _published_names(controller)
    for signal, value in command.items():
        if signal not in controller.output_names and signal not in own:
            valid = (*controller.output_names, *own)
            raise ConfigError(
                f"controller {name!r} returned {signal!r}, not one of its output_names "
                f"{tuple(controller.output_names)} or published_names {own}."
                f"{did_you_mean(signal, valid)}"
            )
        if type(value) is not float:  # a float, the common case, needs no conversion
            if isinstance(value, np.ndarray) and value.ndim == 0:
                value = value.item()
            if isinstance(value, bool) or not isinstance(value, Real):
                raise ConfigError(f"controller {name!r} commanded {signal} = {value!r:.60} at "
                                  f"t = {t:.4f} s; expected a number")
            value = float(value)
        if not math.isfinite(value):
            raise SimulationError(
                f"controller {name!r} {'published' if signal in own else 'commanded'} "
                f"{signal} = {value} at t = {t:.4f} s"
            )
        if signal in own:
            published[signal] = value
        else:
            held[index[signal]] = value
