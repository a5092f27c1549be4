"""A controller closed on measurements: the signals it reads taken from sensors and estimators.

Every controller of vdc reads its signals by name from the plant's outputs ``y`` (the truth)
and from ``r`` (schedules and published signals). :class:`Measured` wraps one and hands it,
under the names it reads, the signals a sensor or an estimator publishes instead:
``Measured(abs, {"vx": "vx_estimate", "wheel_speed_fl": "wheel_speed_measured_fl", ...})``.
What the mapping does not name comes from the truth only where ``truth`` allows it; every
other read is refused before the run, so a controller declared to run on estimates cannot
read the plant's true state by accident.

Where the controller offers a symbolic law, so does the wrapper: the controller's law with
its reads rewired to the sources (:meth:`Measured.symbolic_law`), so a loop closed on
sensors and estimators fuses when each of them offers one too.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import casadi as ca

from vdc.errors import ConfigError, did_you_mean
from vdc.signals import read_signals
from vdc.symbolic_law import SymbolicLaw

__all__ = ["Measured"]


@dataclass
class Measured:
    """``controller`` reading ``sources[name]`` wherever it reads ``name``.

    Parameters
    ----------
    controller : Controller
        Any controller that names what it reads (``reads``; and ``demands``, the driver's
        signals it reads from ``r``, such as ESC's ``steer_front``).
    sources : mapping
        Name the controller reads → the signal it gets instead (a sensor's ``*_measured``, an
        estimator's ``*_estimate``). The name is replaced in ``y`` and in ``r`` alike (the
        driver's steer, a schedule, can so come from the steering-angle sensor).
    truth : tuple of str
        Reads left to the plant's true outputs (none by default).

    Notes
    -----
    The wrapper has the controller's ``dt``, ``output_names``, ``published_names`` and
    ``signal_units``; its ``reads`` are the sources and the truths, checked by the loop.
    """

    controller: object
    sources: Mapping[str, str]
    truth: tuple[str, ...] = ()
    reads: tuple[str, ...] = field(init=False)
    dt: float = field(init=False)
    output_names: tuple[str, ...] = field(init=False)
    published_names: tuple[str, ...] = field(init=False)
    signal_units: dict[str, str] = field(init=False)

    def __post_init__(self) -> None:
        reads = tuple(getattr(self.controller, "reads", None) or ())
        wanted = (*reads, *(getattr(self.controller, "demands", None) or ()))
        if not reads:
            raise ConfigError(f"{type(self.controller).__name__} does not name what it reads "
                              "(reads); Measured cannot wire it to measurements")
        self.sources, self.truth = dict(self.sources), tuple(self.truth)
        for name in (*self.sources, *self.truth):
            if name not in wanted:
                raise ConfigError(f"{type(self.controller).__name__} does not read {name!r}; "
                                  f"it reads {wanted}.{did_you_mean(name, wanted)}")
        missing = [n for n in reads if n not in self.sources and n not in self.truth]
        if missing:
            raise ConfigError(f"{type(self.controller).__name__} reads {missing}, which "
                              "neither sources (a measurement) nor truth gives")
        self.reads = (*self.sources.values(), *self.truth)
        self.dt = self.controller.dt
        self.output_names = tuple(self.controller.output_names)
        self.published_names = tuple(getattr(self.controller, "published_names", ()) or ())
        self.signal_units = dict(getattr(self.controller, "signal_units", {}) or {})

    def reset(self) -> None:
        self.controller.reset()

    def step(self, t: float, y: Mapping[str, float], r: Mapping[str, float]) -> Mapping:
        """The controller's step on the measurements: its reads by their own names."""
        given = read_signals(self.sources.values(), y, r)
        measured = {name: given[source] for name, source in self.sources.items()}
        measured.update({name: y[name] for name in self.truth})
        return self.controller.step(t, measured, {**r, **measured})

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw | None:
        """The controller's law reading the sources: a source some plant output names comes
        from ``y``, every other (a sensor's or an estimator's) from ``r``; the truths from
        ``y``; what the controller reads from ``r`` and no source replaces, from ``r`` as
        before. None where the controller offers no law.

        Parameters
        ----------
        measured : tuple of str
            The plant's output names.
        """
        offer = getattr(self.controller, "symbolic_law", None)
        if offer is None:
            return None
        inner = offer(tuple(self.controller.reads))  # what it reads from y, as it names it
        if inner is None:
            return None
        outer_y: dict[str, int] = {}
        outer_r: dict[str, float | None] = {}

        def wire(source: str) -> tuple[str, str]:
            """A signal the wrapper reads: from y where the plant outputs it, else from r."""
            if source in measured:
                outer_y.setdefault(source, len(outer_y))
                return "y", source
            outer_r.setdefault(source, None)
            return "r", source

        def given(name: str, default: float | None) -> tuple[str, str]:
            """A signal the controller reads from r and no source replaces."""
            outer_r.setdefault(name, default)
            return "r", name

        inner_y = [wire(self.sources.get(name, name)) for name in inner.measured]
        inner_r = [wire(self.sources[name]) if name in self.sources else given(name, default)
                   for name, default in inner.given.items()]
        drawn = 0 if inner.draws is None else inner.draws.count
        m = ca.SX.sym("memory", inner.memory.size)
        y = ca.SX.sym("y", len(outer_y))
        r = ca.SX.sym("r", len(outer_r) + drawn)
        r_rows = {name: i for i, name in enumerate(outer_r)}

        def entry(kind: str, name: str) -> ca.SX:
            return y[outer_y[name]] if kind == "y" else r[r_rows[name]]

        outputs = inner.function(m, ca.vertcat(*(entry(*w) for w in inner_y), ca.SX(0, 1)),
                                 ca.vertcat(*(entry(*w) for w in inner_r),
                                            r[len(outer_r):], ca.SX(0, 1)))
        function = ca.Function(f"Measured_{inner.function.name()}", [m, y, r], list(outputs),
                               ["memory", "y", "r"], ["memory_next", "commands", "published"])
        return SymbolicLaw(inner.memory, tuple(outer_y), outer_r, function, inner.draws)
