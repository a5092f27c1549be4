"""A linear model run as a sampled controller that publishes its outputs: a reference filter.

The model (any named python-control ``StateSpace``, continuous or discrete, e.g.
:func:`linear_models.reference_yaw_rate`) is discretised with a zero-order hold at the
controller's ``dt`` (continuous models) and stepped once per sample:

    x[k+1] = A_d x[k] + B_d u[k],   y[k] = C x[k] + D u[k]

with u[k] its inputs by name from the plant's outputs, else from ``r`` (the driver's
``steer_front`` comes from the manoeuvre's schedule). Its outputs are **published**: listed
before a state feedback in :func:`vdc.simulate`, the filter hands it ``yaw_rate_reference``
by name, so a design augmented with the reference model closes around the plant as it is.
The state starts at rest (x = 0) on ``reset()``.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import casadi as ca
import control
import numpy as np

from controllers.optimal.state_feedback import signal_value
from linear_models import discretize
from vdc.errors import ConfigError
from vdc.symbolic_law import SymbolicLaw, build_law
from vdc.validation import positive_argument

__all__ = ["LinearFilter"]

TIMING_TOLERANCE = 1e-9
"""Relative mismatch allowed between a discrete model's dt and the controller's."""


@dataclass
class LinearFilter:
    """Publishes the outputs of a linear model driven by named signals (Controller protocol).

    Parameters
    ----------
    model : control.StateSpace or an object with a ``model`` StateSpace
        Named model (a :class:`linear_models.ReferenceModel` is taken by its ``model``, and
        its output and state are held within its ``bound``: k μ g / v_x for the yaw rate).
    dt : float
        Sample time [s]; a discrete model must have this sample time.
    signal_units : mapping, optional
        Units of published outputs that the signal table does not know (a filter's states).
    """

    model: object
    dt: float = 0.01
    signal_units: dict[str, str] = field(default_factory=dict)
    output_names: tuple[str, ...] = field(init=False, default=())
    published_names: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        positive_argument("dt", self.dt, "s")
        model = getattr(self.model, "model", self.model)
        if not isinstance(model, control.StateSpace):
            raise TypeError(f"model must be a control.StateSpace (or carry one as .model); "
                            f"got {type(self.model).__name__}")
        if model.dt == 0:
            model = discretize(model, self.dt)
        elif model.dt is True or abs(model.dt - self.dt) > TIMING_TOLERANCE * self.dt:
            raise ConfigError(f"the discrete model has dt = {model.dt!r}; the filter samples at "
                              f"dt = {self.dt} s")
        self._a, self._b, self._c, self._d = (np.asarray(m, float) for m in
                                              (model.A, model.B, model.C, model.D))
        self._inputs = tuple(model.input_labels)
        self.published_names = tuple(model.output_labels)
        clash = set(self.published_names) & set(self._inputs)
        if clash:
            raise ConfigError(f"the model's outputs {sorted(clash)} are also its inputs")
        # a reference model (linear_models.ReferenceModel) keeps the bound the road puts on
        # it: its one state is its output, both held within ±bound (as ESC's own reference)
        self._bound = float(getattr(self.model, "bound", np.inf))
        self._state_bound = self._bound if self._a.shape[0] == 1 else np.inf
        self.reset()

    def reset(self) -> None:
        """State at rest."""
        self._state = np.zeros(self._a.shape[0])

    def step(self, t, y, r) -> dict[str, float]:
        """Publish y[k] = C x[k] + D u[k], then advance the state to k + 1 (a reference
        model's state and output within its bound)."""
        u = np.array([signal_value(name, y, r) for name in self._inputs])
        outputs = np.clip(self._c @ self._state + self._d @ u, -self._bound, self._bound)
        self._state = np.clip(self._a @ self._state + self._b @ u, -self._state_bound,
                              self._state_bound)
        return dict(zip(self.published_names, map(float, outputs), strict=True))

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw:
        """The sample as a :class:`~vdc.symbolic_law.SymbolicLaw` (memory: the model's
        state; an input the plant measures is read from ``y``, any other from ``r``).

        Parameters
        ----------
        measured : tuple of str
            The signals the plant measures (read from ``y``; any other from ``r``).
        """
        reads = tuple(n for n in self._inputs if n in measured)
        given = {n: None for n in self._inputs if n not in measured}

        def clip(value, bound):
            return value if not np.isfinite(bound) else ca.fmin(ca.fmax(value, -bound), bound)

        def body(memory, y, r):
            u = ca.vertcat(*(y[n] if n in y else r[n] for n in self._inputs))
            outputs = clip(ca.mtimes(ca.DM(self._c), memory) + ca.mtimes(ca.DM(self._d), u),
                           self._bound)
            state = clip(ca.mtimes(ca.DM(self._a), memory) + ca.mtimes(ca.DM(self._b), u),
                         self._state_bound)
            return ca.vertsplit(state), {n: outputs[i] for i, n in
                                         enumerate(self.published_names)}

        return build_law(self, measured, reads, given, np.zeros(self._a.shape[0]), body)
