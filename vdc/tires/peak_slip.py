"""The slip of largest longitudinal force: the target of slip-regulating ABS and TCS.

``peak_slip(tire, Fz, mu)`` brackets the maximum of |F_x(κ)| on a grid and refines it with a
bounded scalar search. Where a model's force saturates instead of peaking (saturation,
clipped linear, brush, exponential, tanh: the force at |κ| = 1 is within 0.01 % of the
largest), the peak slip is the smallest |κ| within 0.01 % of that plateau, so a controller
does not slide further than it gains from.
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from vdc.errors import ConfigError, did_you_mean
from vdc.tires.base import TireModel
from vdc.validation import choice_argument, positive_argument

__all__ = ["PeakSlip", "kept_peak_slip", "peak_slip"]

DIRECTIONS = ("braking", "traction")
GRID_POINTS = 2001
"""Coarse grid on |κ| ∈ [0, 1] that brackets the maximum."""
SLIP_TOLERANCE = 1e-7
"""Absolute tolerance of the refined slip [-]."""
PLATEAU_TOLERANCE = 1e-4
"""A model whose force at |κ| = 1 is within this fraction of its maximum saturates instead of
peaking; its peak slip is the smallest |κ| within this fraction of the plateau."""
TEST_SPEED = 20.0
"""[m/s] wheel travel speed passed to speed-dependent models (Dugoff)."""


@dataclass(frozen=True)
class PeakSlip:
    """The peak of |F_x| along the slip axis."""

    kappa: float
    """Longitudinal slip κ of the peak (negative when braking)."""
    force: float
    """F_x at the peak [N] (negative when braking)."""

    @property
    def braking_slip(self) -> float:
        """λ = −κ."""
        return -self.kappa


def _resolve(tire) -> TireModel:
    if isinstance(tire, str):
        from vdc.tires import MODELS, tire_model

        if tire not in MODELS:
            raise ConfigError(f"unknown tyre {tire!r}; known: {sorted(MODELS)}."
                              f"{did_you_mean(tire, MODELS)}")
        return tire_model(tire)
    if not callable(getattr(tire, "forces", None)):
        raise TypeError(f"tire must be a tyre model or its name; got {tire!r:.60}")
    return tire


def peak_slip(tire: TireModel | str, Fz: float, mu: float = 1.0,
              direction: str = "braking") -> PeakSlip:
    """The longitudinal slip of largest |F_x| for ``tire`` at load ``Fz`` and friction ``mu``.

    Parameters
    ----------
    tire : TireModel or str
        A tyre model, or a name of :data:`vdc.tires.MODELS` (default parameters).
    Fz : float
        Normal load [N] > 0.
    mu : float
        Road friction [-] > 0.
    direction : {"braking", "traction"}
        Search κ ∈ [−1, 0] or [0, 1].
    """
    model = _resolve(tire)
    load = positive_argument("Fz", Fz, "N")
    friction = positive_argument("mu", mu)
    choice_argument("direction", direction, DIRECTIONS)
    sign = -1.0 if direction == "braking" else 1.0

    def magnitude(slip_size):
        force = model.forces(sign * np.asarray(slip_size), 0.0, load, friction, 0.0, TEST_SPEED).Fx
        return np.abs(np.asarray(force, dtype=float))

    grid = np.linspace(0.0, 1.0, GRID_POINTS)
    values = magnitude(grid)
    top = float(values.max())
    if values[-1] >= top * (1 - PLATEAU_TOLERANCE):
        # monotone or saturating: the smallest slip within the tolerance of the plateau
        threshold = top * (1 - PLATEAU_TOLERANCE)
        first = int(np.argmax(values >= threshold))
        lower, upper = grid[max(first - 1, 0)], grid[first]
        while upper - lower > SLIP_TOLERANCE:
            middle = (lower + upper) / 2
            lower, upper = (lower, middle) if magnitude(middle) >= threshold else (middle, upper)
        size = float(upper)
    else:
        best = int(np.argmax(values))
        low, high = grid[max(best - 1, 0)], grid[min(best + 1, GRID_POINTS - 1)]
        from scipy.optimize import minimize_scalar  # imported here: slow to import

        refined = minimize_scalar(lambda s: -float(magnitude(s)), bounds=(low, high),
                                  method="bounded", options={"xatol": SLIP_TOLERANCE})
        size = float(refined.x) if -refined.fun >= top else float(grid[best])
    force = model.forces(sign * size, 0.0, load, friction, 0.0, TEST_SPEED).Fx
    return PeakSlip(sign * size, float(force))


def kept_peak_slip(tire: TireModel, Fz: float, mu: float = 1.0,
                   direction: str = "braking") -> PeakSlip:
    """:func:`peak_slip`, kept for the tyre objects a sweep's runs share (the last 1024
    searches: a friction estimator's tables take 40 per load); a tyre that cannot be a key
    (unhashable) is searched each time.

    Parameters
    ----------
    tire : TireModel
        A tyre model.
    Fz : float
        Normal load [N] > 0.
    mu : float
        Road friction [-] > 0.
    direction : {"braking", "traction"}
        Search κ ∈ [−1, 0] or [0, 1].
    """
    try:
        return _kept(tire, float(Fz), float(mu), direction)
    except TypeError:  # unhashable tyre
        return peak_slip(tire, Fz, mu, direction)


@functools.lru_cache(maxsize=1024)
def _kept(tire, Fz: float, mu: float, direction: str) -> PeakSlip:
    return peak_slip(tire, Fz, mu, direction)
