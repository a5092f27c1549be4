"""Online road-friction estimate from the slip–force relation, and the slip target it implies.

Per wheel the braking force follows from the wheel equation, R F̂ = T_b + I ω̇ (the brake
torque commanded and the measured wheel acceleration). The tyre model, evaluated at the
measured slip λ and load F_z, gives F(λ; μ), increasing in μ; the estimate μ̂ solves
F(λ; μ̂) = F̂ by bisection. In the linear range of the tyre the force hardly depends on μ, so
μ̂ is updated only while λ exceeds ``excitation`` × the peak slip of the current estimate, and
then low-pass filtered with ``time_constant``.

References
----------
Gustafsson, "Slip-based tire-road friction estimation", Automatica 33(6), 1997;
Savaresi & Tanelli 2010, ch. 6.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vdc.tires.peak_slip import peak_slip
from vdc.validation import positive_argument

__all__ = ["FrictionEstimator", "PeakSlipTable"]

FRICTION_RANGE = (0.05, 1.3)
"""Friction coefficients the estimate may take."""
BISECTION_STEPS = 30


@dataclass
class PeakSlipTable:
    """Peak braking slip of a tyre against μ at one load, tabulated once, interpolated."""

    tire: object
    normal_load: float
    points: int = 40
    mu: np.ndarray = field(init=False)
    slip: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        positive_argument("normal_load", self.normal_load, "N")
        self.mu = np.linspace(*FRICTION_RANGE, self.points)
        self.slip = np.array([peak_slip(self.tire, self.normal_load, m).braking_slip
                              for m in self.mu])

    def __call__(self, mu: float) -> float:
        """Peak braking slip at friction ``mu``."""
        return float(np.interp(mu, self.mu, self.slip))


@dataclass
class FrictionEstimator:
    """μ̂ per wheel from braking slip and the force implied by the wheel equation.

    Parameters
    ----------
    tire : TireModel
    normal_load : float
        Wheel load F_z used in the tyre model [N].
    initial : float
        μ̂ before any excitation.
    excitation : float
        Update only while λ > excitation × peak slip(μ̂).
    time_constant : float
        Low-pass time constant of the estimate [s].
    """

    tire: object
    normal_load: float
    initial: float = 0.9
    excitation: float = 0.5
    time_constant: float = 0.03
    estimate: float = field(init=False)

    def __post_init__(self) -> None:
        positive_argument("normal_load", self.normal_load, "N")
        positive_argument("time_constant", self.time_constant, "s")
        self.peak = PeakSlipTable(self.tire, self.normal_load)
        self.estimate = float(self.initial)

    def reset(self) -> None:
        """Back to the initial estimate."""
        self.estimate = float(self.initial)

    def _force(self, slip: float, mu: float) -> float:
        return abs(float(self.tire.forces(-slip, 0.0, self.normal_load, mu, 0.0, 20.0).Fx))

    def update(self, slip: float, force: float, dt: float) -> float:
        """New estimate from braking slip λ and braking-force magnitude F̂ [N]."""
        if slip <= self.excitation * self.peak(self.estimate):
            return self.estimate
        low, high = FRICTION_RANGE
        if self._force(slip, high) < force:
            solution = high
        else:
            for _ in range(BISECTION_STEPS):
                middle = (low + high) / 2
                low, high = (middle, high) if self._force(slip, middle) < force else (low, middle)
            solution = (low + high) / 2
        self.estimate += (solution - self.estimate) * min(1.0, dt / self.time_constant)
        return self.estimate
