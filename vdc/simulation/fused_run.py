"""A fused run: the segments of :mod:`vdc.simulation.fused_loop` driven through a whole run.

Each pass of the run takes the longest stretch the numeric loop would take unchanged:

1. a **segment** of single-step ticks up to the next Jacobian boundary, kept up to its first
   tick that is not sound, that the stability guard would refuse, or that a stop condition
   ends;
2. where the guard keeps RK4 substeps, a **substepped segment** of at most
   :data:`SUBSTEPPED_TICKS` ticks, whose ticks the guard judges one by one;
3. otherwise **one tick alone**, through exactly the numeric loop's checks (the error, the
   substeps or the stop come where the numeric loop meets them).

The run is the numeric loop's, to rounding (the module text of
:mod:`vdc.simulation.fused_loop`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vdc.errors import SimulationError
from vdc.simulation import interrupts
from vdc.simulation.fused_loop import FusedLoop, SegmentResults
from vdc.simulation.loop_checks import first_stop, raise_non_finite
from vdc.simulation.progress import ProgressBar
from vdc.simulation.run_log import RunLog
from vdc.simulation.step_guard import StepGuard
from vdc.simulation.wiring import Wiring
from vdc.symbolic_law import SymbolicLaw
from vdc.validity import ValidityCheck

__all__ = ["FusedRun", "SUBSTEPPED_TICKS"]

SUBSTEPPED_TICKS = 32
"""Ticks of a segment run with RK4 substeps (a locked wheel at low speed): short, since the
guard may change the substeps at any tick and the rest of the segment is then run again."""


@dataclass
class Carry:
    """What one tick hands the next: plant state, controller memories, holds, tick count."""

    x: np.ndarray
    memory: np.ndarray
    held: np.ndarray
    published: np.ndarray
    measured: np.ndarray
    tick: float

    def arguments(self) -> tuple:
        return (self.x, self.memory, self.held, self.published, self.measured, self.tick)

    def after(self, results: SegmentResults, tick: int, step: int) -> Carry:
        """The carried values after ``tick`` (0-based) of a call, whose last plant step is
        ``step``."""
        return Carry(results.states[:, step].copy(), results.memory[:, tick].copy(),
                     results.held[:, tick].copy(), results.published[:, tick].copy(),
                     results.measured[:, tick].copy(), self.tick + tick + 1)


def guard_after_tick(guard: StepGuard, k: int, x: np.ndarray, results: SegmentResults,
                     period: int, tick: int) -> tuple[int, int]:
    """The guard's (substeps needed, substeps next) after ``tick`` (0-based) of a segment that
    started at plant step ``k`` from the state ``x``: its reading of that tick's columns, as
    the numeric loop's after that period."""
    columns = len(guard.rate_columns(period))
    first, end = tick * period, (tick + 1) * period
    return guard.after_period(
        k + first, results.states[:, first - 1] if first else x,
        results.applied[:, first:end], results.states[:, first:end],
        results.stiff_rates[:, tick * columns:(tick + 1) * columns] if columns else None,
        finite=True)


def substepped_ticks(guard: StepGuard, k: int, period: int, ticks: int, substeps: int,
                     x: np.ndarray, results: SegmentResults) -> tuple[int, int, bool]:
    """(ticks of a segment run with ``substeps`` that the numeric loop would keep, the
    substeps it takes next, whether the tick after the kept ones was refused: it needs those
    substeps and runs again).

    The guard judges each tick in turn exactly as in the numeric loop; the kept ticks end at
    the first tick that is not sound (it runs alone), that needs more substeps (refused), or
    after which the guard changes the count.
    """
    sound = results.sound.ravel()
    for n in range(ticks):
        if sound[n] != 1.0:
            return n, substeps, False
        needed, following = guard_after_tick(guard, k, x, results, period, n)
        if needed > substeps:
            return n, needed, True
        if following != substeps:
            return n + 1, following, False
    return ticks, substeps, False


class FusedRun:
    """One fused run of ``wiring`` with its controllers' symbolic ``laws`` into ``log``.

    Parameters
    ----------
    wiring : vdc.simulation.wiring.Wiring
    laws : dict
        Controller name → its symbolic law.
    stop : sequence of callables
        The stop conditions (as :func:`vdc.simulate`'s).
    progress : bool
    guard : StepGuard or None
    log : vdc.simulation.run_log.RunLog
    compiled : bool or "cached"
        Compile the segment functions (True), not (False), or where the library is already
        built ("cached").
    """

    def __init__(self, wiring: Wiring, laws: dict[str, SymbolicLaw], stop, progress: bool,
                 guard: StepGuard | None, log: RunLog, compiled: bool | str) -> None:
        self.loop = loop = FusedLoop(wiring, laws, guard)
        self.wiring, self.stop, self.guard, self.log, self.compiled = (wiring, stop, guard,
                                                                       log, compiled)
        self.log_time = np.arange(wiring.total) * wiring.plant_dt
        self.check = ValidityCheck(wiring.plant) if wiring.checked else None
        self.bar = ProgressBar(wiring.total * wiring.plant_dt, enabled=progress)
        self.carry = Carry(wiring.x0, loop.memory0.copy(), loop.held0.copy(),
                           np.zeros(len(loop.published_names)),
                           loop.initial_measurement(wiring.x0, wiring.defaults), 0.0)
        self.drawn = loop.drawn_inputs(-(-wiring.total // wiring.period))
        """The laws' random numbers, one column per tick of the run."""
        self.k = 0
        """The plant steps run so far."""
        self.substeps: int | None = None
        """The RK4 substeps the guard keeps (None before its first reading)."""
        self.start_substeps: int | None = None
        """The substeps a refused tick must run again with, alone."""
        self.stop_reason = "time"
        self.stopped = False

    def run(self) -> tuple[int, str]:
        """Run to the end or the first stop; (the plant steps run, the stop reason)."""
        guard, total = self.guard, self.wiring.total
        while self.k < total and not self.stopped:
            interrupts.raise_if_requested()
            ticks = self.loop.ticks_to_boundary(self.k, total) if not self.start_substeps else 0
            one_step = (self.substeps in (None, 1)
                        and (guard is None or guard.jacobian_substeps == 1))
            done = None
            if ticks and one_step:
                done = self.single_step_segment(ticks)
            if done is None and ticks and guard is not None and self.substeps is not None:
                done = self.substepped_segment(min(ticks, SUBSTEPPED_TICKS))
            if not done and not self.stopped:
                self.tick_alone()
        self.bar.close()
        return self.k, self.stop_reason

    # ------------------------------------------------------------------ the three passes
    def single_step_segment(self, ticks: int) -> bool | None:
        """Keep what the numeric loop would of ``ticks`` single-step ticks: whether all were
        kept (None where a schedule fails: the segment was not run).

        Parameters
        ----------
        ticks : int
            Ticks of the segment.
        """
        loop, guard, period = self.loop, self.guard, self.loop.period
        results = self.segment(ticks, loop.length, 1, self.compiled)
        if results is None:
            return None
        good = results.sound.ravel()[:ticks] == 1.0
        if guard is not None and results.stiff_rates.size:
            fastest = results.stiff_rates.max(axis=0).reshape(loop.length, -1).max(axis=1)
            good &= fastest[:ticks] <= guard.rate_limit
        if self.substeps is None and good[0]:  # the run's start: the guard's first reading
            self.substeps = 1 if guard is None else guard.at_start(self.carry.x,
                                                                   results.applied[:, 0])
            good[0] = self.substeps == 1
        accepted = ticks if good.all() else int(np.argmin(good))
        last = (ticks - 1) * period
        if accepted == ticks and guard is not None and loop.crosses(self.k + last):
            needed, _ = guard_after_tick(guard, self.k, self.carry.x, results, period,
                                         ticks - 1)
            if needed > 1:
                accepted, self.start_substeps = ticks - 1, needed
        if accepted:
            self.keep(results, accepted, 1)
        return accepted == ticks

    def substepped_segment(self, ticks: int) -> bool:
        """Keep what the numeric loop would of ``ticks`` ticks with the guard's substeps:
        whether the run goes on from the kept ones (else the next tick runs alone).

        Parameters
        ----------
        ticks : int
            Ticks of the segment.
        """
        results = self.segment(ticks, SUBSTEPPED_TICKS, self.substeps, self.compiled is True)
        if results is None:
            return False
        accepted, following, refused = substepped_ticks(
            self.guard, self.k, self.loop.period, ticks, self.substeps, self.carry.x, results)
        if accepted:
            self.keep(results, accepted, self.substeps)
            if self.stopped:
                return True
        if refused:  # that tick again, alone, with the substeps it needs
            self.start_substeps = following
            return True
        if accepted:
            self.substeps = following
        return bool(accepted)

    def tick_alone(self) -> None:
        """One tick through the numeric loop's checks: non-finite commands, the guard's
        substeps, the validity limits, the stop conditions."""
        loop, guard, wiring, k = self.loop, self.guard, self.wiring, self.k
        steps = min(loop.period, wiring.total - k)
        schedule, given = self.inputs(k, steps, 1)
        attempt = self.start_substeps or self.substeps or 1
        self.start_substeps = None
        while True:
            results = loop.run(steps, 1, attempt, False, self.carry.arguments(), schedule,
                               given, views=False)
            held, published = results.held[:, 0], results.published[:, 0]
            if not (np.isfinite(held).all() and np.isfinite(published).all()):
                loop.non_finite_command(held, published, self.log_time[k])
            if self.substeps is None:
                self.substeps = 1 if guard is None else guard.at_start(self.carry.x,
                                                                       results.applied[:, 0])
                if self.substeps != attempt:
                    attempt = self.substeps
                    continue
            if guard is None:
                following = attempt
                break
            columns = guard.rate_columns(steps)
            needed, following = guard.after_period(
                k, self.carry.x, results.applied, results.states,
                results.stiff_rates if columns else None)
            if needed <= attempt:
                break
            attempt = needed
        self.substeps = following
        sound = wiring.checked and bool(results.sound.item() == 1.0)
        time = self.log_time[k:k + steps]
        if not sound and not np.isfinite(results.states).all():
            raise_non_finite(wiring.plant, results.states, time + wiring.plant_dt)
        hit = first_stop(self.stop, time, wiring.plant.output_names, results.outputs)
        kept = steps if hit is None else hit[0] + 1
        if hit is not None:
            self.stop_reason, self.stopped = str(hit[1]), True
        self.record(kept, results, np.repeat(results.published, steps, axis=1), attempt,
                    sound)
        self.carry = self.carry.after(results, 0, steps - 1)
        self.k += kept
        self.bar.update(self.k * wiring.plant_dt)

    # ------------------------------------------------------------------ shared steps
    def inputs(self, k: int, steps: int, ticks: int) -> tuple[np.ndarray, np.ndarray]:
        """(U, R) of ``ticks`` ticks from plant step ``k``: as the numeric loop samples them.

        Parameters
        ----------
        k : int
            The plant step the segment starts at.
        steps : int
            Plant steps per tick.
        ticks : int
            Ticks of the segment.
        """
        schedule, samples = self.wiring.sample_schedules(self.log_time[k:k + steps])
        given = np.array([samples[name] for name in self.loop.given_schedules])
        first = k // self.loop.period
        return schedule, np.concatenate([given.reshape(-1, ticks),
                                         self.drawn[:, first:first + ticks]])

    def segment(self, ticks: int, length: int, substeps: int,
                compiled: bool | str) -> SegmentResults | None:
        """``ticks`` ticks from the current step through the ``length``-tick function, the
        inputs padded; None where a schedule fails (the tick alone raises as the numeric loop
        does).

        Parameters
        ----------
        ticks : int
            Ticks to run.
        length : int
            Ticks of the function called (the segment is padded to it).
        substeps : int
            RK4 substeps per plant step.
        compiled : bool or str
            As for :meth:`vdc.simulation.fused_loop.FusedLoop.function`.
        """
        period = self.loop.period
        try:
            schedule, given = self.inputs(self.k, ticks * period, ticks)
        except SimulationError:
            return None
        if ticks < length:  # the last column repeated: computed, never kept
            schedule = np.concatenate([schedule, np.repeat(
                schedule[:, -1:], (length - ticks) * period, axis=1)], axis=1)
            given = np.concatenate([given, np.repeat(given[:, -1:], length - ticks, axis=1)],
                                   axis=1)
        return self.loop.run(period, length, substeps, compiled, self.carry.arguments(),
                             schedule, given)

    def keep(self, results: SegmentResults, accepted: int, substeps: int) -> None:
        """Log the first ``accepted`` ticks of a segment (up to a stop condition's step).

        Parameters
        ----------
        results : SegmentResults
            The segment's results.
        accepted : int
            Ticks to keep.
        substeps : int
            The substeps they ran with.
        """
        period = self.loop.period
        kept = accepted * period
        hit = first_stop(self.stop, self.log_time[self.k:self.k + kept],
                         self.wiring.plant.output_names, results.outputs[:, :kept])
        if hit is not None:
            kept = hit[0] + 1
            self.stop_reason, self.stopped = str(hit[1]), True
        published = np.repeat(results.published[:, :accepted], period, axis=1)
        self.record(kept, results, published, substeps, True)
        self.carry = self.carry.after(results, accepted - 1, accepted * period - 1)
        self.k += kept
        self.bar.update(self.k * self.wiring.plant_dt)

    def record(self, kept: int, results: SegmentResults, published: np.ndarray,
               substeps: int, sound: bool) -> None:
        """Log ``kept`` steps from the current one; check the validity limits of a stretch
        that is not sound.

        Parameters
        ----------
        kept : int
            Plant steps to log.
        results : SegmentResults
            The segment's results.
        published : numpy.ndarray
            The published signals of each step.
        substeps : int
            The substeps they ran with.
        sound : bool
            Whether the segment's function found the stretch finite and inside the limits.
        """
        time = self.log_time[self.k:self.k + kept]
        states, outputs = results.states[:, :kept], results.outputs[:, :kept]
        self.log.record(self.k, time, self.carry.x, states, results.applied[:, :kept],
                        outputs, published[:, :kept], substeps)
        if self.check is not None and not sound:
            self.check(time, outputs)
