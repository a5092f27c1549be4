"""Run-time state feedback u = u₀ − K (x − x₀), with the state assembled by signal name.

Each state of the design is found by name, in this order:

- ``<signal>_error_integral``: integrated here, ξ ← ξ + dt (y[signal] − reference), with
  the reference ``<signal>_reference`` from ``r`` (forward Euler at the controller rate);
- any other name: the measurement ``y[name]`` if the plant outputs it, else ``r[name]``
  (reference states such as ``yaw_rate_reference`` come from the manoeuvre's references).

With a :class:`~controllers.optimal.gain_schedule.GainSchedule`, K is interpolated at the measured
scheduling signal (``vx``) every sample. Inputs are clipped to optional limits; the integral is
not advanced while an input is saturated in the direction that would wind it up further
(conditional integration).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from controllers.optimal.gain_schedule import GainSchedule
from controllers.optimal.lqr import LQRDesign
from vdc import backend as bk
from vdc.errors import ConfigError, ParameterError, did_you_mean
from vdc.symbolic_law import SymbolicLaw, build_law
from vdc.validation import positive_argument

__all__ = ["INTEGRAL_SUFFIX", "StateFeedback", "signal_value"]

INTEGRAL_SUFFIX = "_error_integral"
REFERENCE_SUFFIX = "_reference"


def signal_value(name: str, *sources: Mapping[str, float]) -> float:
    """``name`` from the first of ``sources`` that has it, else a ConfigError listing them.

    Parameters
    ----------
    name : str
        The signal.
    sources : mapping of str to float
        Where to look, in order.
    """
    for source in sources:
        if name in source:
            return float(source[name])
    available = tuple(key for source in sources for key in source)
    raise ConfigError(f"signal {name!r} is not available; have {available}."
                      f"{did_you_mean(name, available)}")


@dataclass
class StateFeedback:
    """A sampled state-feedback controller (Controller protocol).

    Parameters
    ----------
    design : LQRDesign or GainSchedule
        Gains and the state/input names.
    dt : float
        Sample time [s].
    limits : mapping, optional
        ``{input name: (lower, upper)}`` saturation of the commands.
    operating_point : mapping, optional
        x₀ and u₀ by name (default zero).
    schedule_signal : str
        Measured signal the schedule is interpolated at (default ``vx``).
    gains_given : bool
        The symbolic law reads each gain entry from ``r`` under :meth:`gain_names` (default
        the design's value): what :func:`vdc.simulation.gradient.loop_gradient` differentiates a
        metric by. The numeric ``step`` always uses the design's gains. Not with a schedule.
    """

    design: LQRDesign | GainSchedule
    dt: float = 0.01
    limits: Mapping[str, tuple[float, float]] | None = None
    operating_point: Mapping[str, float] | None = None
    schedule_signal: str = "vx"
    gains_given: bool = False
    output_names: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        if not isinstance(self.design, LQRDesign | GainSchedule):
            raise TypeError("design must be an LQRDesign or a GainSchedule; got "
                            f"{type(self.design).__name__}")
        positive_argument("dt", self.dt, "s")
        if self.gains_given and isinstance(self.design, GainSchedule):
            raise ConfigError("gains_given needs one LQRDesign, not a gain schedule")
        self.output_names = tuple(self.design.input_names)
        self._lower = np.full(len(self.output_names), -np.inf)
        self._upper = np.full(len(self.output_names), np.inf)
        for name, (low, high) in (self.limits or {}).items():
            if name not in self.output_names:
                raise ConfigError(f"limit for {name!r}, which is not a commanded input "
                                  f"{self.output_names}.{did_you_mean(name, self.output_names)}")
            if not low <= high:
                raise ParameterError(f"limits[{name!r}]: lower {low} must not exceed upper "
                                     f"{high}")
            index = self.output_names.index(name)
            self._lower[index], self._upper[index] = low, high
        point = dict(self.operating_point or {})
        known = (*self.design.state_names, *self.output_names)
        for name in point:
            if name not in known:
                raise ConfigError(f"operating point names {name!r}, not a state or input "
                                  f"{known}.{did_you_mean(name, known)}")
        self._x0 = np.array([point.get(n, 0.0) for n in self.design.state_names])
        self._u0 = np.array([point.get(n, 0.0) for n in self.output_names])
        self._integrals = [i for i, n in enumerate(self.design.state_names)
                           if n.endswith(INTEGRAL_SUFFIX)]
        self._reads = self._signals_read()
        self.reset()

    def reset(self) -> None:
        """Error integrals back to zero."""
        self._state = np.zeros(len(self.design.state_names))

    def gain_names(self) -> dict[str, float]:
        """``gain[<input>,<state>]`` → K entry: the names a ``gains_given`` law reads."""
        return {f"gain[{u},{x}]": float(self.design.gain[i, j])
                for i, u in enumerate(self.output_names)
                for j, x in enumerate(self.design.state_names)}

    def gain(self, y: Mapping[str, float]) -> np.ndarray:
        """K for this sample (interpolated in a schedule).

        Parameters
        ----------
        y : mapping of str to float
            The sample's measurements (the schedule's speed).
        """
        if isinstance(self.design, GainSchedule):
            return self.design.gain(float(y[self.schedule_signal]))
        return self.design.gain

    def _signals_read(self) -> list[str]:
        """Every signal a sample reads: the measured states, each integrated error's signal and
        its reference, and the scheduling signal of a gain schedule."""
        names, integrals = self.design.state_names, set(self._integrals)
        wanted = [n for i, n in enumerate(names) if i not in integrals]
        for index in self._integrals:
            base = names[index][: -len(INTEGRAL_SUFFIX)]
            wanted += [base, base + REFERENCE_SUFFIX]
        if isinstance(self.design, GainSchedule):
            wanted.append(self.schedule_signal)
        return list(dict.fromkeys(wanted))

    def step(self, t, y, r) -> dict[str, float]:
        """One sample: :meth:`sample` on numbers (the body the fused loop runs on symbols)."""
        signals = {name: signal_value(name, y, r) for name in self._reads}
        memory, command = self.sample(self._state.tolist(), signals, signals)
        self._state = np.array(memory, dtype=float)
        return {name: float(value) for name, value in command.items()}

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw:
        """The sample as a :class:`~vdc.symbolic_law.SymbolicLaw` (memory: the error
        integrals; a name the plant measures is read from ``y``, any other from ``r``).

        Parameters
        ----------
        measured : tuple of str
            The signals the plant measures (read from ``y``; any other from ``r``).
        """
        wanted = self._reads
        reads = tuple(n for n in wanted if n in measured)
        given = {n: None for n in wanted if n not in measured}
        if self.gains_given:
            given.update(self.gain_names())
        return build_law(self, measured, reads, given,
                         np.zeros(len(self.design.state_names)), self.sample)

    def sample(self, memory, y, r):
        """One sample on numbers or symbols: (the next memory's entries, the commands by name);
        memory holds the error integrals at their states' places. The conditional integration:
        an error is not integrated where it would push an input already at its bound further
        (u = clip(u_0 − K (x − x_0))).

        Parameters
        ----------
        memory : numpy.ndarray or casadi.SX
            The error integrals at their states' places.
        y, r : mapping
            The measurements and the references.
        """
        names, integrals = self.design.state_names, set(self._integrals)

        def value(name):
            return y[name] if name in y else r[name]

        x = [memory[i] if i in integrals else value(n) for i, n in enumerate(names)]
        if isinstance(self.design, GainSchedule):
            gain = self.design.gain_entries(value(self.schedule_signal))
        elif self.gains_given and bk.is_symbolic(*r.values()):
            gain = [[r[f"gain[{u},{state}]"] for state in names] for u in self.output_names]
        else:
            gain = self.design.gain.tolist()
        wanted, command = [], []
        for j, row in enumerate(gain):
            total = float(self._u0[j])
            for i, entry in enumerate(row):
                total = total - entry * (x[i] - float(self._x0[i]))
            wanted.append(total)
            command.append(bk.clip(total, float(self._lower[j]), float(self._upper[j])))
        next_memory = [memory[i] for i in range(len(names))]
        for index in self._integrals:
            base = names[index][: -len(INTEGRAL_SUFFIX)]
            error = value(base) - value(base + REFERENCE_SUFFIX)
            blocked = False
            for j, row in enumerate(gain):  # conditional integration, as in step
                push = -row[index] * error
                winding = bk.both(wanted[j] != command[j],
                                  bk.sign(push) == bk.sign(wanted[j] - command[j]))
                blocked = bk.either(blocked, winding)
            next_memory[index] = bk.where(blocked, memory[index], memory[index] + self.dt * error)
        return next_memory, dict(zip(self.output_names, command, strict=True))
