"""Side slip and road friction by an extended Kalman filter on the nonlinear bicycle model.

The filter's model is the plant library's own :class:`~vdc.plants.NonlinearBicycle`: its
CasADi equations, stepped by its RK4 step function, give the prediction, and CasADi
differentiates them for the Jacobians (nothing of the physics is written again here). The
state is z = (v_y, r, μ) with μ a random walk; v_x comes from the speed estimate, the steer
from the steering-angle sensor and the yaw moment of the brakes from ESC's request, all held
over the sample:

    z⁻ = f(z, v_x, δ, M_z),  P⁻ = F P Fᵀ + Q dt                       (F = ∂f/∂z)
    K = P⁻ Hᵀ (H P⁻ Hᵀ + R)⁻¹,  z = z⁻ + K (y − h(z⁻)),  P = (I − K H) P⁻ (I − K H)ᵀ + K R Kᵀ

with the measurements y = (r, a_y) of the IMU and h their model values (H = ∂h/∂z). The
friction is observable only where the tyres saturate (∂a_y/∂μ ≠ 0): in the linear range its
variance grows with the random walk, capped at the prior's, and its confidence,
c = 1 − σ_μ / σ_μ,prior, falls to 0. R includes the model's mismatch (static axle loads, no
combined slip), not only the sensors' noise. Below ``min_speed`` the filter holds v_y = 0.

References: Simon, *Optimal State Estimation*, Wiley 2006 (ch. 13: the EKF; the Joseph form);
van Zanten 2000 (ESC's side-slip observer); Ray 1997 (friction by EKF on a vehicle model).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import casadi as ca
import numpy as np

from controllers.slip.friction_estimation import FRICTION_RANGE
from vdc import backend as bk
from vdc.plants import NonlinearBicycle
from vdc.signals import read_signals
from vdc.symbolic_law import SymbolicLaw, build_reading_law
from vdc.validation import instance_argument, positive_argument

__all__ = ["SideSlipEKF"]

STATES = ("vy", "yaw_rate", "mu")
"""The filter's state z, in order."""


@dataclass
class SideSlipEKF:
    """Publishes ``side_slip_estimate`` [rad], ``vy_estimate`` [m/s], ``mu_lateral_estimate``
    and ``mu_lateral_confidence`` [-] (Controller protocol: drives no plant input).

    Parameters
    ----------
    model : NonlinearBicycle
        The filter's model: the plant's vehicle and tyre (``NonlinearBicycle(vehicle=car.vehicle,
        tire=car.tire)`` for a :class:`~vdc.plants.PlanarVehicle`).
    yaw_rate_noise, lateral_acceleration_noise : float
        Measurement standard deviations [rad/s], [m/s²] (sensor and model mismatch).
    lateral_velocity_process, yaw_rate_process, friction_process : float
        Process noise densities [m/s/√s], [rad/s/√s], [1/√s].
    initial_friction, friction_prior_std : float
        μ before any excitation, and its standard deviation.
    min_speed : float
        [m/s] below which v_y is held at 0.
    yaw_rate_signal, lateral_acceleration_signal, steer_signal, speed_signal : str
        The signals read (IMU readings, steering-angle reading, speed estimate).
    yaw_moment_signal : str or None
        ESC's requested yaw moment [N m] (read at its previous sample), None for none.
    dt : float
        Sample time [s].
    output_names : tuple of str
        The plant inputs it drives (none).
    published_names : tuple of str
        The signals it publishes.

    """

    model: NonlinearBicycle = field(default_factory=NonlinearBicycle)
    yaw_rate_noise: float = 0.01
    lateral_acceleration_noise: float = 0.4
    lateral_velocity_process: float = 0.5
    yaw_rate_process: float = 0.2
    friction_process: float = 0.3
    initial_friction: float = 1.0
    friction_prior_std: float = 0.4
    min_speed: float = 5.0
    yaw_rate_signal: str = "yaw_rate_measured"
    lateral_acceleration_signal: str = "lateral_acceleration_measured"
    steer_signal: str = "steer_front_measured"
    speed_signal: str = "vx_estimate"
    yaw_moment_signal: str | None = "yaw_moment_command"
    dt: float = 0.01
    output_names: tuple[str, ...] = ()
    published_names: tuple[str, ...] = ("side_slip_estimate", "vy_estimate",
                                        "mu_lateral_estimate", "mu_lateral_confidence")
    signal_units = {"mu_lateral_estimate": "-", "mu_lateral_confidence": "-"}

    def __post_init__(self) -> None:
        instance_argument("model", self.model, NonlinearBicycle)
        for name in ("yaw_rate_noise", "lateral_acceleration_noise", "lateral_velocity_process",
                     "yaw_rate_process", "friction_process", "friction_prior_std", "min_speed",
                     "initial_friction"):
            positive_argument(name, getattr(self, name))
        positive_argument("dt", self.dt, "s")
        self.reads = (self.yaw_rate_signal, self.lateral_acceleration_signal, self.steer_signal,
                      self.speed_signal,
                      *(() if self.yaw_moment_signal is None else (self.yaw_moment_signal,)))
        self._functions = _filter_functions(self.model, self.dt)
        self._Q = np.diag(np.square([self.lateral_velocity_process, self.yaw_rate_process,
                                     self.friction_process])) * self.dt
        self._R = np.diag(np.square([self.yaw_rate_noise, self.lateral_acceleration_noise]))
        self.reset()

    def reset(self) -> None:
        """Straight ahead at the prior friction, nothing sampled yet."""
        self._memory = self._memory_at_reset()

    def _memory_at_reset(self) -> list[float]:
        covariance = np.diag([0.5**2, 0.05**2, self.friction_prior_std**2])
        return [0.0, 0.0, 0.0, 0.0, float(self.initial_friction),
                *map(float, covariance.ravel()), 0.0, 0.0, 0.0]

    @property
    def state(self) -> np.ndarray:
        """z = (v_y [m/s], r [rad/s], μ [-])."""
        return np.array(self._memory[2:5], dtype=float)

    @property
    def covariance(self) -> np.ndarray:
        """P (3 × 3)."""
        return np.array(self._memory[5:14], dtype=float).reshape(3, 3)

    @property
    def confidence(self) -> float:
        """1 − σ_μ / σ_μ,prior ∈ [0, 1]."""
        return max(0.0, 1.0 - math.sqrt(self.covariance[2, 2]) / self.friction_prior_std)

    def step(self, t, y, r) -> dict[str, float]:
        """One sample: :meth:`_sample` on numbers (the body the fused loop runs on symbols)."""
        self._memory, values = self._sample(self._memory, read_signals(self.reads, y, r))
        return {name: float(value) for name, value in values.items()}

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw:
        """The sample as a :class:`~vdc.symbolic_law.SymbolicLaw`: the same body as
        :meth:`step`, on symbols (the model's step and Jacobians inlined).

        Parameters
        ----------
        measured : tuple of str
            The plant's output names.
        """
        return build_reading_law(self, measured, np.array(self._memory_at_reset()), self._sample)

    def _sample(self, memory, signals):
        """One sample on numbers or symbols: (the next memory, the published estimates).

        Memory: [sampled before, (unused), z (3), P (3 × 3, by rows), the inputs p of the
        last sample (v_x, δ, M_z)]. Below ``min_speed``: v_y = 0 and r the measured yaw
        rate, P kept; else the prediction from the last sample's inputs (none at the first)
        and the update with this sample's measurements."""
        speed = signals[self.speed_signal]
        moment = 0.0 if self.yaw_moment_signal is None else signals[self.yaw_moment_signal]
        measured = [signals[self.yaw_rate_signal], signals[self.lateral_acceleration_signal]]
        inputs = [speed, signals[self.steer_signal], moment]
        sampled, state = memory[0], [memory[2 + i] for i in range(3)]
        covariance = _matrix([memory[5 + i] for i in range(9)], 3)
        last_inputs = [memory[14 + i] for i in range(3)]
        predicted, predicted_covariance = self._predict(state, covariance, last_inputs)
        state_p = [bk.where(sampled, a, b) for a, b in zip(predicted, state, strict=True)]
        covariance_p = [[bk.where(sampled, a, b) for a, b in zip(row_a, row_b, strict=True)]
                        for row_a, row_b in zip(predicted_covariance, covariance, strict=True)]
        updated, updated_covariance = self._update(state_p, covariance_p, measured, inputs)
        slow = speed < self.min_speed
        state_next = [bk.where(slow, 0.0, updated[0]), bk.where(slow, measured[0], updated[1]),
                      bk.where(slow, state[2], updated[2])]
        covariance_next = [[bk.where(slow, covariance[i][j], updated_covariance[i][j])
                            for j in range(3)] for i in range(3)]
        vy = state_next[0]
        spread = bk.sqrt(covariance_next[2][2]) / self.friction_prior_std
        values = {"side_slip_estimate": bk.arctan2(vy, bk.maximum(speed, self.min_speed)),
                  "vy_estimate": vy, "mu_lateral_estimate": state_next[2],
                  "mu_lateral_confidence": bk.maximum(0.0, 1.0 - spread)}
        return [1.0, 0.0, *state_next, *(v for row in covariance_next for v in row),
                *inputs], values

    def _predict(self, state, covariance, inputs):
        """z⁻ = f(z, p) and P⁻ = F P Fᵀ + Q dt, the friction bounded."""
        predicted, jacobian = self._functions["predict"](_vector(state), _vector(inputs))
        predicted, jacobian = _entries(predicted, 3), _matrix(_entries(jacobian.T, 9), 3)
        covariance = _add(_product(_product(jacobian, covariance), _transpose(jacobian)),
                          self._Q.tolist())
        return self._bound_friction(predicted, covariance)

    def _update(self, state, covariance, measured, inputs):
        """The Kalman update with y = (r, a_y) (the Joseph form), the friction bounded."""
        expected, sensitivity = self._functions["measure"](_vector(state), _vector(inputs))
        expected, H = _entries(expected, 2), _matrix(_entries(sensitivity.T, 6), 3)
        innovation = [m - e for m, e in zip(measured, expected, strict=True)]
        spread = _product(H, covariance)  # H P (2 × 3)
        S = _add(_product(spread, _transpose(H)), self._R.tolist())
        inverse = _inverse_2x2(S)
        gain = _transpose(_product(inverse, spread))  # K = P Hᵀ S⁻¹ (3 × 2), S symmetric
        state = [z + gain[i][0] * innovation[0] + gain[i][1] * innovation[1]
                 for i, z in enumerate(state)]
        keep = _add(_identity(3), [[-v for v in row] for row in _product(gain, H)])
        covariance = _add(_product(_product(keep, covariance), _transpose(keep)),
                          _product(_product(gain, self._R.tolist()), _transpose(gain)))
        return self._bound_friction(state, covariance)

    def _bound_friction(self, state, covariance):
        """μ inside the friction range, its variance no larger than the prior's."""
        state = [state[0], state[1], bk.clip(state[2], *FRICTION_RANGE)]
        covariance = [list(row) for row in covariance]
        covariance[2][2] = bk.minimum(covariance[2][2], self.friction_prior_std**2)
        return state, covariance


def _vector(values):
    """A CasADi column of ``values`` (numbers or symbols), for the filter's functions."""
    return ca.vertcat(*values) if bk.is_symbolic(*values) else np.array(values, dtype=float)


def _entries(value, count: int) -> list:
    """The ``count`` entries of a function's result, column-major (floats for numbers)."""
    if isinstance(value, ca.SX):
        return [value[i] for i in range(count)]
    return [float(v) for v in np.array(value).ravel(order="F")[:count]]


def _matrix(entries, columns: int) -> list[list]:
    """Row-major ``entries`` as rows of ``columns``."""
    return [list(entries[i:i + columns]) for i in range(0, len(entries), columns)]


def _transpose(a):
    return [list(column) for column in zip(*a, strict=True)]


def _product(a, b):
    """The matrix product of two lists of rows, summed left to right (the same order on
    numbers and on symbols)."""
    columns = _transpose(b)
    result = []
    for row in a:
        entries = []
        for column in columns:
            total = row[0] * column[0]
            for x, w in zip(row[1:], column[1:], strict=True):
                total = total + x * w
            entries.append(total)
        result.append(entries)
    return result


def _add(a, b):
    return [[x + w for x, w in zip(ra, rb, strict=True)] for ra, rb in zip(a, b, strict=True)]


def _identity(size: int):
    return [[1.0 if i == j else 0.0 for j in range(size)] for i in range(size)]


def _inverse_2x2(a):
    """[[a, b], [c, d]]⁻¹ = [[d, −b], [−c, a]] / (a d − b c)."""
    determinant = a[0][0] * a[1][1] - a[0][1] * a[1][0]
    return [[a[1][1] / determinant, -a[0][1] / determinant],
            [-a[1][0] / determinant, a[0][0] / determinant]]


def _filter_functions(model: NonlinearBicycle, dt: float) -> dict[str, ca.Function]:
    """CasADi functions of the filter from the model's own step and outputs:
    predict (z, p) → (z⁻, ∂z⁻/∂z) and measure (z, p) → (h, ∂h/∂z), p = (v_x, δ, M_z)."""
    z, p = ca.SX.sym("z", len(STATES)), ca.SX.sym("p", 3)
    values = {"vx": p[0], "vy": z[0], "yaw_rate": z[1]}
    x = ca.vertcat(*(values.get(name, 0.0) for name in model.state_names))
    given = {"steer_front": p[1], "yaw_moment": p[2], "longitudinal_force": 0.0, "mu": z[2]}
    u = ca.vertcat(*(given[name] for name in model.input_names))
    x_next, y = model.step_function(dt)(x, u)
    rows = [model.state_names.index(name) for name in ("vy", "yaw_rate")]
    predicted = ca.vertcat(x_next[rows[0]], x_next[rows[1]], z[2])
    outputs = [model.output_names.index(name) for name in ("yaw_rate", "lateral_acceleration")]
    measured = ca.vertcat(y[outputs[0]], y[outputs[1]])
    return {"predict": ca.Function("ekf_predict", [z, p],
                                   [predicted, ca.densify(ca.jacobian(predicted, z))]),
            "measure": ca.Function("ekf_measure", [z, p],
                                   [measured, ca.densify(ca.jacobian(measured, z))])}
