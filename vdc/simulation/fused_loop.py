"""The fused closed loop's functions: plant and symbolic controllers in one generated function.

When every controller of a run offers a :class:`~vdc.symbolic_law.SymbolicLaw`,
:func:`vdc.simulate` builds one CasADi function for a **tick** (one controller period of P
plant steps: the controllers due at the tick sample, then P plant steps (RK4 or ETDRK4) with their
commands held)
and maps it over a **segment** of ticks with ``mapaccum``: no Python runs per control period.
A segment ends with the tick that crosses the next boundary of
:data:`~vdc.simulation.step_guard.JACOBIAN_INTERVAL`, so the regular segments are all alike
(compiled once) and the stability guard reads the Jacobian at the same instants as in the
numeric loop.

The run is the numeric loop's, to rounding: the same signals reach the controllers (the outputs
measured at the end of the last period, the schedules sampled at the tick), the same
zero-order holds, the same RK4 steps. Wherever the numeric loop would do anything else than
the segment did — a value is not finite, an output leaves its validity limits, a schedule
fails, the guard asks for more substeps — the segment is kept up to the tick before and that
tick runs alone, one tick per call, through exactly the numeric loop's checks. Where the guard
keeps substeps (a locked wheel at low speed), short segments run with them and the guard
judges each of their ticks in turn, as the numeric loop would (the run:
:mod:`vdc.simulation.fused_run`).

What a segment returns is named (:class:`SegmentResults`); the functions are kept per plant and
the laws per controller in object caches (:class:`~vdc.simulation.object_cache.ObjectCache`),
beside the objects, never in them.
"""

from __future__ import annotations

import math
import pickle
import threading
from collections import OrderedDict
from dataclasses import dataclass
from typing import NamedTuple

import casadi as ca
import numpy as np

from vdc.compiled import NumericFunction, compile_function, merged
from vdc.errors import ConfigError, SimulationError
from vdc.simulation.object_cache import ObjectCache
from vdc.simulation.step_guard import JACOBIAN_INTERVAL, StepGuard
from vdc.simulation.wiring import Wiring
from vdc.symbolic_law import Draws, SymbolicLaw

__all__ = ["FusedLoop", "SegmentResults", "laws_of"]


LAWS: OrderedDict[bytes, SymbolicLaw] = OrderedDict()
"""The last laws built, by the pickled controller they were built from (every setting and
what it holds): controllers equal in every setting share a law, also across objects (each
run of a sweep builds its controllers anew)."""
KEPT_LAWS = 64
"""How many laws :data:`LAWS` keeps."""
_LAWS_LOCK = threading.Lock()
FUNCTIONS = ObjectCache()
"""Per plant: the segment functions built for it, by the laws and wiring they run."""


class SegmentResults(NamedTuple):
    """What a call of :meth:`FusedLoop.function` returns, for ``ticks`` ticks of ``steps`` plant
    steps: the six carried values after each tick (one column per tick), then the plant's
    columns (one per plant step) and the checks."""

    final_state: np.ndarray
    """Plant state at the end of each tick."""
    memory: np.ndarray
    """The controllers' memories after each tick."""
    held: np.ndarray
    """The held commands after each tick (rows in controller order)."""
    published: np.ndarray
    """The published values after each tick."""
    measured: np.ndarray
    """The plant outputs the controllers read next, after each tick."""
    tick: np.ndarray
    """The tick counter after each tick."""
    states: np.ndarray
    """X: the state after each plant step."""
    outputs: np.ndarray
    """Y: the outputs at each plant step."""
    applied: np.ndarray
    """The plant inputs applied at each plant step."""
    stiff_rates: np.ndarray
    """The declared stiff modes' rates at the guard's columns (empty without a guard)."""
    sound: np.ndarray
    """1 per tick whose values are all finite and inside the validity limits, else 0."""


def laws_of(controllers: dict, measured: tuple[str, ...],
            required: bool) -> dict[str, SymbolicLaw] | None:
    """Every controller's symbolic law, or ``None`` when one has none (a ConfigError naming it
    when ``required``).

    Parameters
    ----------
    controllers : dict
        The controllers by name.
    measured : tuple of str
        The signals the laws may read.
    required : bool
        Raise for a controller without a law (``fused=True``) instead of returning ``None``.
    """
    laws = {}
    for name, controller in controllers.items():
        offer = getattr(controller, "symbolic_law", None)
        if offer is None:
            if required:
                raise ConfigError(f"controller {name!r} ({type(controller).__name__}) has no "
                                  "symbolic_law(measured): it runs only in the numeric loop "
                                  "(fused=False or 'auto')")
            return None
        law = _law(controller, offer, measured)
        if law is None:  # this configuration of the controller runs in Python only
            if required:
                raise ConfigError(f"controller {name!r} ({type(controller).__name__}) cannot "
                                  "be fused as configured; run it with fused=False or 'auto'")
            return None
        laws[name] = law
    return laws or None


def _law(controller, offer, measured: tuple[str, ...]) -> SymbolicLaw | None:
    """``offer(measured)``, reused for a controller equal in every setting: a law costs
    ~10 ms of symbolic construction (a sensor's ~20 ms with the lifting of its numbers), a
    run of a batch ~30 ms. "Equal" is judged by the pickled controller (every setting, nested
    objects too), so any change of any setting builds the law anew; a controller that cannot
    be pickled builds it every run."""
    try:
        snapshot = pickle.dumps((measured, controller))
    except Exception:  # noqa: BLE001 - whatever cannot be pickled is simply not reused
        return offer(measured)
    with _LAWS_LOCK:
        if snapshot in LAWS:
            LAWS.move_to_end(snapshot)
            return LAWS[snapshot]
    law = offer(measured)
    with _LAWS_LOCK:
        LAWS[snapshot] = law
        while len(LAWS) > KEPT_LAWS:
            LAWS.popitem(last=False)
    return law


def _always(new, old):
    """A controller due at every tick: its new values."""
    return new


def _when(due):
    """A controller due where ``due`` holds: its new values there, the held ones elsewhere."""
    return lambda new, old: ca.if_else(due, new, old)


def _one_graph(tick: ca.Function) -> ca.Function:
    """A tick of one plant step as one SX graph (``Function.expand``) with its repeated
    subexpressions computed once (:func:`~vdc.compiled.merged`): the law, the
    step, the outputs and the guard's reading share their common expressions (3707 → 3578
    instructions for the 1 kHz ABS), and the generated code has no calls between them (10 %
    off a 1 kHz ABS stop, the same run bit for bit). A tick
    of several steps stays as it is: expanded, its steps would be unrolled (17 s to compile
    the 100 Hz ESC's ten steps, and slower to run). A tick that cannot be expanded stays too."""
    try:
        return merged(tick.expand())
    except RuntimeError:  # a part with no SX form
        return tick


@dataclass(frozen=True)
class _Route:
    """Where a controller's signals live in the tick's vectors."""

    name: str
    law: SymbolicLaw
    ratio: int
    """Its sample time in ticks."""
    memory: slice
    commands: list[int]
    """Rows of its commands in the held-command vector."""
    published: list[int]
    """Rows of what it publishes in the published vector."""
    measured: list[int]
    """Rows of the plant outputs it reads in the measured vector."""
    given: list[tuple[str, int | float]]
    """Per ``r`` entry: ("p", row), ("R", row), ("U", input row) or ("value", default)."""
    numbers: slice
    """Its law's numbers in the segment's ``numbers`` input (:attr:`SymbolicLaw.lifted`)."""


class FusedLoop:
    """The tick and segment functions of one run and the rows they exchange.

    Parameters
    ----------
    wiring : vdc.simulation.wiring.Wiring
        The checked run set-up.
    laws : dict
        Controller name → its symbolic law, in the wiring's controller order.
    guard : StepGuard or None
    """

    def __init__(self, wiring: Wiring, laws: dict[str, SymbolicLaw],
                 guard: StepGuard | None) -> None:
        self.wiring, self.guard = wiring, guard
        self.period = wiring.period
        self.boundary = max(1, round(JACOBIAN_INTERVAL / wiring.plant_dt))
        self.command_rows = [wiring.inputs_index[n] for c in wiring.controllers.values()
                             for n in c.output_names]
        """Plant input rows of the held commands, in controller order."""
        self.published_names = tuple(wiring.published_units)
        self.given_schedules = {**wiring.overridden, **wiring.references}
        """Schedules read by controllers at the tick sample (rows of R)."""
        outputs, open_loop = wiring.outputs_index, {n: row for row, n, _ in wiring.open_loop}
        published_rows = {n: i for i, n in enumerate(self.published_names)}
        schedule_rows = {n: i for i, n in enumerate(self.given_schedules)}
        self.measured_rows = sorted({outputs[n] for law in laws.values()
                                     for n in law.measured})
        """The plant output rows any controller reads: the only outputs a tick measures."""
        position = {row: i for i, row in enumerate(self.measured_rows)}
        self.routes, start, command, first_number = [], 0, 0, 0
        self.drawn: list[tuple[Draws, int]] = []
        """Per law that reads random numbers: its draws and its sample time in ticks, in the
        order of their rows of R (after the schedules)."""
        drawn_row = len(self.given_schedules)
        for name, law in laws.items():
            controller = wiring.controllers[name]
            own = tuple(getattr(controller, "published_names", ()) or ())
            given = []
            for signal, default in law.given.items():
                if signal in published_rows:
                    given.append(("p", published_rows[signal]))
                elif signal in schedule_rows:
                    given.append(("R", schedule_rows[signal]))
                elif signal in open_loop:
                    given.append(("U", open_loop[signal]))
                elif default is not None:
                    given.append(("value", float(default)))
                else:
                    raise ConfigError(f"controller {name!r} reads {signal!r} from r, which no "
                                      "schedule, reference or controller provides")
            if law.draws is not None:
                given.extend(("R", drawn_row + i) for i in range(law.draws.count))
                self.drawn.append((law.draws, wiring.rates[name] // self.period))
                drawn_row += law.draws.count
            self.routes.append(_Route(
                name, law, wiring.rates[name] // self.period,
                slice(start, start + law.memory.size),
                list(range(command, command + len(controller.output_names))),
                [published_rows[n] for n in own], [position[outputs[n]] for n in law.measured],
                given, slice(first_number, first_number + law.lifted.numbers.size)))
            start += law.memory.size
            command += len(controller.output_names)
            first_number += law.lifted.numbers.size
        self.given_rows = drawn_row
        """Rows of R: the schedules, then the laws' random numbers."""
        self.memory0 = np.concatenate([law.memory for law in laws.values()] or [np.zeros(0)])
        self.numbers = np.concatenate([law.lifted.numbers for law in laws.values()]
                                      or [np.zeros(0)])
        """The laws' numbers (thresholds, gains), the segment function's last input: runs
        whose controllers differ only in them share the function."""
        self.held0 = wiring.defaults[self.command_rows]
        self.length = -(-self.boundary // self.period)
        """Ticks of the segment function: the most from any step to the next boundary."""
        self.signature = (
            wiring.plant_dt, wiring.integrator, self.period, wiring.checked,
            tuple(self.command_rows),
            self.published_names, tuple(self.given_schedules),
            tuple((law.lifted.serialized, law.memory.tobytes(), route.ratio,
                   tuple(route.commands), tuple(route.published), tuple(route.measured),
                   tuple(route.given)) for law, route in zip(laws.values(), self.routes,
                                                             strict=True)))
        """What the generated functions depend on: equal for runs of controllers that differ
        only in their numbers."""

    def _sample(self, memory, held, published, measured, tick, given, numbers, input_at):
        """The due controllers' sample on MX symbols: the next memory, held commands and
        published values, entry by entry (each held where its controller is not due).
        ``numbers``: the laws' numbers; ``input_at(row)``: the plant input of that row at the
        tick's start."""
        memory_parts = [memory[i] for i in range(self.memory0.size)]
        held_parts = [held[i] for i in range(len(self.command_rows))]
        published_parts = [published[i] for i in range(len(self.published_names))]
        for route in self.routes:
            sources = {"p": lambda i: published_parts[i], "R": lambda i: given[i],
                       "U": input_at, "value": lambda v: v}
            r = ca.vertcat(*(sources[kind](where) for kind, where in route.given), ca.MX(0, 1))
            y = ca.vertcat(*(measured[i] for i in route.measured), ca.MX(0, 1))
            m = ca.vertcat(*memory_parts[route.memory], ca.MX(0, 1))
            m_next, commands, values = route.law.lifted.function(m, y, r,
                                                                 numbers[route.numbers])
            hold = _always if route.ratio == 1 else _when(ca.fmod(tick, route.ratio) == 0)

            for offset, i in enumerate(range(route.memory.start, route.memory.stop)):
                memory_parts[i] = hold(m_next[offset], memory_parts[i])
            for offset, i in enumerate(route.commands):
                held_parts[i] = hold(commands[offset], held_parts[i])
            for offset, i in enumerate(route.published):
                published_parts[i] = hold(values[offset], published_parts[i])
        return memory_parts, held_parts, published_parts

    def _sample_symbols(self) -> tuple[ca.MX, ...]:
        """The symbols of what a tick's sample reads: memory, held, published, measured, tick
        and R (the given signals)."""
        return (ca.MX.sym("memory", self.memory0.size),
                ca.MX.sym("held", len(self.command_rows)),
                ca.MX.sym("published", len(self.published_names)),
                ca.MX.sym("measured", len(self.measured_rows)), ca.MX.sym("tick"),
                ca.MX.sym("R", self.given_rows))

    def drawn_inputs(self, ticks: int) -> np.ndarray:
        """The laws' random numbers for the run's first ``ticks`` ticks: the rows of R after
        the schedules, one column per tick (a law's numbers of sample n at each tick from its
        n-th sample on; read only at the ticks it is due). Call after the controllers'
        ``reset``.

        Parameters
        ----------
        ticks : int
            Ticks of the run.
        """
        rows = []
        for draws, ratio in self.drawn:
            samples = -(-ticks // ratio)
            table = np.asarray(draws.table(samples), dtype=float).reshape(samples, draws.count)
            rows.append(table[np.arange(ticks) // ratio].T)
        return np.concatenate(rows) if rows else np.zeros((0, ticks))

    def controller_function(self, name: str = "controllers") -> ca.Function:
        """The controllers' sample at one tick, apart from the plant: (memory, held,
        published, measured, tick, u, R) → (next memory, held commands, published values, the
        plant inputs applied: ``u`` with the commanded rows replaced). What an exported FMU
        (:mod:`vdc.fmi`) calls at each controller period, the same sample as the tick's.

        Parameters
        ----------
        name : str
            The function's name (the C function's, when generated).
        """
        n_u = len(self.wiring.plant.input_names)
        memory, held, published, measured, tick, given = self._sample_symbols()
        u = ca.MX.sym("u", n_u)
        memory_parts, held_parts, published_parts = self._sample(
            memory, held, published, measured, tick, given, ca.MX(ca.DM(self.numbers)),
            lambda row: u[row])
        command_of_row = dict(zip(self.command_rows, held_parts, strict=True))
        applied = ca.vertcat(*(command_of_row.get(row, u[row]) for row in range(n_u)))
        return ca.Function(
            name, [memory, held, published, measured, tick, u, given],
            [ca.vertcat(*memory_parts, ca.MX(0, 1)), ca.vertcat(*held_parts, ca.MX(0, 1)),
             ca.vertcat(*published_parts, ca.MX(0, 1)), applied],
            ["memory", "held", "published", "measured", "tick", "u", "R"],
            ["memory_next", "held_next", "published_next", "applied"])

    # ------------------------------------------------------------------ the functions
    def tick_function(self, steps: int, substeps: int, columns: tuple[int, ...]) -> ca.Function:
        """One controller period: the due controllers, then ``steps`` plant steps: (x,
        memory, held, published, measured, tick, U, R, numbers) → the carried values, X, Y,
        the applied inputs and the guard's readings (``numbers``: :attr:`numbers`).

        Parameters
        ----------
        steps : int
            Plant steps per controller period.
        substeps : int
            Integrator substeps per plant step.
        columns : tuple of int
            The plant steps of the tick whose stiff-mode rates the guard reads.
        """
        plant, wiring = self.wiring.plant, self.wiring
        n_x, n_u = len(plant.state_names), len(plant.input_names)
        x = ca.MX.sym("x", n_x)
        memory, held, published, measured, tick, given = self._sample_symbols()
        schedule = ca.MX.sym("U", n_u, steps)
        numbers = ca.MX.sym("numbers", self.numbers.size)
        memory_parts, held_parts, published_parts = self._sample(
            memory, held, published, measured, tick, given, numbers,
            lambda row: schedule[row, 0])
        command_of_row = dict(zip(self.command_rows, held_parts, strict=True))
        applied = ca.vertcat(*(
            ca.repmat(command_of_row[row], 1, steps) if row in command_of_row
            else schedule[row, :] for row in range(n_u)))
        period = plant.step_function(wiring.plant_dt, wiring.integrator, substeps).mapaccum(
            "period", steps)
        states, outputs = period(x, applied)
        measured_next = plant.output_function(
            [plant.output_names[row] for row in self.measured_rows])(states[:, -1],
                                                                     applied[:, -1])
        held_next = ca.vertcat(*held_parts, ca.MX(0, 1))
        published_next = ca.vertcat(*published_parts, ca.MX(0, 1))
        if columns:
            stiff = plant.guard_readings(wiring.integrator, wiring.plant_dt, states, applied,
                                         columns)
        else:
            stiff = ca.MX(0, 1)
        return ca.Function(
            "fused_tick",
            [x, memory, held, published, measured, tick, schedule, given, numbers],
            [states[:, -1], ca.vertcat(*memory_parts, ca.MX(0, 1)), held_next, published_next,
             measured_next, tick + 1, states, outputs, applied, stiff])

    def initial_measurement(self, x0: np.ndarray, inputs: np.ndarray) -> np.ndarray:
        """What the controllers measure at the start: the outputs at ``x0`` with ``inputs``.

        Parameters
        ----------
        x0 : numpy.ndarray
            The initial state.
        inputs : numpy.ndarray
            The plant inputs held at the start.
        """
        return self.wiring.plant.output(0.0, x0, inputs)[self.measured_rows]

    def run(self, steps: int, ticks: int, substeps: int, compiled: bool | str, carry,
            schedule: np.ndarray, given: np.ndarray, *, views: bool = True) -> SegmentResults:
        """``ticks`` ticks of ``steps`` plant steps each from the carried values ``carry``
        (:meth:`function` with the inputs ``schedule`` (U) and ``given`` (R)). With ``views``
        the arrays are the function's buffers, valid until its next call; else copies.

        Parameters
        ----------
        steps : int
            Plant steps per tick.
        ticks : int
            Ticks of the segment.
        substeps : int
            Integrator substeps per plant step.
        compiled : bool or str
            As for :meth:`function`.
        carry : tuple
            (x, memory, held, published, measured, tick) carried from the segment before.
        schedule : numpy.ndarray
            U: the scheduled plant inputs, one column per plant step.
        given : numpy.ndarray
            R: the references, one column per tick.
        views : bool
            Return the function's buffers (no copy).
        """
        function = self.function(steps, ticks, substeps, compiled)
        call = function.views if views else function
        return SegmentResults._make(call(*carry, schedule, given, self.numbers))

    def function(self, steps: int, ticks: int, substeps: int, compiled: bool | str):
        """``ticks`` ticks of ``steps`` plant steps each, as one callable: (x, memory, held,
        published, measured, tick, U, R, numbers) → the values of :class:`SegmentResults`.

        ``compiled``: True, False, or "cached" (compiled where its library is already built).
        Kept per plant (:data:`FUNCTIONS`) by the laws, up to their numbers, and their wiring,
        so runs of the same controllers share it (a sweep over road friction or speed builds
        it once), and so do runs of controllers that differ only in their numbers (a tune of
        the thresholds).

        Parameters
        ----------
        steps : int
            Plant steps per tick.
        ticks : int
            Ticks per call.
        substeps : int
            Integrator substeps per plant step.
        compiled : bool or str
            True, False or ``"cached"``.
        """
        columns = () if self.guard is None else self.guard.rate_columns(steps)
        key = (self.signature, steps, ticks, substeps, compiled, columns)
        cache = FUNCTIONS.of(self.wiring.plant)
        if key not in cache:
            tick = self.tick_function(steps, substeps, columns)
            if steps == 1 and substeps == 1:
                tick = _one_graph(tick)
            segment = tick.mapaccum("fused_segment", ticks, 6)
            arguments = [ca.MX.sym(tick.name_in(i), *self._shape_in(tick, i, ticks))
                         for i in range(tick.n_in() - 1)]
            numbers = ca.MX.sym("numbers", self.numbers.size)
            results = segment(*arguments, ca.repmat(numbers, 1, ticks))
            arguments.append(numbers)
            function = ca.Function("fused_segment", arguments,
                                   [*results, self._sound(results, steps, ticks)])
            if compiled:
                cache[key] = compile_function(function, only_cached=compiled == "cached")
            else:
                cache[key] = NumericFunction(function)
        return cache[key]

    def _sound(self, results, steps: int, ticks: int) -> ca.MX:
        """1 per tick whose states, outputs, commands and published values are all finite and
        whose outputs stay inside the validity limits (1 × ticks), from whole-segment column
        checks."""
        named = SegmentResults(*results, sound=None)
        held, published, states, outputs = (named.held, named.published, named.states,
                                             named.outputs)
        columns = self.wiring.plant.sound_columns(states, outputs, limits=self.wiring.checked)
        per_tick = ca.sum1(ca.reshape(columns, steps, ticks)) == steps
        for values in (held, published):
            if values.shape[0]:
                per_tick = per_tick * (ca.sum1(ca.fabs(values) < ca.inf) == values.shape[0])
        return per_tick

    @staticmethod
    def _shape_in(tick: ca.Function, index: int, ticks: int) -> tuple[int, int]:
        rows, columns = tick.size_in(index)
        return (rows, columns) if index < 6 else (rows, columns * ticks)

    def ticks_to_boundary(self, k: int, total: int) -> int:
        """Whole ticks from plant step ``k`` to the end of the tick that crosses the next
        Jacobian boundary, or to the last whole tick of the run.

        Parameters
        ----------
        k : int
            The plant step the segment starts at.
        total : int
            The run's plant steps.
        """
        crossing = (k // self.boundary + 1) * self.boundary
        return min(-(-(crossing - k) // self.period), (total - k) // self.period)

    def crosses(self, k: int) -> bool:
        """Whether the tick from plant step ``k`` crosses a Jacobian boundary.

        Parameters
        ----------
        k : int
            The plant step the tick starts at.
        """
        return (k + self.period) // self.boundary > k // self.boundary

    def non_finite_command(self, held: np.ndarray, published: np.ndarray, t: float) -> None:
        """SimulationError naming the controller and signal of the first non-finite value.

        Parameters
        ----------
        held : numpy.ndarray
            The held commands after the tick.
        published : numpy.ndarray
            The published signals after the tick.
        t : float
            The tick's time [s].
        """
        for route in self.routes:
            controller = self.wiring.controllers[route.name]
            for signal, row in zip(controller.output_names, route.commands, strict=True):
                if not math.isfinite(held[row]):
                    raise SimulationError(f"controller {route.name!r} commanded {signal} = "
                                          f"{held[row]} at t = {t:.4f} s")
            own = getattr(controller, "published_names", ())
            for signal, row in zip(own, route.published, strict=True):
                if not math.isfinite(published[row]):
                    raise SimulationError(f"controller {route.name!r} published {signal} = "
                                          f"{published[row]} at t = {t:.4f} s")
