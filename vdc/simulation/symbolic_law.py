"""A controller's sample written once symbolically, so the closed loop can run without Python.

A controller whose step is a fixed expression of what it measures, what it is given and what it
remembers (state feedback, slip PI, sliding mode, threshold ABS) offers a
:class:`SymbolicLaw` through ``symbolic_law(measured)``, ``measured`` being the plant's output
names. One sample of the law is the CasADi function

    (m_k, y_k, r_k) → (m_k+1, u_k, p_k),

m the controller's memory (integrals, phases, last measurements), y the plant outputs it reads,
r the signals it is given (the driver's demands, the manoeuvre's references, what controllers
before it publish), u its commands (``output_names`` order) and p what it publishes
(``published_names`` order). :func:`vdc.simulate` then generates one function for plant and
controllers over a whole segment of the run (:mod:`vdc.simulation.fused_loop`). The numeric ``step``
remains the controller's reference implementation; the two agree to rounding (tests).

Branches are written with ``casadi.if_else`` and ``fmin``/``fmax``: both sides of a branch are
evaluated, so a branch must stay finite where it is not taken.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np

from vdc.errors import ConfigError, did_you_mean

__all__ = ["SymbolicLaw", "build_law"]

LawBody = Callable[[ca.SX, Mapping[str, ca.SX], Mapping[str, ca.SX]],
                   tuple[Sequence, Mapping[str, ca.SX]]]
"""(memory, y by name, r by name) → (the next memory's entries, commands and published values
by name)."""


@dataclass(frozen=True)
class SymbolicLaw:
    """One controller sample as a CasADi function (see the module text).

    Attributes
    ----------
    memory : ndarray
        The memory after ``reset()`` (may be empty).
    measured : tuple of str
        The plant outputs the law reads, in the order of the function's ``y`` input.
    given : mapping str → float or None
        The signals read from ``r``, in the order of its ``r`` input, each with the value used
        when nothing provides it (``None``: something must).
    function : casadi.Function
        (memory, y, r) → (next memory, commands, published).
    """

    memory: np.ndarray
    measured: tuple[str, ...]
    given: Mapping[str, float | None]
    function: ca.Function

    @functools.cached_property
    def serialized(self) -> str:
        """The function serialised: what a fused loop's cache key holds of it."""
        return self.function.serialize()


def build_law(controller, measured: Sequence[str], reads: Sequence[str],
              given: Mapping[str, float | None], memory: np.ndarray | Sequence[float],
              body: LawBody) -> SymbolicLaw:
    """The :class:`SymbolicLaw` of ``controller`` from a ``body`` written on named symbols.

    Parameters
    ----------
    controller
        Gives ``output_names`` and (optionally) ``published_names``: the body must return a
        value for each, and nothing else.
    measured : sequence of str
        The plant's output names (what ``symbolic_law`` receives).
    reads : sequence of str
        The plant outputs the body reads from ``y``; each must be one of ``measured``.
    given : mapping
        Names the body reads from ``r`` → the value when nothing provides them (or ``None``).
    memory : array_like
        The memory after reset [mixed units].
    body : callable
        (memory SX, y dict, r dict) → (the next memory's entries, dict of commands and
        published values). Written with :mod:`vdc.backend`, the same body also runs on numbers
        (the controller's numeric ``step`` may call it).
    """
    missing = [name for name in reads if name not in measured]
    if missing:
        raise ConfigError(f"{type(controller).__name__} measures {missing[0]!r}, which the plant "
                          f"does not output.{did_you_mean(missing[0], tuple(measured))}")
    memory = np.asarray(memory, dtype=float).ravel()
    m = ca.SX.sym("memory", memory.size)
    y = ca.SX.sym("y", len(reads))
    r = ca.SX.sym("r", len(given))
    y_named = {name: y[i] for i, name in enumerate(reads)}
    r_named = {name: r[i] for i, name in enumerate(given)}
    next_memory, values = body(m, y_named, r_named)
    commands = tuple(controller.output_names)
    published = tuple(getattr(controller, "published_names", ()) or ())
    expected = {*commands, *published}
    if set(values) != expected:
        extra, absent = sorted(set(values) - expected), sorted(expected - set(values))
        raise ConfigError(f"the symbolic law of {type(controller).__name__} returns {extra} "
                          f"and lacks {absent}; it must give each of {sorted(expected)}")
    function = ca.Function(
        f"{type(controller).__name__}_law", [m, y, r],
        [ca.densify(ca.vertcat(*next_memory, ca.SX(0, 1))),
         ca.densify(ca.vertcat(*(values[n] for n in commands), ca.SX(0, 1))),
         ca.densify(ca.vertcat(*(values[n] for n in published), ca.SX(0, 1)))],
        ["memory", "y", "r"], ["memory_next", "commands", "published"])
    return SymbolicLaw(memory, tuple(reads), dict(given), function)
