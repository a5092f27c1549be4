"""Math helpers that evaluate the same expression on floats, numpy arrays and CasADi symbols.

Physics in vdc is written once. A function such as a tyre model calls ``backend.sin(x)``
instead of ``numpy.sin(x)``; the helper dispatches on the argument type, so the one
expression runs on numbers (vectorised, with numpy broadcasting) and on CasADi ``SX``/``MX``
symbols (to build functions, exact Jacobians and compiled code).

Branches use :func:`where` (``numpy.where`` or ``casadi.if_else``). Both evaluate both
branches, so every branch must stay finite on every input: divide only by :func:`safe_positive`
quantities.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

__all__ = [
    "TINY",
    "abs_",
    "arctan",
    "arctan2",
    "both",
    "clip",
    "cos",
    "either",
    "exp",
    "expm1",
    "floor",
    "hypot_smooth",
    "interpolate_table",
    "is_symbolic",
    "maximum",
    "minimum",
    "safe_positive",
    "sign",
    "sin",
    "sqrt",
    "tan",
    "tanh",
    "where",
]

TINY = 1e-12
"""Floor used to keep denominators positive (see :func:`safe_positive`)."""

_CASADI_TYPES = (ca.SX, ca.MX, ca.DM)


def is_symbolic(*values: Any) -> bool:
    """True when any argument is a CasADi ``SX``, ``MX`` or ``DM``.

    Parameters
    ----------
    values : object
        Any number of arguments of any type.
    """
    for value in values:  # a loop, not any(generator): it runs on every scalar operation
        if isinstance(value, _CASADI_TYPES):
            return True
    return False


def _unary(numpy_function, casadi_function, argument: str = "The argument."):
    def function(x):
        return casadi_function(x) if is_symbolic(x) else numpy_function(x)

    function.__name__ = numpy_function.__name__
    function.__doc__ = (f"Elementwise ``{numpy_function.__name__}`` for numbers and CasADi "
                        f"symbols.\n\nParameters\n----------\nx : float, numpy.ndarray or "
                        f"casadi.SX\n    {argument}\n")
    return function


_ANGLE = "Angle [rad]."
sin = _unary(np.sin, ca.sin, _ANGLE)
cos = _unary(np.cos, ca.cos, _ANGLE)
tan = _unary(np.tan, ca.tan, _ANGLE)
arctan = _unary(np.arctan, ca.atan)
tanh = _unary(np.tanh, ca.tanh)
exp = _unary(np.exp, ca.exp, "The exponent.")
expm1 = _unary(np.expm1, ca.expm1, "The exponent (exp(x) − 1, accurate for small x).")
sqrt = _unary(np.sqrt, ca.sqrt, "The argument (>= 0).")
floor = _unary(np.floor, ca.floor, "The argument (rounded toward −∞).")


def abs_(x):
    """Elementwise absolute value for numbers and CasADi symbols.

    Parameters
    ----------
    x : float, numpy.ndarray or casadi.SX
        The argument.
    """
    if type(x) in NUMBER_TYPES:
        return abs(x)
    return ca.fabs(x) if is_symbolic(x) else np.abs(x)


sign = _unary(np.sign, ca.sign, "The argument (its sign is 0 at 0).")


NUMBER_TYPES = frozenset({float, int, bool, np.float64, np.bool_})
"""Scalar types the helpers evaluate with plain Python operators (the fast path of a
controller's sample on numbers, where numpy's per-call cost would dominate)."""


def arctan2(y, x):
    """Four-quadrant arctangent ``atan2(y, x)`` for numbers and CasADi symbols.

    Parameters
    ----------
    y : float, numpy.ndarray or casadi.SX
        The ordinate (the sine side).
    x : float, numpy.ndarray or casadi.SX
        The abscissa (the cosine side).
    """
    return ca.atan2(y, x) if is_symbolic(y, x) else np.arctan2(y, x)


def maximum(a, b):
    """Elementwise maximum for numbers and CasADi symbols (NaN wins, as in numpy).

    Parameters
    ----------
    a, b : float, numpy.ndarray or casadi.SX
        The two arguments.
    """
    if type(a) in NUMBER_TYPES and type(b) in NUMBER_TYPES:
        return a if a >= b or a != a else b
    return ca.fmax(a, b) if is_symbolic(a, b) else np.maximum(a, b)


def minimum(a, b):
    """Elementwise minimum for numbers and CasADi symbols (NaN wins, as in numpy).

    Parameters
    ----------
    a, b : float, numpy.ndarray or casadi.SX
        The two arguments.
    """
    if type(a) in NUMBER_TYPES and type(b) in NUMBER_TYPES:
        return a if a <= b or a != a else b
    return ca.fmin(a, b) if is_symbolic(a, b) else np.minimum(a, b)


def clip(x, lower, upper):
    """Clip ``x`` to ``[lower, upper]`` elementwise.

    Parameters
    ----------
    x : float, numpy.ndarray or casadi.SX
        The value to clip.
    lower, upper : float, numpy.ndarray or casadi.SX
        The bounds, ``lower <= upper``.
    """
    return minimum(maximum(x, lower), upper)


def where(condition, if_true, if_false):
    """``if_true`` where ``condition`` holds, else ``if_false`` (both are evaluated).

    Parameters
    ----------
    condition : bool, numpy.ndarray or casadi.SX
        Where to take ``if_true`` (a symbol is true where it is non-zero).
    if_true, if_false : float, numpy.ndarray or casadi.SX
        The two values.
    """
    if type(condition) in NUMBER_TYPES and type(if_true) in NUMBER_TYPES and (
            type(if_false) in NUMBER_TYPES):
        return if_true if condition else if_false
    if is_symbolic(condition, if_true, if_false):
        return ca.if_else(condition, if_true, if_false)
    return np.where(condition, if_true, if_false)


def both(a, b):
    """Logical and, elementwise, for numbers and CasADi symbols.

    Parameters
    ----------
    a, b : bool, numpy.ndarray or casadi.SX
        The two conditions (a symbol is true where it is non-zero).
    """
    if type(a) in NUMBER_TYPES and type(b) in NUMBER_TYPES:
        return bool(a) and bool(b)
    return ca.logic_and(a, b) if is_symbolic(a, b) else np.logical_and(a, b)


def either(a, b):
    """Logical or, elementwise, for numbers and CasADi symbols.

    Parameters
    ----------
    a, b : bool, numpy.ndarray or casadi.SX
        The two conditions (a symbol is true where it is non-zero).
    """
    if type(a) in NUMBER_TYPES and type(b) in NUMBER_TYPES:
        return bool(a) or bool(b)
    return ca.logic_or(a, b) if is_symbolic(a, b) else np.logical_or(a, b)


def safe_positive(x, floor: float = TINY):
    """``max(x, floor)``: a denominator that is never zero or negative.

    Parameters
    ----------
    x : float, numpy.ndarray or casadi.SX
        The denominator.
    floor : float
        Its smallest value (> 0).
    """
    return maximum(x, floor)


def hypot_smooth(x, y, epsilon: float):
    """Smooth Euclidean norm ``sqrt(x² + y² + ε²)``.

    Unlike ``hypot`` it is differentiable at the origin (gradient zero there), so exact
    Jacobians of forces built on it are finite at zero slip. The offset changes a norm of
    size ``n`` by at most ``ε² / (2 n)``.

    Parameters
    ----------
    x, y : float, numpy.ndarray or casadi.SX
        The two components.
    epsilon : float
        The smoothing offset ε (> 0), in the unit of ``x`` and ``y``.
    """
    return sqrt(x * x + y * y + epsilon * epsilon)


def interpolate_table(grid_rows, grid_columns, table, rows, columns, casadi_function=None):
    """Bilinear interpolation of ``table[i, j]`` at (rows, columns), clamped to the grid.

    Parameters
    ----------
    grid_rows, grid_columns
        Strictly increasing 1-D numpy arrays of the breakpoints.
    table
        2-D numpy array of shape (len(grid_rows), len(grid_columns)).
    rows, columns
        Query points (numbers, arrays that broadcast, or CasADi symbols).
    casadi_function
        A ``casadi.interpolant(..., "linear", [grid_rows, grid_columns], table.ravel("F"))``
        built once by the caller; used for symbolic queries.
    """
    rows = clip(rows, grid_rows[0], grid_rows[-1])
    columns = clip(columns, grid_columns[0], grid_columns[-1])
    if is_symbolic(rows, columns):
        return casadi_function(ca.vertcat(rows, columns))
    rows, columns = np.broadcast_arrays(np.asarray(rows, float), np.asarray(columns, float))
    i = np.clip(np.searchsorted(grid_rows, rows, side="right") - 1, 0, len(grid_rows) - 2)
    j = np.clip(np.searchsorted(grid_columns, columns, side="right") - 1, 0, len(grid_columns) - 2)
    u = (rows - grid_rows[i]) / (grid_rows[i + 1] - grid_rows[i])
    v = (columns - grid_columns[j]) / (grid_columns[j + 1] - grid_columns[j])
    return (
        (1 - u) * (1 - v) * table[i, j]
        + u * (1 - v) * table[i + 1, j]
        + (1 - u) * v * table[i, j + 1]
        + u * v * table[i + 1, j + 1]
    )
