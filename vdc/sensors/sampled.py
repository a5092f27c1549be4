"""What every sensor shares: a sample time, a latency and a seeded random stream.

A sensor is a block of the sampled loop (:func:`vdc.simulate`) that drives no plant input: at
each of its samples it reads the plant's true outputs by name (``reads``) and publishes its
readings (``published_names``: ``<signal>_measured``) for the estimators and controllers
listed after it. Its latency is a whole number of samples: a reading published at t was taken
at t − latency. Its random stream (noise, a bias drawn once, tooth-pitch errors) comes from
``seed``, so a run is reproduced exactly; ``reset()`` starts the stream again.

A sample is one body written on numbers or CasADi symbols (:mod:`vdc.backend`): the numeric
``step`` runs it on numbers, and :meth:`SampledSensor.symbolic_law` on symbols, so a loop
closed on sensors fuses (:mod:`vdc.simulation.fused_loop`). What the sensor remembers (its
last samples, the latency line) is the law's memory; the noise of each sample is drawn from
the seeded stream, in the numeric loop at the sample and in the fused loop in advance, the
same numbers in the same order (:class:`~vdc.symbolic_law.Draws`).
"""

from __future__ import annotations

import copy
import functools
import math
from collections.abc import Mapping, Sequence

import numpy as np

from vdc import backend as bk
from vdc.errors import ParameterError
from vdc.signals import read_signals, signal_unit
from vdc.symbolic_law import Draws, SymbolicLaw, build_reading_law
from vdc.validation import nonnegative_argument, positive_argument

__all__ = ["SampledSensor", "noise_per_sample"]

LATENCY_TOLERANCE = 1e-9
"""Relative mismatch allowed between a latency and a whole number of samples."""
NO_NOISE = np.zeros(0)
"""The noise of a sample that draws none."""


def noise_per_sample(density: float, dt: float) -> float:
    """Standard deviation of white noise of density ``density`` [unit/√Hz] sampled every
    ``dt`` [s] with the Nyquist bandwidth 1 / (2 dt): σ = density √(1 / (2 dt)).

    Parameters
    ----------
    density : float
        Noise density [unit/√Hz].
    dt : float
        Sample time [s].
    """
    return density * math.sqrt(1.0 / (2.0 * dt))


class SampledSensor:
    """Base of the sensors: latency line, seeded stream, names and units, the symbolic law.

    Subclasses set ``reads`` and ``published_names``, write :meth:`sample` (one sample's
    readings, before the latency, on numbers or symbols) and :meth:`memory_after_start`, set
    :attr:`draws_per_sample` where a sample draws noise, and call :meth:`_check_timing` from
    their ``__post_init__``.

    The memory of a sample: [sampled (0 before the first sample), the subclass's memory, the
    latency line: the last ``latency / dt`` readings, oldest first].
    """

    output_names: tuple[str, ...] = ()
    """A sensor drives no plant input."""
    draws_per_sample: int = 0
    """Standard normal numbers a sample draws (its noise)."""

    def _check_timing(self) -> None:
        """The sample time, the latency (a whole number of samples) and the seed (a whole
        number >= 0, as numpy's generators take it)."""
        seed = self.seed
        if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
            raise ParameterError(f"seed of {type(self).__name__} must be a whole number >= 0; "
                                 f"got {seed!r}")
        positive_argument("dt", self.dt, "s")
        nonnegative_argument("latency", self.latency, "s")
        samples = round(self.latency / self.dt)
        if abs(samples * self.dt - self.latency) > LATENCY_TOLERANCE * max(self.latency,
                                                                            self.dt):
            raise ParameterError(
                f"latency = {self.latency!r} s of {type(self).__name__} is not a whole number of "
                f"samples of dt = {self.dt!r} s (e.g. {samples * self.dt:g} s)")
        self._delay = samples

    @property
    def signal_units(self) -> dict[str, str]:
        """The unit of each reading: its true signal's."""
        return {name: signal_unit(name) for name in self.published_names}

    def reset(self) -> None:
        """Start the random stream and the latency line again."""
        self.rng = np.random.default_rng(self.seed)
        self.start()
        self._stream = copy.deepcopy(self.rng.bit_generator.state)
        """The stream's state where the samples start drawing (their noise)."""
        self._memory = self._memory_at_reset()

    def start(self) -> None:
        """What a subclass draws at the start of a run (a bias, tooth pitches)."""

    def memory_after_start(self) -> list[float]:
        """The subclass's part of the memory before the first sample."""
        return []

    def _memory_at_reset(self) -> list[float]:
        return [0.0, *self.memory_after_start(),
                *[0.0] * (self._delay * len(self.published_names))]

    def step(self, t: float, y: Mapping[str, float], r: Mapping[str, float]) -> dict:
        """The reading taken ``latency`` ago (the first one until the line is full)."""
        signals = read_signals(self.reads, y, r)
        noise = (self.rng.standard_normal(self.draws_per_sample) if self.draws_per_sample
                 else NO_NOISE)
        self._memory, values = self._sample_delayed(self._memory, signals, noise)
        return {name: float(value) for name, value in values.items()}

    def _sample_delayed(self, memory, signals, noise=NO_NOISE) -> tuple[list, dict]:
        """One sample through the latency line, on numbers or symbols: (the next memory, the
        readings published by name)."""
        own, count = len(self.memory_after_start()), len(self.published_names)
        sampled = memory[0]
        line = [memory[1 + own + i] for i in range(self._delay * count)]
        own_next, readings = self.sample(sampled, [memory[1 + i] for i in range(own)],
                                         signals, noise)
        if self._delay:
            line = [bk.where(sampled, line[i], readings[i % count]) for i in range(len(line))]
            published, line = line[:count], [*line[count:], *readings]
        else:
            published = readings
        return ([1.0, *own_next, *line],
                dict(zip(self.published_names, published, strict=True)))

    def sample(self, sampled, memory: Sequence, signals: Mapping, noise) -> tuple[list, list]:
        """One sample on numbers or symbols: (the subclass's next memory, the readings in
        ``published_names`` order).

        Parameters
        ----------
        sampled : float or casadi.SX
            0 at the run's first sample, else 1.
        memory : sequence
            The subclass's memory.
        signals : mapping of str
            The true signals read (``reads``).
        noise : numpy.ndarray or casadi.SX
            ``draws_per_sample`` standard normal numbers.
        """
        raise NotImplementedError

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw:
        """The sample as a :class:`~vdc.symbolic_law.SymbolicLaw`: the body of
        :meth:`step` on symbols, its noise drawn in advance.

        Parameters
        ----------
        measured : tuple of str
            The plant's output names: the reads among them come from ``y``, the others
            (a driver's steer) from ``r``.
        """
        draws = (Draws(self.draws_per_sample, functools.partial(
            _standard_normals, copy.deepcopy(self._stream), self.draws_per_sample))
            if self.draws_per_sample else None)
        return build_reading_law(self, measured, np.array(self._memory_at_reset(), dtype=float),
                                 self._sample_delayed, draws)


def _standard_normals(stream: dict, count: int, samples: int) -> np.ndarray:
    """``samples`` × ``count`` standard normal numbers drawn from a generator in the state
    ``stream`` (a bit generator's state): the noise of a run's first samples, in the order a
    sensor's ``step`` draws it (after its ``reset``, whose stream is the same for the same
    seed)."""
    generator = np.random.default_rng()
    generator.bit_generator.state = copy.deepcopy(stream)
    return generator.standard_normal((samples, count))
