"""What every sensor shares: a sample time, a latency and a seeded random stream.

A sensor is a block of the sampled loop (:func:`vdc.simulate`) that drives no plant input: at
each of its samples it reads the plant's true outputs by name (``reads``) and publishes its
readings (``published_names``: ``<signal>_measured``) for the estimators and controllers
listed after it. Its latency is a whole number of samples: a reading published at t was taken
at t − latency. Its random stream (noise, a bias drawn once, tooth-pitch errors) comes from
``seed``, so a run is reproduced exactly; ``reset()`` starts the stream again.
"""

from __future__ import annotations

import math
from collections import deque
from collections.abc import Mapping

import numpy as np

from vdc.errors import ParameterError
from vdc.signals import read_signals, signal_unit
from vdc.validation import nonnegative_argument, positive_argument

__all__ = ["SampledSensor", "noise_per_sample"]

LATENCY_TOLERANCE = 1e-9
"""Relative mismatch allowed between a latency and a whole number of samples."""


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
    """Base of the sensors: latency line, seeded stream, names and units.

    Subclasses set ``reads`` and ``published_names`` and write :meth:`measure` (the reading
    of one sample, before the latency); they call :meth:`_check_timing` from their
    ``__post_init__``.
    """

    output_names: tuple[str, ...] = ()
    """A sensor drives no plant input."""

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
        self._line: deque = deque(maxlen=self._delay + 1)
        self.start()

    def start(self) -> None:
        """What a subclass draws or clears at the start of a run (a bias, tooth pitches)."""

    def step(self, t: float, y: Mapping[str, float], r: Mapping[str, float]) -> dict:
        """The reading taken ``latency`` ago (the first one until the line is full)."""
        reading = self.measure(t, read_signals(self.reads, y, r))
        if not self._line:
            self._line.extend([reading] * self._delay)
        self._line.append(reading)
        return self._line[0]

    def measure(self, t: float, signals: Mapping[str, float]) -> dict[str, float]:
        """The readings of this sample from the true ``signals``.

        Parameters
        ----------
        t : float
            The sample's time [s].
        signals : mapping of str to float
            The true signals by name.
        """
        raise NotImplementedError
