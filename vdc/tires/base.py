"""The tyre-model interface: ``forces(kappa, alpha, Fz, mu, gamma, speed) -> TireForces``.

Conventions (see ``docs/conventions.md``): κ is the longitudinal slip of
:func:`vdc.conventions.longitudinal_slip` (negative when braking); α is the slip angle,
positive α gives positive lateral force F_y; the aligning moment M_z is about the z axis
(ISO 8855, z up), so it is negative for positive α while the pneumatic trail is positive.
A load F_z <= 0 means the wheel has lifted off: every force is zero.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple, Protocol, runtime_checkable

import numpy as np

from vdc import backend as bk
from vdc.errors import ParameterError
from vdc.validity import ValidityLimit

__all__ = [
    "LOCK_MARGIN",
    "SIDES",
    "SLIP_EPSILON",
    "TireForces",
    "TireModel",
    "axle_lateral_force",
    "check_friction",
    "mounted",
    "positive_load",
    "practical_slip",
    "theoretical_slip",
]

SLIP_EPSILON = 1e-9
"""Smoothing of dimensionless slip norms at the origin (see ``backend.hypot_smooth``) [-]."""

LOCK_MARGIN = 1e-6
"""Floor of 1 + κ in the theoretical slip, so a locked wheel (κ = −1) stays finite [-]."""


class TireForces(NamedTuple):
    """Forces and aligning moment of one tyre in wheel axes."""

    Fx: object
    """Longitudinal force [N], positive forward."""
    Fy: object
    """Lateral force [N], positive to the left."""
    Mz: object
    """Aligning moment [N m], positive counter-clockwise seen from above."""


@runtime_checkable
class TireModel(Protocol):
    """What every tyre model provides."""

    def forces(
        self, kappa, alpha, Fz, mu=1.0, gamma=0.0, speed=0.0
    ) -> TireForces:  # pragma: no cover - protocol
        """Tyre forces for slip κ [-], slip angle α [rad], load F_z [N], road friction μ [-],
        camber γ [rad] and wheel travel speed [m/s] (used only by speed-dependent models).

        Parameters
        ----------
        kappa : float, numpy.ndarray or casadi.SX
            Longitudinal slip κ [-] (``docs/conventions.md``).
        alpha : float, numpy.ndarray or casadi.SX
            Slip angle α [rad], positive for a force to the left.
        Fz : float, numpy.ndarray or casadi.SX
            Normal load F_z [N] (≤ 0: lifted off, no force).
        mu : float, numpy.ndarray or casadi.SX
            Road friction μ [-] (> 0).
        gamma : float, numpy.ndarray or casadi.SX
            Camber γ [rad].
        speed : float, numpy.ndarray or casadi.SX
            Wheel travel speed [m/s] (used only by speed-dependent models).
        """
        ...

    def slip_stiffness(self, Fz):  # pragma: no cover - protocol
        """(C_κ [N], C_α [N/rad]): the slopes of F_x(κ) and F_y(α) at zero slip, at load F_z [N]
        (the planar plant's low-speed regularisation and the bicycle parameters use them).

        Parameters
        ----------
        Fz : float or numpy.ndarray
            Normal load F_z [N].
        """
        ...


def tire_slip_limits(tire, longitudinal: Sequence[str], lateral: Sequence[str]):
    """Validity limits on a plant's slip outputs where its tyre model holds only for small slip
    (an optional ``slip_range() -> (|κ|, |α|) | None`` of the model; none for the others).

    Parameters
    ----------
    tire : TireModel
    longitudinal, lateral : sequences of str
        The plant outputs of κ [-] and α [rad] that this tyre sees.
    """
    slip_range = getattr(tire, "slip_range", None)
    bounds = None if slip_range is None else slip_range()
    if bounds is None:
        return ()
    reason = f"{type(tire).__name__} holds for small slip only"
    return (*(ValidityLimit(name, -bounds[0], bounds[0], reason) for name in longitudinal),
            *(ValidityLimit(name, -bounds[1], bounds[1], reason) for name in lateral))


SIDES = ("left", "right")
"""The sides of the car a tyre is mounted on."""


def mounted(tire, side: str):
    """The tyre as mounted on the ``side`` ("left" or "right") of the car.

    A model fitted for one side (a ``.tir`` file's TYRESIDE, with its ply-steer and conicity)
    offers ``on_side(side)``, its mirror image on the other side; every other model is the same
    on both sides. The plants mount each axle's tyre on both sides with it, so that a handed fit
    gives a car whose left and right tyres are mirror images, as on a real car.

    Parameters
    ----------
    tire : TireModel
        The tyre model.
    side : str
        ``"left"`` or ``"right"``.
    """
    if side not in SIDES:
        raise ParameterError(f"side must be 'left' or 'right'; got {side!r}")
    on_side = getattr(tire, "on_side", None)
    return tire if on_side is None else on_side(side)


def axle_lateral_force(tire, alpha, wheel_load, mu):
    """F_y of an axle's two tyres at slip angle α [rad], each under ``wheel_load`` [N]: the
    single-track model's axle force. A handed fit adds its left and right mirror images (their
    ply-steer and conicity cancel); a tyre that is the same on both sides is evaluated once.

    Parameters
    ----------
    tire : TireModel
        The axle's tyre.
    alpha : float, numpy.ndarray or casadi.SX
        Slip angle α [rad].
    wheel_load : float, numpy.ndarray or casadi.SX
        Load of each tyre [N].
    mu : float, numpy.ndarray or casadi.SX
        Road friction [-].
    """
    left, right = (mounted(tire, side) for side in SIDES)
    if left is right:
        return 2 * left.forces(0.0, alpha, wheel_load, mu).Fy
    return (left.forces(0.0, alpha, wheel_load, mu).Fy
            + right.forces(0.0, alpha, wheel_load, mu).Fy)


def positive_load(Fz):
    """max(F_z, 0): the load a tyre can use; zero when it has lifted off [N].

    Parameters
    ----------
    Fz : float, numpy.ndarray or casadi.SX
        Normal load F_z [N].
    """
    return bk.maximum(Fz, 0.0)


def check_friction(mu) -> None:
    """Raise ``ParameterError`` unless a numeric road friction μ is finite and > 0.

    Symbolic μ (CasADi) is not checked: it has no value yet.

    Parameters
    ----------
    mu : float, numpy.ndarray or casadi.SX
        Road friction [-].
    """
    if bk.is_symbolic(mu):
        return
    values = np.asarray(mu, dtype=float)
    bad = ~(np.isfinite(values) & (values > 0))
    if np.any(bad):
        found = values[bad].flat[0]
        raise ParameterError(f"road friction mu must be a finite number > 0; got {found!r}")



TIRE_INPUTS = ("kappa", "alpha", "Fz", "gamma")
"""The tyre-model arguments besides μ that must be finite numbers."""


def check_tire_inputs(kappa, alpha, Fz, mu, gamma) -> None:
    """Raise ``ParameterError`` naming the argument unless the numeric tyre inputs are finite,
    μ > 0, and the arrays broadcast together; CasADi symbols (no value yet) must have one
    shape, or be scalars, as CasADi's element-wise operations need.

    A NaN load or an infinite slip would otherwise give NaN forces without a word, and
    symbols of two shapes a "Dimension mismatch" from deep inside CasADi.
    """
    if _all_plain_numbers(kappa, alpha, Fz, gamma, mu):
        _check_plain_numbers(kappa, alpha, Fz, gamma, mu)
        return
    check_friction(mu)
    _check_symbol_shapes(dict(zip((*TIRE_INPUTS, "mu"), (kappa, alpha, Fz, gamma, mu),
                                  strict=True)))
    shapes = {}
    for name, value in zip(TIRE_INPUTS, (kappa, alpha, Fz, gamma), strict=True):
        if bk.is_symbolic(value):
            continue
        values = np.asarray(value, dtype=float)
        if not np.all(np.isfinite(values)):
            found = values[~np.isfinite(values)].flat[0]
            raise ParameterError(f"tyre input {name} must be finite; got {float(found)!r}")
        shapes[name] = values.shape
    if not bk.is_symbolic(mu):
        shapes["mu"] = np.shape(mu)
    try:
        np.broadcast_shapes(*shapes.values())
    except ValueError:
        raise ParameterError(f"tyre inputs must broadcast together; got shapes {shapes}"
                             ) from None


_PLAIN_NUMBERS = (float, int)


def _all_plain_numbers(*values) -> bool:
    """True when every value is a Python float or int (the scalar calls of the sampled loop)."""
    return all(type(value) in _PLAIN_NUMBERS for value in values)


def _check_plain_numbers(kappa, alpha, Fz, gamma, mu) -> None:
    """:func:`check_tire_inputs` for Python numbers: the same errors, without numpy (a scalar
    call spent most of its time building arrays to check)."""
    if not (math.isfinite(mu) and mu > 0):
        raise ParameterError(f"road friction mu must be a finite number > 0; got {mu!r}")
    for name, value in zip(TIRE_INPUTS, (kappa, alpha, Fz, gamma), strict=True):
        if not math.isfinite(value):
            raise ParameterError(f"tyre input {name} must be finite; got {float(value)!r}")


def _check_symbol_shapes(inputs: dict) -> None:
    """With any CasADi symbol among the inputs, every non-scalar input (a numpy vector counts
    as a column) must have one shape."""
    if not any(bk.is_symbolic(value) for value in inputs.values()):
        return
    shapes = {}
    for name, value in inputs.items():
        shape = tuple(value.shape) if bk.is_symbolic(value) else np.shape(value)
        if len(shape) == 1:
            shape = (shape[0], 1)
        if shape not in ((), (1, 1)):
            shapes[name] = shape
    if len(set(shapes.values())) > 1:
        raise ParameterError(f"tyre inputs with CasADi symbols must be scalars or all of one "
                             f"shape; got shapes {shapes}")


def theoretical_slip(kappa, alpha):
    """Theoretical slips σ_x = κ / (1 + κ), σ_y = tan α / (1 + κ) [-].

    (Pacejka 2012, sec. 3.2.1; the lecture's slide 50.) The denominator is held at
    :data:`LOCK_MARGIN` so a locked wheel gives a large but finite slip, i.e. full sliding.

    Parameters
    ----------
    kappa : float, numpy.ndarray or casadi.SX
        Longitudinal slip κ [-].
    alpha : float, numpy.ndarray or casadi.SX
        Slip angle α [rad].
    """
    denominator = bk.maximum(1.0 + kappa, LOCK_MARGIN)
    return kappa / denominator, bk.tan(alpha) / denominator


def practical_slip(sigma_x):
    """Practical slip κ = σ_x / (1 − σ_x), the inverse of σ_x = κ / (1 + κ) [-].

    Braking (σ_x <= 0) maps onto (−1, 0]; driving slips σ_x >= 1 (infinite κ) are held at
    σ_x = 1 − 1e-3, i.e. κ = 999.

    Parameters
    ----------
    sigma_x : float, numpy.ndarray or casadi.SX
        Theoretical longitudinal slip σ_x [-].
    """
    return sigma_x / bk.maximum(1.0 - sigma_x, 1e-3)
