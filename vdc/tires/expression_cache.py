"""A tyre's forces on CasADi symbols, built once per tyre and reused by every plant.

A plant's expressions are built anew for each of its objects (each mass of a sweep is a new
plant), and most of that time is its tyres: a Magic Formula tyre is some 180 SX instructions,
built by ~1.7 ms of Python arithmetic on symbols, four times per plant. Built once as a CasADi
function of its symbolic arguments and called on the plant's symbols, the same tyre costs
~0.06 ms: CasADi evaluates the function's instructions on the new symbols, the same operations
in the same order, so the expressions (and every number computed from them) are the same.

A tyre is "the same" when it pickles to the same bytes (every coefficient, its side, its
wrapper's factor); the numeric arguments (a camber of 0.0) are part of the key and enter the
cached function as the numbers they are, so the simplifications that a number allows (a term
times zero) are made in it as in a direct build.
"""

from __future__ import annotations

import pickle
import threading
from collections import OrderedDict
from numbers import Real

import casadi as ca

from vdc.tires.base import TireForces

__all__ = ["KEPT_TIRES", "symbolic_forces"]

KEPT_TIRES = 256
"""How many (tyre, numeric arguments) functions the cache keeps: a few per plant shape (four
wheels, a handed fit's two sides, an axle's scaling), the oldest dropped first."""

_ARGUMENT_NAMES = ("kappa", "alpha", "Fz", "mu", "gamma", "speed")
_FUNCTIONS: OrderedDict[tuple, ca.Function] = OrderedDict()
_LOCK = threading.Lock()


def _scalar_symbol(value) -> bool:
    return isinstance(value, ca.SX) and value.shape == (1, 1)


def symbolic_forces(tire, kappa, alpha, Fz, mu=1.0, gamma=0.0, speed=0.0) -> TireForces:
    """``tire.forces(kappa, alpha, Fz, mu, gamma, speed)``, through a cached CasADi function
    of the arguments that are scalar ``SX`` symbols (module text).

    Evaluated directly where no argument is a scalar ``SX`` (numbers, arrays, ``MX``), where an
    argument is neither that nor a real number, or where the tyre cannot be pickled.

    Parameters
    ----------
    tire : TireModel
        The tyre model (:mod:`vdc.tires`).
    kappa : float or casadi.SX
        Longitudinal slip κ [-].
    alpha : float or casadi.SX
        Slip angle α [rad].
    Fz : float or casadi.SX
        Normal load F_z [N].
    mu : float or casadi.SX
        Road friction μ [-].
    gamma : float or casadi.SX
        Camber γ [rad].
    speed : float or casadi.SX
        Wheel travel speed [m/s].
    """
    arguments = (kappa, alpha, Fz, mu, gamma, speed)
    symbolic = [_scalar_symbol(value) for value in arguments]
    plain = all(s or (isinstance(v, Real) and not isinstance(v, bool))
                for s, v in zip(symbolic, arguments, strict=True))
    if not any(symbolic) or not plain:
        return tire.forces(*arguments)
    numbers = tuple(None if s else float(v) for s, v in zip(symbolic, arguments, strict=True))
    try:
        key = (pickle.dumps(tire), numbers)
    except Exception:  # noqa: BLE001 - a tyre that cannot be pickled is built every time
        return tire.forces(*arguments)
    function = _function(key, tire, numbers)
    if function is None:  # the tyre's own numbers are symbols (a parametric plant's)
        return tire.forces(*arguments)
    results = function(*(v for s, v in zip(symbolic, arguments, strict=True) if s))
    return TireForces(*results)


def _function(key: tuple, tire, numbers: tuple) -> ca.Function | None:
    """The cached function of ``key``, built from ``tire`` where it is not yet kept; ``None``
    for a tyre whose expressions hold symbols of their own (a coefficient or a scaling that is
    a parameter of the plant), which cannot be a function of the arguments alone."""
    with _LOCK:
        if key in _FUNCTIONS:
            _FUNCTIONS.move_to_end(key)
            return _FUNCTIONS[key]
    symbols = [ca.SX.sym(name) for name, number in zip(_ARGUMENT_NAMES, numbers, strict=True)
               if number is None]
    filled = iter(symbols)
    arguments = [next(filled) if number is None else number for number in numbers]
    forces = [ca.SX(component) for component in tire.forces(*arguments)]
    try:
        function = ca.Function(f"{type(tire).__name__}_forces", symbols, forces)
    except RuntimeError:  # CasADi refuses free symbols
        return None
    with _LOCK:
        _FUNCTIONS[key] = function
        while len(_FUNCTIONS) > KEPT_TIRES:
            _FUNCTIONS.popitem(last=False)
    return function
