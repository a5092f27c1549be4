"""The fused closed loop: plant and symbolic controllers in one generated function per segment.

When every controller of a run offers a :class:`~vdc.symbolic_law.SymbolicLaw`,
:func:`vdc.simulate` builds one CasADi function for a **tick** (one controller period of P
plant steps: the controllers due at the tick sample, then P RK4 steps with their commands held)
and maps it over a **segment** of ticks with ``mapaccum``: no Python runs per control period.
A segment ends with the tick that crosses the next :data:`~vdc.step_guard.JACOBIAN_INTERVAL`
boundary, so the regular segments are all alike (compiled once) and the stability guard reads
the Jacobian at the same instants as in the numeric loop.

The run is the numeric loop's, to rounding: the same signals reach the controllers (the outputs
measured at the end of the last period, the schedules sampled at the tick), the same
zero-order holds, the same RK4 steps. Wherever the numeric loop would do anything else than
the segment did — a value is not finite, an output leaves its validity limits, a schedule
fails, the guard asks for more substeps — the segment is kept up to the tick before and that
tick runs alone, one tick per call, through exactly the numeric loop's checks. Where the guard
keeps substeps (a locked wheel at low speed), short segments run with them and the guard
judges each of their ticks in turn, as the numeric loop would.
"""

from __future__ import annotations

import math
import pickle
from dataclasses import dataclass

import casadi as ca
import numpy as np

from vdc import interrupts
from vdc.compiled import NumericFunction, compile_function
from vdc.errors import ConfigError, SimulationError
from vdc.loop_checks import (
    first_stop,
    raise_non_finite,
)
from vdc.progress import ProgressBar
from vdc.step_guard import JACOBIAN_INTERVAL, StepGuard
from vdc.symbolic_law import SymbolicLaw
from vdc.validity import ValidityCheck

__all__ = ["FusedLoop", "laws_of"]


LAW_CACHE = "_symbolic_law_cache"
"""Attribute under which a controller keeps its last law with a snapshot of its settings."""


def laws_of(controllers: dict, measured: tuple[str, ...],
            required: bool) -> dict[str, SymbolicLaw] | None:
    """Every controller's symbolic law, or ``None`` when one has none (a ConfigError naming it
    when ``required``)."""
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
    """``offer(measured)``, reused while the controller is unchanged: a law costs ~10 ms of
    symbolic construction, a run of a batch ~30 ms. "Unchanged" is judged by the pickled
    state of the controller (every setting, nested objects too), so any change of any
    setting builds the law anew; a controller that cannot be pickled builds it every run."""
    state = getattr(controller, "__dict__", None)
    try:
        snapshot = pickle.dumps((measured, {k: v for k, v in (state or {}).items()
                                            if k != LAW_CACHE}))
    except Exception:  # noqa: BLE001 - whatever cannot be pickled is simply not reused
        snapshot = None
    if state is None or snapshot is None:
        return offer(measured)
    cached = state.get(LAW_CACHE)
    if cached is not None and cached[0] == snapshot:
        return cached[1]
    law = offer(measured)
    state[LAW_CACHE] = (snapshot, law)
    return law


def _always(new, old):
    """A controller due at every tick: its new values."""
    return new


def _when(due):
    """A controller due where ``due`` holds: its new values there, the held ones elsewhere."""
    return lambda new, old: ca.if_else(due, new, old)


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


class FusedLoop:
    """The tick and segment functions of one run and the rows they exchange.

    Parameters
    ----------
    wiring : vdc.closed_loop._Wiring
        The checked run set-up.
    laws : dict
        Controller name → its symbolic law, in the wiring's controller order.
    guard : StepGuard or None
    """

    def __init__(self, wiring, laws: dict[str, SymbolicLaw], guard: StepGuard | None) -> None:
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
        self.routes, start, command = [], 0, 0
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
            self.routes.append(_Route(
                name, law, wiring.rates[name] // self.period,
                slice(start, start + law.memory.size),
                list(range(command, command + len(controller.output_names))),
                [published_rows[n] for n in own], [position[outputs[n]] for n in law.measured],
                given))
            start += law.memory.size
            command += len(controller.output_names)
        self.memory0 = np.concatenate([law.memory for law in laws.values()] or [np.zeros(0)])
        self.held0 = wiring.defaults[self.command_rows]
        self.length = -(-self.boundary // self.period)
        """Ticks of the segment function: the most from any step to the next boundary."""
        self.signature = (
            wiring.plant_dt, self.period, wiring.checked, tuple(self.command_rows),
            self.published_names, tuple(self.given_schedules),
            tuple((law.serialized, law.memory.tobytes(), route.ratio,
                   tuple(route.commands), tuple(route.published), tuple(route.measured),
                   tuple(route.given)) for law, route in zip(laws.values(), self.routes,
                                                             strict=True)))
        """What the generated functions depend on: equal for runs of equal controllers."""

    # ------------------------------------------------------------------ the functions
    def _tick(self, steps: int, substeps: int, columns: tuple[int, ...]) -> ca.Function:
        """One controller period: the due controllers, then ``steps`` plant steps."""
        plant, wiring = self.wiring.plant, self.wiring
        n_x, n_u = len(plant.state_names), len(plant.input_names)
        x = ca.MX.sym("x", n_x)
        memory = ca.MX.sym("memory", self.memory0.size)
        held = ca.MX.sym("held", len(self.command_rows))
        published = ca.MX.sym("published", len(self.published_names))
        measured = ca.MX.sym("measured", len(self.measured_rows))
        tick = ca.MX.sym("tick")
        schedule = ca.MX.sym("U", n_u, steps)
        given = ca.MX.sym("R", len(self.given_schedules))
        memory_parts = [memory[i] for i in range(self.memory0.size)]
        held_parts = [held[i] for i in range(len(self.command_rows))]
        published_parts = [published[i] for i in range(len(self.published_names))]
        for route in self.routes:
            sources = {"p": lambda i: published_parts[i], "R": lambda i: given[i],
                       "U": lambda i: schedule[i, 0], "value": lambda v: v}
            r = ca.vertcat(*(sources[kind](where) for kind, where in route.given), ca.MX(0, 1))
            y = ca.vertcat(*(measured[i] for i in route.measured), ca.MX(0, 1))
            m = ca.vertcat(*memory_parts[route.memory], ca.MX(0, 1))
            m_next, commands, values = route.law.function(m, y, r)
            hold = _always if route.ratio == 1 else _when(ca.fmod(tick, route.ratio) == 0)

            for offset, i in enumerate(range(route.memory.start, route.memory.stop)):
                memory_parts[i] = hold(m_next[offset], memory_parts[i])
            for offset, i in enumerate(route.commands):
                held_parts[i] = hold(commands[offset], held_parts[i])
            for offset, i in enumerate(route.published):
                published_parts[i] = hold(values[offset], published_parts[i])
        command_of_row = dict(zip(self.command_rows, held_parts, strict=True))
        applied = ca.vertcat(*(
            ca.repmat(command_of_row[row], 1, steps) if row in command_of_row
            else schedule[row, :] for row in range(n_u)))
        period = plant.step_function(wiring.plant_dt, "rk4", substeps).mapaccum(
            "period", steps)
        states, outputs = period(x, applied)
        measured_next = plant.output_function(
            [plant.output_names[row] for row in self.measured_rows])(states[:, -1],
                                                                     applied[:, -1])
        held_next = ca.vertcat(*held_parts, ca.MX(0, 1))
        published_next = ca.vertcat(*published_parts, ca.MX(0, 1))
        _, rates = plant.stiff_mode_rates
        if columns:
            held_columns = [min(c + 1, steps - 1) for c in columns]
            stiff = rates.map(len(columns))(states[:, list(columns)], applied[:, held_columns])
        else:
            stiff = ca.MX(0, 1)
        return ca.Function(
            "fused_tick",
            [x, memory, held, published, measured, tick, schedule, given],
            [states[:, -1], ca.vertcat(*memory_parts, ca.MX(0, 1)), held_next, published_next,
             measured_next, tick + 1, states, outputs, applied, stiff])

    def initial_measurement(self, x0: np.ndarray, inputs: np.ndarray) -> np.ndarray:
        """What the controllers measure at the start: the outputs at ``x0`` with ``inputs``."""
        return self.wiring.plant.output(0.0, x0, inputs)[self.measured_rows]

    def function(self, steps: int, ticks: int, substeps: int, compiled: bool | str):
        """``ticks`` ticks of ``steps`` plant steps each, as one callable: (x, memory, held,
        published, measured, tick, U, R) → (the six carried values after every tick, X, Y, the
        applied inputs, the stiff-mode rates, 1 per sound tick).

        ``compiled``: True, False, or "cached" (compiled where its library is already built).
        Cached on the plant by the laws and their wiring, so runs of the same controllers
        share it (a sweep over road friction or speed builds it once).
        """
        columns = () if self.guard is None else self.guard.rate_columns(steps)
        key = (self.signature, steps, ticks, substeps, compiled, columns)
        cache = self.wiring.plant.__dict__.setdefault("_fused_functions", {})
        if key not in cache:
            tick = self._tick(steps, substeps, columns)
            segment = tick.mapaccum("fused_segment", ticks, 6)
            arguments = [ca.MX.sym(tick.name_in(i), *self._shape_in(tick, i, ticks))
                         for i in range(tick.n_in())]
            results = segment(*arguments)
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
        held, published, states, outputs = results[2], results[3], results[6], results[7]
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
        Jacobian boundary, or to the last whole tick of the run."""
        crossing = (k // self.boundary + 1) * self.boundary
        return min(-(-(crossing - k) // self.period), (total - k) // self.period)

    def crosses(self, k: int) -> bool:
        """Whether the tick from plant step ``k`` crosses a Jacobian boundary."""
        return (k + self.period) // self.boundary > k // self.boundary

    def non_finite_command(self, held: np.ndarray, published: np.ndarray, t: float) -> None:
        """SimulationError naming the controller and signal of the first non-finite value."""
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


SUBSTEPPED_TICKS = 32
"""Ticks of a segment run with RK4 substeps (a locked wheel at low speed): short, since the
guard may change the substeps at any tick and the rest of the segment is then run again."""


def _substepped_ticks(guard: StepGuard, k: int, period: int, ticks: int, substeps: int,
                      x: np.ndarray, results) -> tuple[int, int, bool]:
    """(ticks of a segment run with ``substeps`` that the numeric loop would keep, the
    substeps it takes next, whether the tick after the kept ones was refused: it needs those
    substeps and runs again).

    The guard judges each tick in turn exactly as in the numeric loop; the kept ticks end at
    the first tick that is not sound (it runs alone), that needs more substeps (refused), or
    after which the guard changes the count.
    """
    sound = results[10].ravel()
    columns = len(guard.rate_columns(period))
    for n in range(ticks):
        if sound[n] != 1.0:
            return n, substeps, False
        first, end = n * period, (n + 1) * period
        start = results[6][:, first - 1] if first else x
        needed, following = guard.after_period(
            k + first, start, results[8][:, first:end], results[6][:, first:end],
            results[9][:, n * columns:(n + 1) * columns] if columns else None, finite=True)
        if needed > substeps:
            return n, needed, True
        if following != substeps:
            return n + 1, following, False
    return ticks, substeps, False


@dataclass
class _Carry:
    """What one tick hands the next: plant state, controller memories, holds, tick count."""

    x: np.ndarray
    memory: np.ndarray
    held: np.ndarray
    published: np.ndarray
    measured: np.ndarray
    tick: float

    def arguments(self) -> tuple:
        return (self.x, self.memory, self.held, self.published, self.measured, self.tick)

    def after(self, results, tick: int, step: int) -> _Carry:
        """The carried values after ``tick`` (0-based) of a call, whose last plant step is
        ``step``."""
        memories, held, published, measured = results[1:5]
        return _Carry(results[6][:, step].copy(), memories[:, tick].copy(),
                      held[:, tick].copy(), published[:, tick].copy(),
                      measured[:, tick].copy(), self.tick + tick + 1)


def run_fused(wiring, laws: dict[str, SymbolicLaw], stop, progress: bool,
              guard: StepGuard | None, log, compiled: bool | str):
    """Run ``wiring`` with its controllers' symbolic laws into ``log``; returns (the plant
    steps run, the stop reason). Same checks as the numeric loop (module text).

    ``compiled``: True, False or "cached" (compiled where the library is already built).
    """
    loop = FusedLoop(wiring, laws, guard)
    plant, plant_dt, total, period = wiring.plant, wiring.plant_dt, wiring.total, wiring.period
    log_time = np.arange(total) * plant_dt
    check = ValidityCheck(plant) if wiring.checked else None
    bar = ProgressBar(total * plant_dt, enabled=progress)
    carry = _Carry(wiring.x0, loop.memory0.copy(), loop.held0.copy(),
                   np.zeros(len(loop.published_names)),
                   loop.initial_measurement(wiring.x0, wiring.defaults), 0.0)

    def inputs(k: int, steps: int, ticks: int) -> tuple[np.ndarray, np.ndarray]:
        """(U, R) of ``ticks`` ticks from plant step ``k``: as the numeric loop samples them."""
        schedule, samples = wiring.sample_schedules(log_time[k:k + steps])
        given = np.array([samples[name] for name in loop.given_schedules]).reshape(-1, ticks)
        return schedule, given

    def finish(k: int, kept: int, results, published, substeps, sound) -> None:
        """Log ``kept`` steps from ``k``; check the validity limits of a period not sound."""
        time = log_time[k:k + kept]
        states, outputs, applied = (results[i][:, :kept] for i in (6, 7, 8))
        log.record(k, time, carry.x, states, applied, outputs, published[:, :kept], substeps)
        if check is not None and not sound:
            check(time, outputs)

    def segment(k: int, ticks: int, length: int, substeps: int, compiled):
        """The padded inputs of ``ticks`` ticks from ``k`` through the ``length``-tick
        function; None where a schedule fails (the tick alone raises as the numeric loop)."""
        try:
            schedule, given = inputs(k, ticks * period, ticks)
        except SimulationError:
            return None
        if ticks < length:  # the last column repeated: computed, never kept
            schedule = np.concatenate([schedule, np.repeat(
                schedule[:, -1:], (length - ticks) * period, axis=1)], axis=1)
            given = np.concatenate([given, np.repeat(given[:, -1:], length - ticks, axis=1)],
                                   axis=1)
        return loop.function(period, length, substeps, compiled).views(
            *carry.arguments(), schedule, given)

    def keep(k: int, results, accepted: int, substeps: int) -> tuple[int, bool]:
        """Log the first ``accepted`` ticks of a segment; (the next step, whether a stop
        condition ended the run)."""
        nonlocal carry, stop_reason
        kept = accepted * period
        hit = first_stop(stop, log_time[k:k + kept], plant.output_names, results[7][:, :kept])
        if hit is not None:
            kept = hit[0] + 1
            stop_reason = str(hit[1])
        published = np.repeat(results[3][:, :accepted], period, axis=1)
        finish(k, kept, results, published, substeps, True)
        carry = carry.after(results, accepted - 1, accepted * period - 1)
        bar.update((k + kept) * plant_dt)
        return k + kept, hit is not None

    k, substeps, start_substeps, stop_reason = 0, None, None, "time"
    length = loop.length
    while k < total:
        interrupts.raise_if_requested()
        ticks = loop.ticks_to_boundary(k, total) if not start_substeps else 0
        one_step = substeps in (None, 1) and (guard is None or guard.jacobian_substeps == 1)
        results = None
        if ticks and one_step:
            results = segment(k, ticks, length, 1, compiled)
        if results is not None:
            good = results[10].ravel()[:ticks] == 1.0
            if guard is not None and results[9].size:
                fastest = results[9].max(axis=0).reshape(length, -1).max(axis=1)[:ticks]
                good &= fastest <= guard.rate_limit
            if substeps is None and good[0]:  # the run's start: the guard's first reading
                substeps = 1 if guard is None else guard.at_start(carry.x, results[8][:, 0])
                good[0] = substeps == 1
            accepted = ticks if good.all() else int(np.argmin(good))
            last = (ticks - 1) * period
            if accepted == ticks and guard is not None and loop.crosses(k + last):
                columns = len(guard.rate_columns(period))
                needed, _ = guard.after_period(
                    k + last, results[6][:, last - 1] if last else carry.x,
                    results[8][:, last:ticks * period], results[6][:, last:ticks * period],
                    results[9][:, (ticks - 1) * columns:ticks * columns] if columns else None,
                    finite=True)
                if needed > 1:
                    accepted, start_substeps = ticks - 1, needed
            if accepted:
                k, stopped = keep(k, results, accepted, 1)
                if stopped:
                    break
            if accepted == ticks:
                continue
        elif ticks and guard is not None and substeps is not None:
            ticks = min(ticks, SUBSTEPPED_TICKS)
            results = segment(k, ticks, SUBSTEPPED_TICKS, substeps, compiled is True)
            if results is not None:
                accepted, following, refused = _substepped_ticks(
                    guard, k, period, ticks, substeps, carry.x, results)
                if accepted:
                    k, stopped = keep(k, results, accepted, substeps)
                    if stopped:
                        break
                if refused:  # that tick again, alone, with the substeps it needs
                    start_substeps = following
                    continue
                if accepted:
                    substeps = following
                    continue
        # one tick alone, through the numeric loop's checks
        steps = min(period, total - k)
        schedule, given = inputs(k, steps, 1)
        attempt = start_substeps or substeps or 1
        start_substeps = None
        while True:
            results = loop.function(steps, 1, attempt, False)(*carry.arguments(), schedule,
                                                              given)
            held, published = results[2][:, 0], results[3][:, 0]
            if not (np.isfinite(held).all() and np.isfinite(published).all()):
                loop.non_finite_command(held, published, log_time[k])
            if substeps is None:
                substeps = 1 if guard is None else guard.at_start(carry.x, results[8][:, 0])
                if substeps != attempt:
                    attempt = substeps
                    continue
            if guard is None:
                following = attempt
                break
            columns = guard.rate_columns(steps)
            needed, following = guard.after_period(k, carry.x, results[8], results[6],
                                                   results[9] if columns else None)
            if needed <= attempt:
                break
            attempt = needed
        substeps = following
        sound = wiring.checked and bool(results[10].item() == 1.0)
        if not sound and not np.isfinite(results[6]).all():
            raise_non_finite(plant, results[6], log_time[k:k + steps] + plant_dt)
        hit = first_stop(stop, log_time[k:k + steps], plant.output_names, results[7])
        kept = steps if hit is None else hit[0] + 1
        if hit is not None:
            stop_reason = str(hit[1])
        finish(k, kept, results, np.repeat(results[3], steps, axis=1), attempt, sound)
        carry = carry.after(results, 0, steps - 1)
        k += kept
        bar.update(k * plant_dt)
        if hit is not None:
            break
    bar.close()
    return k, stop_reason
