"""Online road-friction estimate from the slip–force relation, and the slip target it implies.

Per wheel the braking force follows from the wheel equation, R F̂ = T_b + I ω̇ (the brake
torque and the measured wheel acceleration; a caller adds the rolling resistance). The tyre
model, evaluated at the measured slip λ and load F_z, gives F(λ; μ), increasing in μ; the
estimate μ̂ solves F(λ; μ̂) = F̂, interpolated on a grid of μ (0.01 apart) evaluated in one
call. In the linear
range of the tyre the force hardly depends on μ, so μ̂ is updated only while λ exceeds
``excitation`` × the peak slip of the current estimate (and, with ``deepest``, stays below
that many times it), and then low-pass filtered with ``time_constant``.

Confidence c ∈ [0, 1]: while excited it rises toward 1 over ``rise_time``; otherwise it decays
with the time constant ``memory`` (an estimate from a braking long ago says little about the
road now). :class:`controllers.estimation.road_friction.RoadFrictionEstimator` weighs wheels
and the lateral estimate by it.

References
----------
Gustafsson, "Slip-based tire-road friction estimation", Automatica 33(6), 1997;
Savaresi & Tanelli 2010, ch. 6.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from vdc.tires.peak_slip import peak_slip
from vdc.validation import positive_argument

__all__ = ["FRICTION_RANGE", "FrictionEstimator", "PeakSlipTable"]

FRICTION_RANGE = (0.05, 1.3)
"""Friction coefficients the estimate may take."""
SOLUTION_GRID = np.linspace(*FRICTION_RANGE, 126)
"""The μ at which the tyre is evaluated (one vectorised call) to solve F(λ; μ̂) = F̂."""


@dataclass
class PeakSlipTable:
    """Peak braking slip of a tyre against μ at one load, tabulated once, interpolated.

    Parameters
    ----------
    tire : TireModel
        The tyre.
    normal_load : float
        F_z [N].
    points : int
        Table points over μ.
    """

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
    deepest : float or None
        And only while λ < deepest × peak slip(μ̂) (None: no bound). Deep in the slide a
        sampled wheel speed lags the wheel most (it falls fastest), so a measured slip is
        lowest against the true one there.
    time_constant : float
        Low-pass time constant of the estimate [s].
    rise_time, memory : float
        [s] of the confidence: its rise while excited, its decay time constant otherwise.
    """

    tire: object
    normal_load: float
    initial: float = 0.9
    excitation: float = 0.5
    deepest: float | None = None
    time_constant: float = 0.03
    rise_time: float = 0.1
    memory: float = 2.0
    estimate: float = field(init=False)
    confidence: float = field(init=False)

    def __post_init__(self) -> None:
        positive_argument("normal_load", self.normal_load, "N")
        for name in ("time_constant", "rise_time", "memory"):
            positive_argument(name, getattr(self, name), "s")
        self.peak = PeakSlipTable(self.tire, self.normal_load)
        self.reset()

    def reset(self) -> None:
        """Back to the initial estimate, with no confidence."""
        self.estimate = float(self.initial)
        self.confidence = 0.0

    def update(self, slip: float, force: float, dt: float, load: float | None = None) -> float:
        """New estimate from braking slip λ and braking-force magnitude F̂ [N], the tyre at
        ``load`` [N] (default ``normal_load``).

        Parameters
        ----------
        slip : float
            Braking slip λ [-].
        force : float
            Braking-force magnitude F̂ [N].
        dt : float
            Time since the last update [s].
        load : float, optional
            The tyre's load [N].
        """
        peak = self.peak(self.estimate)
        if slip <= self.excitation * peak or (self.deepest is not None
                                              and slip >= self.deepest * peak):
            self.confidence *= math.exp(-dt / self.memory)
            return self.estimate
        load = self.normal_load if load is None else max(float(load), 1.0)
        forces = np.abs(np.asarray(self.tire.forces(-slip, 0.0, load, SOLUTION_GRID, 0.0,
                                                    20.0).Fx, dtype=float))
        above = int(np.argmax(forces >= force))
        if forces[-1] < force:
            solution = FRICTION_RANGE[1]
        elif above == 0:
            solution = FRICTION_RANGE[0]
        else:  # F(λ; μ) increases in μ: interpolate between the grid points around F̂
            low, high = forces[above - 1], forces[above]
            share = (force - low) / (high - low)
            solution = SOLUTION_GRID[above - 1] + share * (SOLUTION_GRID[above]
                                                           - SOLUTION_GRID[above - 1])
        self.estimate += (solution - self.estimate) * min(1.0, dt / self.time_constant)
        self.confidence = min(1.0, self.confidence + dt / self.rise_time)
        return self.estimate
