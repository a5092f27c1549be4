"""Skyhook, groundhook and hybrid damping: active, continuous semi-active and on/off.

The hybrid hook law asks, at each corner, for the suspension force on the body

    F* = −c_sky ż_s + c_gnd ż_u − c_rel v                                      [N]

(skyhook: a damper c_sky from the body to the sky; groundhook: one from the wheel to the
ground, whose force −c_gnd ż_u on the wheel is +c_gnd ż_u on the body, since the actuator
pushes body and wheel apart; c_rel a damper left between body and wheel, which keeps the
wheel-hop mode damped under a pure skyhook). ż_s is the body's velocity above the corner, ż_u
the wheel's, v = ż_s − ż_u the suspension's extension rate. F* replaces the plant's own
damper c_s (``passive_damping``): c_sky = c_gnd = c_s with c_rel = 0 is the passive car.

Realisations (``mode``):

- ``"active"``: a force actuator beside the passive damper delivers u = F* + c_s v, within
  ±``max_force``, so that the suspension's damping force is F*;
- ``"continuous"`` semi-active: a controllable damper can only dissipate, F_d = −c v with
  c in ``damper_range`` = [c_min, c_max]; it takes c* = −F*/v clipped to the range (c_min
  where F* and v have the same sign, i.e. where F* would need energy);
- ``"on_off"``: c = c_max where F* v < 0 (the hook force dissipates), c_min elsewhere.

A damper's valve does not switch at once: the coefficient follows its command through a first
order lag of ``damper_bandwidth`` [Hz], c_k+1 = c_k + (1 − e^(−2π f_d T)) (c*_k − c_k), T the
sample time. The ride plants keep their passive damper c_s (``passive_damping``), so a
semi-active command adds the difference: u = −(c − c_s) v, and the total damper force is
−c v (exactly so where the plant's damper is symmetric, ``rebound_ratio`` = 1).

References
----------
Karnopp, Crosby & Harwood, "Vibration control using semi-active force generators", J. Eng.
Industry 96(2), 1974 (skyhook). Valášek et al., "Extended ground-hook — new concept of
semi-active control of truck's suspension", Vehicle System Dynamics 27, 1997 (groundhook).
Savaresi, Poussot-Vassal, Spelta, Sename & Dugard, *Semi-Active Suspension Control Design for
Vehicles*, 2010, ch. 4 (on/off and continuous skyhook, hybrid).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from vdc import backend as bk
from vdc.conventions import corner_signal_names
from vdc.errors import ParameterError
from vdc.symbolic_law import SymbolicLaw, build_law
from vdc.validation import choice_argument, nonnegative_argument, positive_argument

__all__ = ["HOOK_MODES", "HookDamping", "groundhook", "skyhook"]

HOOK_MODES = ("active", "continuous", "on_off")
"""How the hook force is realised (module text)."""


@dataclass(kw_only=True)
class HookDamping:
    """Hybrid sky/groundhook damping at every corner of a ride plant.

    Parameters
    ----------
    sky_damping : float
        c_sky [N s/m], body to sky.
    ground_damping : float
        c_gnd [N s/m], wheel to ground.
    relative_damping : float
        c_rel [N s/m], body to wheel.
    mode : {"active", "continuous", "on_off"}
        Realisation (module text).
    damper_range : (float, float)
        [c_min, c_max] [N s/m] of the controllable damper, 0 ≤ c_min ≤ c_max (semi-active).
    passive_damping : float
        The plant's own damper c_s [N s/m], which every command compensates.
    damper_bandwidth : float or None
        f_d [Hz] of the damper valve's first-order response; ``None``: instantaneous.
    max_force : float
        Force limit [N] of the active mode and of every command.
    corners : tuple of str
        The plant's corners: ``("",)`` for the quarter car, ``("front", "rear")``, or
        ``("fl", "fr", "rl", "rr")``.
    dt : float
        Sample time [s].

    Notes
    -----
    Measures ``body_velocity_<c>``, ``wheel_velocity_<c>`` and ``suspension_velocity_<c>``;
    commands ``actuator_force_<c>`` [N]; publishes ``damper_coefficient_<c>`` [N s/m], the
    semi-active damper's applied c (the plant's passive c_s in the active mode).
    """

    sky_damping: float = 2500.0
    ground_damping: float = 0.0
    relative_damping: float = 300.0
    mode: str = "active"
    damper_range: tuple[float, float] = (300.0, 4000.0)
    passive_damping: float = 0.0
    damper_bandwidth: float | None = None
    max_force: float = 3000.0
    corners: tuple[str, ...] = ("",)
    dt: float = 0.001
    output_names: tuple[str, ...] = field(init=False)
    published_names: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        nonnegative_argument("sky_damping", self.sky_damping, "N s/m")
        nonnegative_argument("ground_damping", self.ground_damping, "N s/m")
        nonnegative_argument("relative_damping", self.relative_damping, "N s/m")
        choice_argument("mode", self.mode, HOOK_MODES)
        low, high = self._checked_range(self.damper_range)
        self.damper_range = (low, high)
        nonnegative_argument("passive_damping", self.passive_damping, "N s/m")
        if self.damper_bandwidth is not None:
            positive_argument("damper_bandwidth", self.damper_bandwidth, "Hz")
        positive_argument("max_force", self.max_force, "N")
        positive_argument("dt", self.dt, "s")
        self.corners = tuple(self.corners)
        self.output_names = corner_signal_names("actuator_force", self.corners)
        self.published_names = corner_signal_names("damper_coefficient", self.corners)
        self._corner_reads = tuple(zip(*(corner_signal_names(base, self.corners) for base in (
            "body_velocity", "wheel_velocity", "suspension_velocity")), strict=True))
        """Per corner: the names of its body, wheel and suspension velocities."""
        self._reads = tuple(name for names in self._corner_reads for name in names)
        self._lag = (1.0 if self.damper_bandwidth is None else
                     1.0 - math.exp(-2 * math.pi * self.damper_bandwidth * self.dt))
        """Share of the way to its command the damper coefficient moves in one sample."""
        self.reset()

    @staticmethod
    def _checked_range(damper_range) -> tuple[float, float]:
        try:
            low, high = (float(v) for v in damper_range)
        except (TypeError, ValueError):
            raise ParameterError("damper_range must be two numbers (c_min, c_max) [N s/m]; "
                                 f"got {damper_range!r}") from None
        if not (math.isfinite(low) and math.isfinite(high)) or low < 0 or high < low:
            raise ParameterError("damper_range must satisfy 0 <= c_min <= c_max [N s/m]; got "
                                 f"({low:g}, {high:g})")
        return low, high

    def reset(self) -> None:
        """Each damper back to the passive coefficient (into the damper range when
        semi-active)."""
        self._memory = self.initial_memory().tolist()

    def initial_memory(self) -> np.ndarray:
        """The damper coefficients after reset [N s/m]."""
        low, high = self.damper_range
        passive = self.passive_damping
        return np.full(len(self.corners),
                       passive if self.mode == "active" else min(max(passive, low), high))

    def step(self, t, y, r) -> dict[str, float]:
        """One sample: :meth:`sample` on numbers (the body the fused loop runs on symbols)."""
        self._memory, values = self.sample(self._memory, {n: y[n] for n in self._reads}, {})
        return {name: float(value) for name, value in values.items()}

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw:
        """The sample as a :class:`~vdc.symbolic_law.SymbolicLaw` (memory: the dampers'
        coefficients).

        Parameters
        ----------
        measured : tuple of str
            The signals the plant measures (read from ``y``; any other from ``r``).
        """
        return build_law(self, measured, self._reads, {}, self.initial_memory(), self.sample)

    def sample(self, memory, y, r):
        """One sample on numbers or symbols: (the next coefficients, commands and published
        coefficients by name).

        Parameters
        ----------
        memory : numpy.ndarray or casadi.SX
            The dampers' coefficients.
        y, r : mapping
            The measurements and the references.
        """
        low, high = self.damper_range
        values, next_memory = {}, []
        for i, names in enumerate(self._corner_reads):
            body, wheel, rate = (y[name] for name in names)
            wanted = (-self.sky_damping * body + self.ground_damping * wheel
                      - self.relative_damping * rate)
            if self.mode == "active":
                force = bk.clip(wanted + self.passive_damping * rate, -self.max_force,
                                self.max_force)
                coefficient = memory[i]
            else:
                if self.mode == "on_off":
                    target = bk.where(wanted * rate < 0, high, low)
                else:  # c* = −F*/v in the range; v = 0 gives c_min
                    moving = bk.abs_(rate) > 1e-9
                    ratio = -wanted / bk.where(moving, rate, 1.0)
                    target = bk.where(moving, bk.clip(ratio, low, high), low)
                coefficient = memory[i] + self._lag * (target - memory[i])
                force = bk.clip(-(coefficient - self.passive_damping) * rate,
                                -self.max_force, self.max_force)
            next_memory.append(coefficient)
            values[self.output_names[i]] = force
            values[self.published_names[i]] = coefficient
        return next_memory, values


def skyhook(sky_damping: float = 2500.0, relative_damping: float = 300.0,
            **options) -> HookDamping:
    """Skyhook damping [N s/m]: :class:`HookDamping` with no groundhook.

    Parameters
    ----------
    sky_damping : float
        Skyhook coefficient [N s/m].
    relative_damping : float
        Passive coefficient [N s/m].
    options : dict
        The other settings of :class:`HookDamping`.
    """
    return HookDamping(sky_damping=sky_damping, ground_damping=0.0,
                       relative_damping=relative_damping, **options)


def groundhook(ground_damping: float = 500.0, relative_damping: float = 2000.0,
               **options) -> HookDamping:
    """Groundhook damping [N s/m]: :class:`HookDamping` with no skyhook.

    Parameters
    ----------
    ground_damping : float
        Groundhook coefficient [N s/m].
    relative_damping : float
        Passive coefficient [N s/m].
    options : dict
        The other settings of :class:`HookDamping`.
    """
    return HookDamping(sky_damping=0.0, ground_damping=ground_damping,
                       relative_damping=relative_damping, **options)
