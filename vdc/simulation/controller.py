"""The Controller protocol and the checks of what a controller returns.

A controller is anything with ``dt`` [s], ``output_names`` (the plant inputs it drives),
``reset()`` and ``step(t, y, r)`` returning a mapping of its outputs (and of the signals it
publishes) to numbers. :func:`named_controllers` takes the forms :func:`vdc.simulate` accepts;
:func:`check_first_command` and :func:`apply_command` check each command before it reaches the
plant.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from numbers import Real
from typing import Protocol, runtime_checkable

import numpy as np

from vdc.errors import ConfigError, SimulationError, did_you_mean

__all__ = ["Controller", "apply_command", "check_first_command", "named_controllers",
           "published_names"]


@runtime_checkable
class Controller(Protocol):
    """A sampled controller: ``dt`` [s], the plant inputs it drives, ``reset()`` and ``step``.

    Optional: ``published_names``, the signals ``step`` also returns for the log and for the
    controllers after it, and ``signal_units`` (name → unit) for those the signal table does
    not know.
    """

    dt: float
    output_names: tuple[str, ...]

    def reset(self) -> None:
        """Everything to rest before a run: no memory of an earlier one."""

    def step(self, t: float, y: Mapping[str, float], r: Mapping[str, float]) -> Mapping:
        """One sample: the commands for the plant inputs in ``output_names`` (and the published
        signals).

        Parameters
        ----------
        t : float
            Time of the sample [s].
        y : mapping of str to float
            The plant's outputs (or a sensor's or estimator's readings) by name, with what
            the controllers before this one published.
        r : mapping of str to float
            The references by name: the manoeuvre's schedules at ``t`` (the driver's
            demands).
        """


def named_controllers(controllers) -> dict[str, Controller]:
    """The controllers by name: a mapping as given, a sequence named ``<Type>_<index>``, a single
    one by its type; TypeError for anything that is no Controller.

    Parameters
    ----------
    controllers : Controller, sequence or mapping, optional
        The controllers as given to :func:`vdc.simulate`.
    """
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


def published_names(controller) -> tuple[str, ...]:
    """The signals a controller publishes (none unless it names them).

    Parameters
    ----------
    controller : Controller
        The controller.
    """
    return tuple(getattr(controller, "published_names", ()) or ())


def check_first_command(controller, command, name: str) -> None:
    """A controller's first command sets every output it declares (later ones may hold some):
    an output never set would stay at 0 without a word.

    Parameters
    ----------
    controller : Controller
        The controller.
    command : mapping
        Its first command.
    name : str
        Its name, for the message.
    """
    if isinstance(command, Mapping):
        unset = [signal for signal in controller.output_names if signal not in command]
        if unset:
            raise ConfigError(f"controller {name!r} returned no value for {unset} at its first "
        f"sample; step() must command each of its output_names "
        f"{tuple(controller.output_names)} then (later samples may leave "
        f"one out to hold it)")


def apply_command(held, index, controller, command, name, t,
                   published: dict[str, float]) -> None:
    """Check one controller's command and write it into the held inputs and the published signals.

    Parameters
    ----------
    held : numpy.ndarray
        The plant inputs held between samples.
    index : mapping of str to int
        Plant input → its position in ``held``.
    controller : Controller
        The controller.
    command : mapping
        What its ``step`` returned.
    name : str
        Its name, for the messages.
    t : float
        The sample's time [s].
    published : dict of str to float
        The published signals, updated.
    """
    if type(command) is not dict and not isinstance(command, Mapping):
        raise ConfigError(f"controller {name!r} returned a {type(command).__name__} at "
        f"t = {t:.4f} s; step() must return a mapping of its output names "
        f"{tuple(controller.output_names)} to numbers")
    own = published_names(controller)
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
