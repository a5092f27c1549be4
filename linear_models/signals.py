"""Signal names shared by the linear models, and the named state-space constructor.

Every builder names its states, inputs and outputs; controllers and tests address signals by
these names, never by position. Inputs fall in two groups:

- **control inputs**, what a controller commands: ``yaw_moment`` M_z [N m], ``roll_moment``
  M_φ [N m], ``actuator_force_<corner>`` [N];
- **disturbance inputs**, everything else: ``steer_front`` δ_f [rad] (the driver's),
  ``lateral_acceleration`` a_y [m/s²], ``road_displacement_<corner>`` z_r [m].

:func:`control_inputs` and :func:`disturbance_inputs` split a model's inputs by that rule.
"""

from __future__ import annotations

from collections.abc import Sequence

import control
import numpy as np

__all__ = [
    "CONTROL_INPUTS",
    "control_inputs",
    "disturbance_inputs",
    "named_state_space",
]

CONTROL_INPUTS = ("yaw_moment", "roll_moment", "actuator_force")
"""Base names of control inputs; a per-corner input adds ``_<corner>`` to its base name."""


def _is_control(name: str) -> bool:
    return any(name == base or name.startswith(base + "_") for base in CONTROL_INPUTS)


def control_inputs(model: control.StateSpace) -> tuple[str, ...]:
    """Names of the model's control inputs (what a controller commands), in model order."""
    return tuple(name for name in model.input_labels if _is_control(name))


def disturbance_inputs(model: control.StateSpace) -> tuple[str, ...]:
    """Names of the model's disturbance inputs (steer, road, lateral acceleration)."""
    return tuple(name for name in model.input_labels if not _is_control(name))


def named_state_space(
    a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray, *,
    states: Sequence[str], inputs: Sequence[str], outputs: Sequence[str], name: str,
    dt: float = 0.0,
) -> control.StateSpace:
    """A ``control.StateSpace`` with every signal named; shapes are checked against the names."""
    a, b, c, d = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (a, b, c, d))
    expected = {
        "A": (len(states), len(states)), "B": (len(states), len(inputs)),
        "C": (len(outputs), len(states)), "D": (len(outputs), len(inputs)),
    }
    for label, matrix in zip("ABCD", (a, b, c, d), strict=True):
        if matrix.shape != expected[label]:
            raise ValueError(
                f"{name}: {label} has shape {matrix.shape}, the names need {expected[label]}"
            )
    return control.ss(
        a, b, c, d, dt, states=list(states), inputs=list(inputs), outputs=list(outputs),
        name=name,
    )
