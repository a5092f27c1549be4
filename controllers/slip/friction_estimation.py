"""Online road-friction estimate from the slip–force relation, and the slip target it implies.

Per wheel the braking force follows from the wheel equation, R F̂ = T_b + I ω̇ (the brake
torque and the measured wheel acceleration; a caller adds the rolling resistance). The tyre
model, evaluated at the measured slip λ and load F_z, gives F(λ; μ), increasing in μ; the
estimate μ̂ solves F(λ; μ̂) = F̂, interpolated on a grid of μ (0.01 apart), whose interval
holding F̂ is found by halving (9 tyre evaluations, the same on numbers and on symbols, so the
estimate fuses). In the linear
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

import casadi as ca
import numpy as np

from vdc import backend as bk
from vdc.tires.peak_slip import kept_peak_slip
from vdc.validation import positive_argument

__all__ = ["FRICTION_RANGE", "FrictionEstimator", "PeakSlipTable"]

FRICTION_RANGE = (0.05, 1.3)
"""Friction coefficients the estimate may take."""
GRID_POINTS = 126
"""Points of the μ grid on which F(λ; μ̂) = F̂ is solved (0.01 apart)."""
GRID_STEP = (FRICTION_RANGE[1] - FRICTION_RANGE[0]) / (GRID_POINTS - 1)
BISECTIONS = math.ceil(math.log2(GRID_POINTS - 1))
"""Halvings that find the grid interval of the solution."""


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
        self.slip = np.array([kept_peak_slip(self.tire, self.normal_load, m).braking_slip
                              for m in self.mu])  # searched once per tyre, load and μ

    def __call__(self, mu: float) -> float:
        """Peak braking slip at friction ``mu``."""
        return float(np.interp(mu, self.mu, self.slip))

    def at(self, mu):
        """Peak braking slip at friction ``mu``, on numbers or symbols: linear between the
        table's points (clamped at its ends), the same operations either way.

        Parameters
        ----------
        mu : float or casadi.SX
            The friction [-].
        """
        mu = bk.clip(mu, float(self.mu[0]), float(self.mu[-1]))
        step = (float(self.mu[-1]) - float(self.mu[0])) / (self.points - 1)
        segment = bk.clip(bk.floor((mu - float(self.mu[0])) / step), 0.0, self.points - 2.0)
        x0, x1 = _entry(self.mu, segment), _entry(self.mu, segment + 1.0)
        y0, y1 = _entry(self.slip, segment), _entry(self.slip, segment + 1.0)
        return y0 + (mu - x0) * (y1 - y0) / (x1 - x0)


def _entry(table: np.ndarray, index):
    """``table[index]`` for a whole-number ``index``, a number or a symbol (a symbol picks the
    entry through a mask: one term is the entry, the others 0)."""
    if bk.is_symbolic(index):
        return ca.dot(ca.DM(table), ca.DM(np.arange(table.size)) == index)
    return float(table[int(index)])


def solution_grid(index):
    """The friction μ of the grid's point ``index`` (0 … :data:`GRID_POINTS` − 1), on numbers
    or symbols: μ_min + index (μ_max − μ_min) / (points − 1)."""
    return FRICTION_RANGE[0] + index * GRID_STEP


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
        ``load`` [N] (default ``normal_load``): :meth:`sample` on numbers.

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
        load = self.normal_load if load is None else float(load)
        self.estimate, self.confidence = (float(v) for v in self.sample(
            self.estimate, self.confidence, float(slip), float(force), dt, load))
        return self.estimate

    def sample(self, estimate, confidence, slip, force, dt: float, load):
        """(μ̂, c) after an update, on numbers or symbols.

        Excited (excitation × peak slip(μ̂) < λ, and λ < deepest × peak slip(μ̂)): μ̂ moves
        toward the solution of F(λ; μ) = F̂ on the grid of μ, low-pass, and c rises; else μ̂
        is kept and c decays. F increases in μ: the grid interval holding F̂ is found by
        halving (:data:`BISECTIONS` tyre evaluations and its two ends) and μ interpolated in
        it; F̂ beyond the grid's ends gives its end.

        Parameters
        ----------
        estimate, confidence : float or casadi.SX
            μ̂ and c before the update.
        slip : float or casadi.SX
            Braking slip λ [-].
        force : float or casadi.SX
            Braking-force magnitude F̂ [N].
        dt : float
            Time since the last update [s].
        load : float or casadi.SX
            The tyre's load [N] (at least 1 N is used).
        """
        peak = self.peak.at(estimate)
        excited = slip > self.excitation * peak
        if self.deepest is not None:
            excited = bk.both(excited, slip < self.deepest * peak)
        decayed = confidence * math.exp(-dt / self.memory)
        if not bk.is_symbolic(excited, slip, force, load) and not excited:
            return estimate, decayed  # on numbers: the solve is not needed
        load = bk.maximum(load, 1.0)

        def force_at(index):
            return bk.abs_(self.tire.forces(-slip, 0.0, load, solution_grid(index), 0.0,
                                            20.0).Fx)

        low, high = 0.0, GRID_POINTS - 1.0
        force_low, force_high = force_at(low), force_at(high)
        lowest, highest = force_low, force_high
        for _ in range(BISECTIONS):
            middle = bk.floor(0.5 * (low + high))
            force_middle = force_at(middle)
            above = force_middle >= force
            high, force_high = bk.where(above, middle, high), bk.where(above, force_middle,
                                                                       force_high)
            low, force_low = bk.where(above, low, middle), bk.where(above, force_low,
                                                                    force_middle)
        share = (force - force_low) / bk.safe_positive(force_high - force_low)
        inside = solution_grid(low) + share * (solution_grid(high) - solution_grid(low))
        solution = bk.where(highest < force, FRICTION_RANGE[1],
                            bk.where(lowest >= force, FRICTION_RANGE[0], inside))
        moved = estimate + (solution - estimate) * min(1.0, dt / self.time_constant)
        raised = bk.minimum(1.0, confidence + dt / self.rise_time)
        return bk.where(excited, moved, estimate), bk.where(excited, raised, decayed)
