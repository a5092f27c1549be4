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
from vdc.plants import NonlinearBicycle
from vdc.signals import read_signals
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
        self.state = np.array([0.0, 0.0, self.initial_friction])
        self.covariance = np.diag([0.5**2, 0.05**2, self.friction_prior_std**2])
        self._inputs = None

    @property
    def confidence(self) -> float:
        """1 − σ_μ / σ_μ,prior ∈ [0, 1]."""
        return max(0.0, 1.0 - math.sqrt(self.covariance[2, 2]) / self.friction_prior_std)

    def step(self, t, y, r) -> dict[str, float]:
        signals = read_signals(self.reads, y, r)
        speed = signals[self.speed_signal]
        moment = 0.0 if self.yaw_moment_signal is None else signals[self.yaw_moment_signal]
        measured = np.array([signals[self.yaw_rate_signal],
                             signals[self.lateral_acceleration_signal]])
        inputs = np.array([speed, signals[self.steer_signal], moment])
        if speed < self.min_speed:
            self.state[:2] = (0.0, measured[0])
        else:
            if self._inputs is not None:
                self._predict(self._inputs)
            self._update(measured, inputs)
        self._inputs = inputs
        vy = float(self.state[0])
        return {"side_slip_estimate": math.atan2(vy, max(speed, self.min_speed)),
                "vy_estimate": vy, "mu_lateral_estimate": float(self.state[2]),
                "mu_lateral_confidence": self.confidence}

    def _predict(self, inputs: np.ndarray) -> None:
        predicted, jacobian = self._functions["predict"](self.state, inputs)
        jacobian = np.asarray(jacobian)
        self.state = np.asarray(predicted).ravel()
        self.covariance = jacobian @ self.covariance @ jacobian.T + self._Q
        self._bound_friction()

    def _update(self, measured: np.ndarray, inputs: np.ndarray) -> None:
        expected, sensitivity = self._functions["measure"](self.state, inputs)
        H = np.asarray(sensitivity)
        innovation = measured - np.asarray(expected).ravel()
        S = H @ self.covariance @ H.T + self._R
        gain = np.linalg.solve(S, H @ self.covariance).T
        self.state = self.state + gain @ innovation
        keep = np.eye(len(STATES)) - gain @ H
        self.covariance = keep @ self.covariance @ keep.T + gain @ self._R @ gain.T
        self._bound_friction()

    def _bound_friction(self) -> None:
        """μ inside the friction range, its variance no larger than the prior's."""
        self.state[2] = min(max(self.state[2], FRICTION_RANGE[0]), FRICTION_RANGE[1])
        self.covariance[2, 2] = min(self.covariance[2, 2], self.friction_prior_std**2)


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
