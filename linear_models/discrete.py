"""Zero-order-hold discretisation that keeps every signal name."""

from __future__ import annotations

import control

from linear_models.signals import input_roles, with_input_roles
from vdc.errors import ConfigError
from vdc.validation import positive_argument

__all__ = ["discretize"]


def discretize(model: control.StateSpace, dt: float) -> control.StateSpace:
    """Discretise a continuous model with a zero-order hold on its inputs.

    Parameters
    ----------
    model : control.StateSpace
        Continuous (``dt = 0``) model with named signals.
    dt : float
        Sample time [s] > 0.

    Returns
    -------
    control.StateSpace
        x[k+1] = A_d x[k] + B_d u[k], A_d = e^{A dt}, B_d = ∫₀^dt e^{A s} ds B; the same state,
        input and output names, the same model name, and ``dt`` set.
    """
    if not isinstance(model, control.StateSpace):
        raise TypeError(f"model must be a control.StateSpace; got {type(model).__name__}")
    sample_time = positive_argument("dt", dt, "s")
    if model.dt != 0:
        raise ConfigError(f"model must be continuous (dt = 0) to discretize; got dt = {model.dt!r}")
    discrete = control.c2d(model, sample_time, method="zoh", name=model.name)
    return with_input_roles(discrete, input_roles(model))
