"""Checks shared by the optimal-control designs, run before any solver.

- weights given by signal name or as matrices become checked matrices: Q symmetric positive
  semi-definite, R symmetric positive definite, with the shape the names need;
- (A, B) stabilisable and (A, Q) detectable, by the Popov–Belevitch–Hautus (PBH) test on
  each mode that is not asymptotically stable: the mode λ with left eigenvector w is
  uncontrollable when wᴴ B = 0, i.e. when rank [A − λI, B] < n. The PBH test is far better
  conditioned than the rank of the controllability matrix.

Each failure is a :class:`~vdc.errors.ParameterError` naming the matrix and the offending
eigenvalue, so a user learns what is wrong before a Riccati solver returns nonsense.

References
----------
Hespanha, *Linear Systems Theory*, 2nd ed., 2018, ch. 12 and 15 (PBH tests);
Anderson & Moore, *Optimal Control: Linear Quadratic Methods*, 1990, sec. 3.4.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from vdc.errors import ConfigError, ParameterError, did_you_mean

__all__ = [
    "SYMMETRY_TOLERANCE",
    "require_detectable",
    "require_finite_matrix",
    "require_stabilizable",
    "unstable_modes",
    "weight_matrix",
]

SYMMETRY_TOLERANCE = 1e-10
"""Relative asymmetry ‖W − Wᵀ‖ / max(1, ‖W‖) accepted in a weight (rounding of W = MᵀM)."""
DEFINITENESS_TOLERANCE = 1e-12
"""Relative eigenvalue, against the largest, below which a weight counts as zero (or negative)."""
PBH_TOLERANCE = 1e-9
"""Relative smallest singular value of [A − λI, B] below which the mode λ counts as fixed."""
STABILITY_MARGIN = 1e-9
"""A mode is treated as not asymptotically stable when Re λ > −this (|λ| > 1 − this if discrete)."""


def require_finite_matrix(name: str, matrix: object, shape: tuple[int, int]) -> np.ndarray:
    """``matrix`` as a float array of ``shape``, or a ParameterError naming ``name``.

    Parameters
    ----------
    name : str
        The matrix's name, for the message.
    matrix : array_like
        The matrix.
    shape : tuple of int
        Its shape.
    """
    try:
        array = np.atleast_2d(np.asarray(matrix, dtype=float))
    except (TypeError, ValueError) as error:
        raise ParameterError(f"{name} must be a numeric matrix; got {matrix!r:.60}") from error
    if array.shape != shape:
        raise ParameterError(f"{name} must have shape {shape}; got shape {array.shape}")
    if not np.all(np.isfinite(array)):
        raise ParameterError(f"{name} must be finite; it holds NaN or inf")
    return array


def weight_matrix(
    name: str, weights: object, names: Sequence[str], *, definite: bool,
    default: float = 1.0,
) -> np.ndarray:
    """A checked weight matrix for the signals ``names``.

    Parameters
    ----------
    name : str
        ``"Q"``, ``"R"``, ... (used in messages).
    weights : None, mapping, 1-D or 2-D array
        ``None``: ``default`` × identity. A mapping ``{signal name: weight}`` gives a diagonal
        matrix, zero for signals it does not name. A 1-D array is the diagonal, a 2-D array
        the whole matrix.
    names : sequence of str
        The signals the weight is for, in order.
    definite : bool
        True for R (positive definite), False for Q (positive semi-definite).
    default : float
        Diagonal value when ``weights`` is None.
    """
    size = len(names)
    if weights is None:
        matrix = default * np.eye(size)
    elif isinstance(weights, Mapping):
        matrix = np.zeros((size, size))
        for signal, value in weights.items():
            if signal not in names:
                raise ConfigError(
                    f"{name} weights {signal!r}, which is not one of {tuple(names)}."
                    f"{did_you_mean(str(signal), names)}"
                )
            index = list(names).index(signal)
            matrix[index, index] = float(value)
    else:
        array = np.asarray(weights, dtype=float)
        matrix = np.diag(array) if array.ndim == 1 else array
    matrix = require_finite_matrix(f"{name} (for {tuple(names)})", matrix, (size, size))
    scale = max(1.0, float(np.max(np.abs(matrix))))
    if np.max(np.abs(matrix - matrix.T)) > SYMMETRY_TOLERANCE * scale:
        row, column = np.unravel_index(np.argmax(np.abs(matrix - matrix.T)), matrix.shape)
        raise ParameterError(
            f"{name} must be symmetric; {name}[{row},{column}] = {matrix[row, column]:.6g} but "
            f"{name}[{column},{row}] = {matrix[column, row]:.6g}"
        )
    matrix = 0.5 * (matrix + matrix.T)
    eigenvalues, vectors = np.linalg.eigh(matrix)
    smallest = float(eigenvalues[0])
    floor = DEFINITENESS_TOLERANCE * max(float(np.max(np.abs(eigenvalues))), 1e-300)
    if smallest < -floor or (definite and smallest <= floor):
        kind = "positive definite" if definite else "positive semi-definite"
        direction = names[int(np.argmax(np.abs(vectors[:, 0])))]
        raise ParameterError(
            f"{name} must be {kind}; it has the eigenvalue {smallest:.6g} (eigenvector mostly "
            f"along {direction!r})"
        )
    return matrix


def unstable_modes(a: np.ndarray, dt: float) -> list[tuple[complex, np.ndarray]]:
    """Eigenvalues of A that are not asymptotically stable, with their left eigenvectors.

    Parameters
    ----------
    a : numpy.ndarray
        A.
    dt : float
        Sample time [s] (0: continuous time).
    """
    eigenvalues, left = np.linalg.eig(a.T)
    modes = []
    for value, vector in zip(eigenvalues, left.T, strict=True):
        unstable = abs(value) > 1 - STABILITY_MARGIN if dt > 0 else value.real > -STABILITY_MARGIN
        if unstable:
            modes.append((complex(value), vector))
    return modes


def _fixed_modes(a: np.ndarray, b: np.ndarray, dt: float) -> list[complex]:
    scale = np.linalg.norm(np.hstack([a, b]), 2) or 1.0
    fixed = []
    for value, _ in unstable_modes(a, dt):
        pencil = np.hstack([a - value * np.eye(a.shape[0]), b])
        if np.linalg.svd(pencil, compute_uv=False)[-1] < PBH_TOLERANCE * scale:
            fixed.append(value)
    return fixed


def _mode_state(a: np.ndarray, value: complex, states: Sequence[str]) -> str:
    eigenvalues, right = np.linalg.eig(a)
    vector = right[:, int(np.argmin(np.abs(eigenvalues - value)))]
    return states[int(np.argmax(np.abs(vector)))]


def _describe(value: complex) -> str:
    return f"{value.real:.6g}" if abs(value.imag) < 1e-12 else f"{value:.6g}"


def require_stabilizable(
    a: np.ndarray, b: np.ndarray, dt: float, states: Sequence[str], inputs: Sequence[str],
) -> None:
    """ParameterError unless every not-asymptotically-stable mode of A is controllable by B.

    Parameters
    ----------
    a, b : numpy.ndarray
        A and B.
    dt : float
        Sample time [s] (0: continuous time).
    states, inputs : sequence of str
        The names, for the message.
    """
    fixed = _fixed_modes(a, b, dt)
    if fixed:
        value = fixed[0]
        raise ParameterError(
            f"(A, B) is not stabilisable: the mode at eigenvalue {_describe(value)} (mostly "
            f"{_mode_state(a, value, states)!r}) is not asymptotically stable and the inputs "
            f"{tuple(inputs)} cannot move it"
        )


def require_detectable(
    a: np.ndarray, q: np.ndarray, dt: float, states: Sequence[str],
) -> None:
    """ParameterError unless Q weights every not-asymptotically-stable mode of A.

    A mode that Q does not see costs nothing to leave alone, so the optimal gain would not
    stabilise it (and on the imaginary axis the Riccati equation has no stabilising solution).

    Parameters
    ----------
    a : numpy.ndarray
        A.
    q : numpy.ndarray
        Q.
    dt : float
        Sample time [s] (0: continuous time).
    states : sequence of str
        The state names, for the message.
    """
    fixed = _fixed_modes(a.T, q, dt)  # PBH on the dual pair (Aᵀ, Q)
    if fixed:
        value = fixed[0]
        raise ParameterError(
            f"Q puts no weight on the mode at eigenvalue {_describe(value)} (mostly "
            f"{_mode_state(a, value, states)!r}), which is not asymptotically stable; (A, Q) "
            "must be detectable. Weight a state that this mode moves."
        )
