"""Error types of vdc.

Every message says what was expected and what was found; a misspelt name gets the nearest
valid one through :func:`did_you_mean`.
"""

from __future__ import annotations

import difflib
from collections.abc import Iterable

__all__ = [
    "ChoiceError",
    "ConfigError",
    "MetricError",
    "ParameterError",
    "SimulationError",
    "SolverError",
    "TirFormatError",
    "RunInterrupted",
    "ValidityError",
    "did_you_mean",
]


class ParameterError(ValueError):
    """A parameter value is outside its valid range (names the field, the value and the range)."""


class ConfigError(ValueError):
    """A configuration (TOML file, preset name, keyword) is malformed or names something unknown."""


class ChoiceError(ConfigError, ParameterError):
    """A name that is not one of the valid choices (names the argument, the value, the valid
    names and the nearest one). Both a ConfigError and a ParameterError, so either catches it."""


class MetricError(ValueError):
    """A metric cannot judge the run it was given (a stop that did not stop, a manoeuvre
    without the instants the metric needs): it says what it needed and what it found, rather
    than return a number that means nothing."""


class TirFormatError(ValueError):
    """A TNO ``.tir`` tyre property file cannot be parsed.

    Parameters
    ----------
    message
        What was expected and what was found.
    file, line, section
        Where the problem is (any may be ``None`` when unknown).
    """

    def __init__(
        self,
        message: str,
        *,
        file: str | None = None,
        line: int | None = None,
        section: str | None = None,
    ) -> None:
        where = ", ".join(
            part
            for part in (
                f"file {file}" if file else "",
                f"line {line}" if line is not None else "",
                f"section [{section}]" if section else "",
            )
            if part
        )
        super().__init__(f"{message} ({where})" if where else message)
        self.file, self.line, self.section = file, line, section


class SolverError(RuntimeError):
    """A numerical solver did not succeed; ``status`` holds the solver's own status.

    Parameters
    ----------
    message : str
        What failed, in words.
    status : object
        The solver's own status (an OSQP status string, IPOPT's return status).
    """

    def __init__(self, message: str, *, status: object = None) -> None:
        super().__init__(f"{message} (solver status: {status})" if status is not None else message)
        self.status = status


class SimulationError(RuntimeError):
    """A simulation produced a non-finite state or cannot continue (names the state and time).

    ``result``: where the loop raised it, the :class:`~vdc.simulation.results.SimResult` of the run
    up to there (``None`` otherwise).
    """

    result = None


class RunInterrupted(KeyboardInterrupt):
    """Ctrl-C during a run: ``result`` holds the :class:`~vdc.simulation.results.SimResult` so
    far.

    Parameters
    ----------
    message : str
        What was interrupted.
    result : SimResult, optional
        The run up to the interrupt.
    """

    def __init__(self, message: str, result=None) -> None:
        super().__init__(message)
        self.result = result


class ValidityError(SimulationError):
    """A run left the range where its plant's model holds (a rollover in a planar model, a
    roll angle beyond a linear roll model). ``plant``, ``signal``, ``value`` and ``time`` [s]
    say where.

    Parameters
    ----------
    message : str
        What happened, in words.
    plant : str
        The plant's class name.
    signal : str
        The output that left its range.
    value : float
        Its value there.
    time : float
        When [s].
    """

    def __init__(self, message: str, *, plant: str, signal: str, value: float,
                 time: float) -> None:
        super().__init__(message)
        self.plant, self.signal, self.value, self.time = plant, signal, value, time

    def __reduce__(self):
        """Pickled with its fields (a batch's worker process sends it back)."""
        return _validity_error, (str(self), self.plant, self.signal, self.value, self.time)


def _validity_error(message: str, plant: str, signal: str, value: float,
                    time: float) -> ValidityError:
    return ValidityError(message, plant=plant, signal=signal, value=value, time=time)


def did_you_mean(name: str, valid: Iterable[str]) -> str:
    """Return ``" Did you mean 'x'?"`` for the closest valid name, or ``""`` if none is close.

    Parameters
    ----------
    name
        The name that was given.
    valid
        The names that would have been accepted.
    """
    matches = difflib.get_close_matches(name, list(valid), n=1, cutoff=0.6)
    return f" Did you mean {matches[0]!r}?" if matches else ""
