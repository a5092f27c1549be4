"""Wheel loads from the measured accelerations and the static loads.

Quasi-static load transfer (:func:`vdc.plants.wheel.wheel_loads`: ΔF_x = m a_x h / L between the
axles, ΔF_y per axle from the roll stiffness shares and the roll-centre heights) from the
accelerometer's a_x, a_y, each low-pass filtered with τ, the body's pitch and roll lag (the
lag the planar plant gives its load transfer). The estimate is only as good as the
accelerometer: its bias and lever arm pass straight into the loads.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from vdc import backend as bk
from vdc.conventions import WHEELS, corner_signal_names
from vdc.params import VehicleParams
from vdc.plants.planar import LOAD_TRANSFER_TIME_CONSTANT
from vdc.plants.wheel import wheel_loads
from vdc.signals import read_signals
from vdc.symbolic_law import SymbolicLaw, build_reading_law
from vdc.validation import instance_argument, positive_argument

__all__ = ["WheelLoadEstimator"]


@dataclass
class WheelLoadEstimator:
    """Publishes ``normal_load_estimate_<w>`` [N] (Controller protocol: drives no input).

    Parameters
    ----------
    vehicle : VehicleParams
        Mass, centre-of-gravity height, tracks, roll stiffness shares and roll centres.
    time_constant : float
        τ [s] of the accelerations' low-pass filter.
    longitudinal_signal, lateral_signal : str
        The accelerometer readings [m/s²].
    dt : float
        Sample time [s].
    output_names : tuple of str
        The plant inputs it drives (none).
    published_names : tuple of str
        The signals it publishes.

    """

    vehicle: VehicleParams = field(default_factory=VehicleParams)
    time_constant: float = LOAD_TRANSFER_TIME_CONSTANT
    longitudinal_signal: str = "longitudinal_acceleration_measured"
    lateral_signal: str = "lateral_acceleration_measured"
    dt: float = 0.01
    output_names: tuple[str, ...] = ()
    published_names: tuple[str, ...] = corner_signal_names("normal_load_estimate")

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        positive_argument("time_constant", self.time_constant, "s")
        positive_argument("dt", self.dt, "s")
        self.reads = (self.longitudinal_signal, self.lateral_signal)
        self._smoothing = 1.0 - math.exp(-self.dt / self.time_constant)
        self.reset()

    def reset(self) -> None:
        """No acceleration filtered yet (the first sample starts the filter)."""
        self._memory = [0.0, 0.0, 0.0]

    @property
    def accelerations(self) -> list[float] | None:
        """The filtered a_x, a_y [m/s²] (None before the first sample)."""
        return self._memory[1:] if self._memory[0] else None

    def step(self, t, y, r) -> dict[str, float]:
        """One sample: :meth:`_sample` on numbers (the body the fused loop runs on symbols)."""
        self._memory, values = self._sample(self._memory, read_signals(self.reads, y, r))
        return {name: float(value) for name, value in values.items()}

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw:
        """The sample as a :class:`~vdc.symbolic_law.SymbolicLaw`: the same body as
        :meth:`step`, on symbols (the readings come from ``r``: the IMU publishes them).

        Parameters
        ----------
        measured : tuple of str
            The plant's output names.
        """
        return build_reading_law(self, measured, np.zeros(3), self._sample)

    def _sample(self, memory, signals):
        """One sample on numbers or symbols: (the next memory [sampled, filtered a_x, a_y
        [m/s²]], the loads by published name); the first sample starts the filter at the
        readings."""
        sampled, filtered = memory[0], []
        for i, name in enumerate(self.reads):
            last = bk.where(sampled, memory[1 + i], signals[name])
            filtered.append(last + self._smoothing * (signals[name] - last))
        loads = wheel_loads(self.vehicle, *filtered)
        return [1.0, *filtered], {name: getattr(loads, wheel)
                                  for name, wheel in zip(self.published_names, WHEELS,
                                                         strict=True)}
