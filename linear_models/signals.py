"""Signal names and roles of the linear models, and the named state-space constructor.

Every builder names its states, inputs and outputs; controllers and tests address signals by
these names, never by position. Every builder also **declares the role** of each input where
it builds the model (:data:`vdc.conventions.SIGNAL_ROLES`):

- **control inputs**, what a controller commands: ``yaw_moment`` M_z [N m], ``roll_moment``
  M_φ [N m], ``actuator_force_<corner>`` [N], ``steer_rear`` δ_r [rad] of the bicycle with
  rear steer, ``steer_front`` of the path-error model (the lane keeper steers);
- **measured disturbances**, what acts but is not commanded: the driver's ``steer_front``
  δ_f [rad], ``lateral_acceleration`` a_y [m/s²], ``road_displacement_<corner>`` z_r [m],
  ``path_curvature`` [1/m].

The roles travel with the model as its ``input_roles`` attribute through the builders'
transformations (:func:`linear_models.augment_with_reference`, :func:`linear_models.discretize`);
:func:`control_inputs` and :func:`disturbance_inputs` read them. A model built elsewhere (plain
python-control) declares nothing: then every input counts as a control input, and a design
that should leave one out says so with ``inputs=``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import control
import numpy as np

from vdc.conventions import CONTROL_INPUT, MEASURED_DISTURBANCE, SIGNAL_ROLES
from vdc.errors import ConfigError

__all__ = [
    "ROLES_ATTRIBUTE",
    "control_inputs",
    "disturbance_inputs",
    "input_roles",
    "named_state_space",
    "with_input_roles",
]

ROLES_ATTRIBUTE = "input_roles"
"""Attribute of a ``control.StateSpace`` that holds input name → role (a plant's linearisation
sets the same attribute)."""


def input_roles(model: control.StateSpace) -> dict[str, str] | None:
    """Input name → role as the model declares it; ``None`` for a model that declares none.

    Parameters
    ----------
    model : control.StateSpace
        The model.
    """
    roles = getattr(model, ROLES_ATTRIBUTE, None)
    return None if roles is None else dict(roles)


def with_input_roles(model: control.StateSpace,
                     roles: Mapping[str, str] | None) -> control.StateSpace:
    """``model`` with ``roles`` declared (checked: one known role for every input).

    Parameters
    ----------
    model : control.StateSpace
        The model.
    roles : mapping of str to str or None
        Input name → role (:data:`vdc.conventions.SIGNAL_ROLES`).
    """
    if roles is None:
        return model
    labels = tuple(model.input_labels)
    if set(roles) != set(labels):
        raise ConfigError(f"{model.name}: roles are declared for {sorted(roles)}, the inputs are "
                          f"{list(labels)}")
    for name, role in roles.items():
        if role not in SIGNAL_ROLES:
            raise ConfigError(f"{model.name}: input {name!r} has role {role!r}; roles are "
                              f"{SIGNAL_ROLES}")
    setattr(model, ROLES_ATTRIBUTE, {name: roles[name] for name in labels})
    return model


def control_inputs(model: control.StateSpace) -> tuple[str, ...]:
    """Names of the model's control inputs (what a controller commands), in model order.

    Every input when the model declares no roles.

    Parameters
    ----------
    model : control.StateSpace
        The model.
    """
    roles = input_roles(model)
    if roles is None:
        return tuple(model.input_labels)
    return tuple(name for name in model.input_labels if roles[name] == CONTROL_INPUT)


def disturbance_inputs(model: control.StateSpace) -> tuple[str, ...]:
    """Names of the model's inputs that are not commanded (disturbances and parameters).

    Parameters
    ----------
    model : control.StateSpace
        The model.
    """
    controls = control_inputs(model)
    return tuple(name for name in model.input_labels if name not in controls)


def named_state_space(
    a: np.ndarray, b: np.ndarray, c: np.ndarray, d: np.ndarray, *,
    states: Sequence[str], inputs: Sequence[str], outputs: Sequence[str], name: str,
    controls: Sequence[str], dt: float = 0.0,
) -> control.StateSpace:
    """A ``control.StateSpace`` with every signal named and every input's role declared.

    ``controls``: the inputs a controller commands; every other input is a measured
    disturbance. Shapes are checked against the names.

    Parameters
    ----------
    a, b, c, d : numpy.ndarray
        The matrices.
    states, inputs, outputs : sequence of str
        The signals' names.
    name : str
        The model's name.
    controls : sequence of str
        The inputs a controller commands.
    dt : float
        Sample time [s] (0: continuous time).
    """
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
    unknown = [c for c in controls if c not in inputs]
    if unknown:
        raise ConfigError(f"{name}: control inputs {unknown} are not inputs {list(inputs)}")
    model = control.ss(
        a, b, c, d, dt, states=list(states), inputs=list(inputs), outputs=list(outputs),
        name=name,
    )
    roles = {n: CONTROL_INPUT if n in controls else MEASURED_DISTURBANCE for n in inputs}
    return with_input_roles(model, roles)
