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

A law may read random numbers (a sensor's noise): ``count`` standard normal numbers per sample
(:class:`Draws`), the last entries of its ``r`` input. They are drawn in advance from the same
seeded stream the numeric ``step`` draws from, sample by sample, so the fused and the numeric
loop read the same numbers.

A law's numbers (thresholds, gains, limits) are lifted out of its expression
(:attr:`SymbolicLaw.lifted`): the fused loop's generated function takes them as an input, so a
tune of an ABS's thresholds or a sweep of an LQR's weights runs one function, built and
compiled once, with each run's numbers.
"""

from __future__ import annotations

import functools
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np

from vdc.errors import ConfigError, did_you_mean

__all__ = ["Draws", "LiftedLaw", "SampledController", "SymbolicLaw", "build_law",
           "build_reading_law", "lift_numbers"]

LawBody = Callable[[ca.SX, Mapping[str, ca.SX], Mapping[str, ca.SX]],
                   tuple[Sequence, Mapping[str, ca.SX]]]
"""(memory, y by name, r by name) → (the next memory's entries, commands and published values
by name)."""


@dataclass(frozen=True)
class Draws:
    """The random numbers a law reads at each sample: the last ``count`` entries of its ``r``.

    Attributes
    ----------
    count : int
        Numbers per sample.
    table : callable
        ``table(samples)`` → array (samples, count): the numbers of the run's first
        ``samples`` samples, in the order the numeric ``step`` draws them (called after the
        controller's ``reset``).
    """

    count: int
    table: Callable[[int], np.ndarray]


@dataclass(frozen=True)
class LiftedLaw:
    """A law with its numbers as an input: (memory, y, r, numbers) → as the law.

    Attributes
    ----------
    function : casadi.Function
        The law with a fourth input, ``numbers``.
    numbers : numpy.ndarray
        The law's numbers, in that input's order.
    serialized : str
        The function serialised: equal for laws that differ only in their numbers.
    """

    function: ca.Function
    numbers: np.ndarray
    serialized: str


def lift_numbers(function: ca.Function) -> tuple[ca.Function, np.ndarray]:
    """An SX function rebuilt with every constant of its algorithm as an entry of one more
    input, and those constants: (inputs..., numbers) → the same outputs, operation for
    operation, so the two agree bit for bit.

    The algorithm is read instruction by instruction (``Function.instruction_id`` and its
    inputs and outputs) and each operation applied again to the rebuilt operands, a constant
    becoming the next entry of ``numbers``. A function with an operation of more than two
    operands (a call) is refused with a ``ValueError``.

    Parameters
    ----------
    function : casadi.Function
        An SX function with dense inputs and outputs.
    """
    inputs = [ca.SX.sym(function.name_in(i), function.sparsity_in(i))
              for i in range(function.n_in())]
    count = sum(function.instruction_id(k) == ca.OP_CONST
                for k in range(function.n_instructions()))
    numbers_symbol = ca.SX.sym("numbers", count)
    outputs = [[ca.SX(0)] * function.nnz_out(i) for i in range(function.n_out())]
    work: dict[int, ca.SX] = {}
    numbers = []
    for k in range(function.n_instructions()):
        operation = function.instruction_id(k)
        operands, results = function.instruction_input(k), function.instruction_output(k)
        if operation == ca.OP_CONST:
            work[results[0]] = numbers_symbol[len(numbers)]
            numbers.append(function.instruction_constant(k))
        elif operation == ca.OP_INPUT:
            work[results[0]] = inputs[operands[0]].nz[operands[1]]
        elif operation == ca.OP_OUTPUT:
            outputs[results[0]][results[1]] = work[operands[0]]
        elif len(operands) == 1:
            work[results[0]] = ca.SX.unary(operation, work[operands[0]])
        elif len(operands) == 2:
            work[results[0]] = ca.SX.binary(operation, work[operands[0]], work[operands[1]])
        else:
            raise ValueError(f"{function.name()}: operation {operation} has {len(operands)} "
                             "operands; only unary and binary operations are lifted")
    rebuilt = [ca.SX(function.sparsity_out(i), ca.vertcat(*entries, ca.SX(0, 1)))
               for i, entries in enumerate(outputs)]
    lifted = ca.Function(function.name(), [*inputs, numbers_symbol], rebuilt,
                         [*function.name_in(), "numbers"], function.name_out())
    return lifted, np.array(numbers, dtype=float)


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
    draws : Draws or None
        The random numbers it reads per sample (after ``given`` in ``r``), or None.
    """

    memory: np.ndarray
    measured: tuple[str, ...]
    given: Mapping[str, float | None]
    function: ca.Function
    draws: Draws | None = None

    @functools.cached_property
    def lifted(self) -> LiftedLaw:
        """The law with its numbers as an input (:func:`lift_numbers`): what a fused loop
        runs, so that laws that differ only in their numbers share its generated function.
        A law that cannot be lifted, or whose lifted form does not reproduce it bit for bit
        at a test point, keeps its numbers (an empty ``numbers`` input)."""
        try:
            function, numbers = lift_numbers(self.function)
            if not _reproduces(self.function, function, numbers):
                raise ValueError("the lifted law differs from the law")
        except (ValueError, RuntimeError, NotImplementedError):
            symbols = [ca.SX.sym(self.function.name_in(i), self.function.sparsity_in(i))
                       for i in range(self.function.n_in())]
            function = ca.Function(self.function.name(), [*symbols, ca.SX.sym("numbers", 0)],
                                   self.function(*symbols),
                                   [*self.function.name_in(), "numbers"],
                                   self.function.name_out())
            numbers = np.zeros(0)
        return LiftedLaw(function, numbers, function.serialize())


def _reproduces(function: ca.Function, lifted: ca.Function, numbers: np.ndarray) -> bool:
    """Whether ``lifted`` with ``numbers`` gives what ``function`` gives, bit for bit, at a
    point of inputs between 0.1 and 1.1."""
    point = [np.linspace(0.1, 1.1, function.nnz_in(i) + 2)[1:-1]
             for i in range(function.n_in())]
    expected = function(*point)
    found = lifted(*point, numbers)
    expected = expected if isinstance(expected, tuple) else (expected,)
    found = found if isinstance(found, tuple) else (found,)
    return all(np.array_equal(np.array(a), np.array(b), equal_nan=True)
               for a, b in zip(expected, found, strict=True))


def build_law(controller, measured: Sequence[str], reads: Sequence[str],
              given: Mapping[str, float | None], memory: np.ndarray | Sequence[float],
              body: LawBody, draws: Draws | None = None) -> SymbolicLaw:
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
        (the controller's numeric ``step`` may call it). With ``draws``, the body takes a fourth
        argument: the sample's random numbers (an SX vector of ``draws.count``).
    draws : Draws or None
        The random numbers the body reads per sample.
    """
    missing = [name for name in reads if name not in measured]
    if missing:
        raise ConfigError(f"{type(controller).__name__} measures {missing[0]!r}, which the plant "
                          f"does not output.{did_you_mean(missing[0], tuple(measured))}")
    memory = np.asarray(memory, dtype=float).ravel()
    m = ca.SX.sym("memory", memory.size)
    y = ca.SX.sym("y", len(reads))
    drawn = 0 if draws is None else draws.count
    r = ca.SX.sym("r", len(given) + drawn)
    y_named = {name: y[i] for i, name in enumerate(reads)}
    r_named = {name: r[i] for i, name in enumerate(given)}
    if draws is None:
        next_memory, values = body(m, y_named, r_named)
    else:
        next_memory, values = body(m, y_named, r_named, r[len(given):])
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
    return SymbolicLaw(memory, tuple(reads), dict(given), function, draws)


def build_reading_law(block, measured: Sequence[str], memory: np.ndarray | Sequence[float],
                      sample: Callable, draws: Draws | None = None) -> SymbolicLaw:
    """The :class:`SymbolicLaw` of a block that reads its signals by name wherever they are
    (a sensor, an estimator): each of ``block.reads`` the plant outputs comes from ``y``, every
    other (a sensor's reading, an estimate, the driver's steer) from ``r``, with no default.

    Parameters
    ----------
    block
        Gives ``reads``, ``output_names`` and ``published_names``.
    measured : sequence of str
        The plant's output names.
    memory : array_like
        The memory after reset [mixed units].
    sample : callable
        (memory, signals by name[, the sample's random numbers]) → (the next memory's
        entries, the published values by name): the body the block's numeric ``step`` runs.
    draws : Draws or None
        The random numbers a sample reads.
    """
    from_plant = [name for name in block.reads if name in measured]
    given = dict.fromkeys((name for name in block.reads if name not in measured), None)

    def body(m, y, r, *noise):
        return sample(m, {**y, **r}, *noise)

    return build_law(block, measured, from_plant, given, memory, body, draws)


class SampledController:
    """What a controller whose sample is written once, on numbers or CasADi symbols, shares:
    its numeric ``step``, its ``reset`` and its :meth:`symbolic_law`.

    A subclass gives ``reads`` (the plant outputs it measures), ``demands`` (what it reads of
    the driver from ``r``, 0 where nothing gives it), ``memory_start`` (its memory after a
    reset) and ``sample(memory, y, r) -> (next memory's entries, values by name)``, written with
    :mod:`vdc.backend`; ``values`` holds every command (``output_names``) and every published
    signal. The fused loop runs ``sample`` on symbols, ``step`` on numbers: the same body.
    """

    def reset(self) -> None:
        """The memory back to ``memory_start``."""
        self._memory = [float(value) for value in np.asarray(self.memory_start).ravel()]

    def step(self, t, y, r) -> dict[str, float]:
        """One sample on numbers: ``sample`` on the measurements and the driver's demands.

        Parameters
        ----------
        t : float
            Time [s] (the sample does not read it).
        y : mapping
            The plant's outputs (``reads`` of them).
        r : mapping
            The driver's demands (``demands`` of them; 0 where absent).
        """
        measured = {name: float(y[name]) for name in self.reads}
        given = {name: float(r.get(name, 0.0)) for name in self.demands}
        memory, values = self.sample(self._memory, measured, given)
        self._memory = [float(value) for value in memory]
        return {name: float(value) for name, value in values.items()}

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw:
        """The sample as a :class:`SymbolicLaw` (memory ``memory_start``; the driver's
        demands from ``r``, 0 where nothing gives them).

        Parameters
        ----------
        measured : tuple of str
            The signals the plant measures.
        """
        return build_law(self, measured, self.reads, dict.fromkeys(self.demands, 0.0),
                         self.memory_start, self.sample)
