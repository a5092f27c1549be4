"""Independent numerical checks on linear models shared by the linear-model tests."""

from __future__ import annotations

from collections.abc import Sequence

import control
import numpy as np

PBH_TOLERANCE = 1e-9
"""Relative smallest singular value of [A − λI, B] below which λ counts as uncontrollable."""


def uncontrollable_eigenvalues(model: control.StateSpace, inputs: Sequence[str]) -> np.ndarray:
    """Eigenvalues λ of A where the PBH test rank [A − λI, B] < n fails for the named inputs.

    The Popov–Belevitch–Hautus test is far better conditioned than the rank of the
    controllability matrix for stiff ride models (entries from 1 to 10⁴).
    """
    a = np.asarray(model.A, dtype=float)
    columns = [list(model.input_labels).index(name) for name in inputs]
    b = np.asarray(model.B, dtype=float)[:, columns]
    scale = np.linalg.norm(np.hstack([a, b]), 2)
    failing = []
    for eigenvalue in np.linalg.eigvals(a):
        pencil = np.hstack([a - eigenvalue * np.eye(a.shape[0]), b])
        if np.linalg.svd(pencil, compute_uv=False)[-1] < PBH_TOLERANCE * scale:
            failing.append(eigenvalue)
    return np.array(failing)


def frequency_response(
    model: control.StateSpace, output: str, input_: str, frequencies_hz: np.ndarray
) -> np.ndarray:
    """Complex response C (jωI − A)⁻¹ B + D of one named channel, computed with numpy."""
    row = list(model.output_labels).index(output)
    column = list(model.input_labels).index(input_)
    a, b = np.asarray(model.A), np.asarray(model.B)[:, column]
    c, d = np.asarray(model.C)[row], np.asarray(model.D)[row, column]
    identity = np.eye(a.shape[0])
    return np.array([
        c @ np.linalg.solve(2j * np.pi * f * identity - a, b) + d for f in frequencies_hz
    ])
