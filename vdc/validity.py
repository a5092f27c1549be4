"""Validity limits: the range of a signal inside which a plant's model holds.

A plant declares its limits (:meth:`vdc.plants.base.Plant.validity_limits`); :func:`vdc.simulate`
checks every logged output against them and stops with :class:`~vdc.errors.ValidityError` at
the first sample outside, naming the plant, the signal, its value, the time and why the model
ends there. What a model can follow physically it follows instead (a wheel that lifts off has
zero load and spins free); a limit is for what it cannot (a rollover in a planar model).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from vdc.errors import ConfigError, ValidityError, did_you_mean

__all__ = ["ValidityCheck", "ValidityLimit"]


@dataclass(frozen=True)
class ValidityLimit:
    """The model holds while ``lower < signal < upper`` (an open interval).

    Parameters
    ----------
    signal : str
        A plant output.
    lower, upper : float
        Bounds in the signal's unit (±inf for none).
    reason : str
        Why the model ends there, for the message.
    """

    signal: str
    lower: float = -math.inf
    upper: float = math.inf
    reason: str = ""

    def describe(self) -> str:
        if self.lower == -self.upper:
            return f"|{self.signal}| < {self.upper:g}"
        if self.lower == -math.inf:
            return f"{self.signal} < {self.upper:g}"
        if self.upper == math.inf:
            return f"{self.signal} > {self.lower:g}"
        return f"{self.lower:g} < {self.signal} < {self.upper:g}"


class ValidityCheck:
    """The plant's limits, checked on a block of logged outputs in one vectorised test.

    Parameters
    ----------
    plant : Plant
        For its name, its output names and its :meth:`~vdc.plants.base.Plant.validity_limits`.
    """

    def __init__(self, plant) -> None:
        self.plant_name = type(plant).__name__
        self.limits = tuple(plant.validity_limits())
        for limit in self.limits:
            if limit.signal not in plant.output_names:
                raise ConfigError(f"{self.plant_name} declares a validity limit on "
                                  f"{limit.signal!r}, which is no output."
                                  f"{did_you_mean(limit.signal, plant.output_names)}")
        self._rows = [plant.output_names.index(limit.signal) for limit in self.limits]
        self._lower = np.array([[limit.lower] for limit in self.limits])
        self._upper = np.array([[limit.upper] for limit in self.limits])

    def __call__(self, time: np.ndarray, outputs: np.ndarray) -> None:
        """Raise :class:`ValidityError` at the first column of ``outputs`` outside a limit.

        Parameters
        ----------
        time : (k,) array
            Time of each column [s].
        outputs : (n_y, k) array
            The outputs, one column per time.
        """
        if not self.limits:
            return
        values = outputs[self._rows]
        inside = (values > self._lower) & (values < self._upper)
        if inside.all():
            return
        outside = ~inside
        column = int(np.argmax(outside.any(axis=0)))
        which = int(np.argmax(outside[:, column]))
        limit, value = self.limits[which], float(values[which, column])
        raise ValidityError(
            f"{self.plant_name} left the range of its model at t = {time[column]:.4f} s: "
            f"{limit.signal} = {value:.4g}, where the model needs {limit.describe()}: "
            f"{limit.reason}",
            plant=self.plant_name, signal=limit.signal, value=value, time=float(time[column]))
