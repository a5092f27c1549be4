"""Gain scheduling over forward speed: LQR designs on a speed grid, interpolated at run time.

The lateral dynamics change with v_x (the bicycle model divides by it), so one gain does not
fit a whole manoeuvre. :func:`scheduled_lqr` designs K(v_i) on a grid of speeds and
:meth:`GainSchedule.gain` interpolates each entry linearly, holding the end values outside the
grid.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass

import control
import numpy as np

from controllers.optimal.lqr import LQRDesign, lqr
from vdc import backend as bk
from vdc.errors import ConfigError, ParameterError

__all__ = ["GainSchedule", "scheduled_lqr"]


@dataclass(frozen=True)
class GainSchedule:
    """LQR gains tabulated over a scheduling variable (forward speed v_x [m/s]).

    Attributes
    ----------
    speeds : numpy.ndarray
        Strictly increasing grid [m/s].
    designs : tuple of LQRDesign
        One design per grid point, all with the same state and input names.
    """

    speeds: np.ndarray
    designs: tuple[LQRDesign, ...]

    def __post_init__(self) -> None:
        speeds = np.asarray(self.speeds, dtype=float)
        if speeds.ndim != 1 or len(speeds) != len(self.designs) or len(speeds) < 1:
            raise ParameterError(f"speeds must be 1-D with one entry per design; got "
                                 f"{speeds.shape} speeds for {len(self.designs)} designs")
        if not np.all(np.isfinite(speeds)) or np.any(np.diff(speeds) <= 0):
            raise ParameterError(f"speeds must be finite and strictly increasing; got {speeds}")
        first = self.designs[0]
        for design in self.designs[1:]:
            if (design.state_names, design.input_names) != (first.state_names, first.input_names):
                raise ConfigError("every design of a schedule must have the same state and "
                                  "input names")
        object.__setattr__(self, "speeds", speeds)
        object.__setattr__(self, "_table", np.stack([d.gain for d in self.designs]))

    @property
    def state_names(self) -> tuple[str, ...]:
        return self.designs[0].state_names

    @property
    def input_names(self) -> tuple[str, ...]:
        return self.designs[0].input_names

    def gain(self, speed: float) -> np.ndarray:
        """K(v_x) by linear interpolation in the table, held constant beyond its ends.

        Parameters
        ----------
        speed : float
            v_x [m/s].
        """
        if len(self.speeds) == 1:
            return self._table[0]
        weight = np.interp(speed, self.speeds, np.arange(len(self.speeds)))
        low = min(int(weight), len(self.speeds) - 2)
        fraction = weight - low
        return (1 - fraction) * self._table[low] + fraction * self._table[low + 1]


    def gain_entries(self, speed) -> list[list]:
        """K(v_x) entry by entry, on numbers or CasADi symbols: the same interpolation as
        :meth:`gain`, written as K_0 + Σ_i (K_i+1 − K_i) clip((v − v_i) / (v_i+1 − v_i), 0, 1).

        Parameters
        ----------
        speed : float or casadi.SX
            v_x [m/s].
        """
        table = self._table
        entries = [[float(value) for value in row] for row in table[0]]
        for i in range(len(self.speeds) - 1):
            low, high = self.speeds[i], self.speeds[i + 1]
            weight = bk.clip((speed - low) / (high - low), 0.0, 1.0)
            difference = table[i + 1] - table[i]
            entries = [[entry + float(change) * weight for entry, change in zip(
                row, changes, strict=True)] for row, changes in zip(entries, difference,
                                                                    strict=True)]
        return entries


def scheduled_lqr(
    model_at: Callable[[float], control.StateSpace], speeds: Sequence[float],
    state_weights=None, input_weights=None, *, inputs: Sequence[str] | None = None,
) -> GainSchedule:
    """LQR designs of ``model_at(v)`` for each grid speed ``v`` [m/s], as a GainSchedule.

    Parameters
    ----------
    model_at : callable
        Speed [m/s] → the model to design on.
    speeds : sequence of float
        The grid [m/s].
    state_weights, input_weights : optional
        As :func:`controllers.optimal.lqr.lqr`.
    inputs : sequence of str, optional
        The inputs designed for.
    """
    grid = np.asarray(speeds, dtype=float)
    if grid.ndim != 1 or len(grid) == 0:
        raise ParameterError(f"speeds must be a non-empty 1-D sequence; got {speeds!r}")
    designs = tuple(lqr(model_at(float(v)), state_weights, input_weights, inputs=inputs)
                    for v in grid)
    return GainSchedule(grid, designs)
