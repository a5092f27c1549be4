"""Upper level of ESC: the corrective yaw moment M_z [N m] that makes r follow r_d.

Three laws with one interface: ``reset()`` (forget everything), ``start()`` (a new
intervention begins: integrals and rate memories to zero) and ``moment(signals) -> M_z``,
where ``signals``
holds ``vx``, ``vy``, ``yaw_rate``, ``side_slip``, ``steer_front`` and the
bounded ``yaw_rate_reference`` (see :class:`controllers.yaw.esc.ESC`):

- :class:`LQRYawMoment`: gain-scheduled LQR on the bicycle model augmented with the reference
  filter and the integral of the yaw-rate error (:func:`linear_models.augment_with_reference`);
  states (v_y, r, r_d, ∫(r − r_d)), designed on a grid of speeds;
- :class:`controllers.yaw.yaw_moment_mpc.MPCYawMoment`: linear MPC on the same augmented model
  (its own file);
- :class:`SlidingModeYawMoment`: s = r − r_d and the reaching law

      M_z = I_z (ṙ_d − η sat(s / φ)),

  so that ṡ = f(v_y, r, δ) − η sat(s/φ), f the car's own yaw acceleration, treated as the
  bounded uncertainty η must dominate (Slotine & Li 1991, ch. 7). The textbook equivalent
  control also cancels f with the linear bicycle model (Rajamani 2012, sec. 8.7); with
  saturated tyres that model overstates the restoring moment, and in the FMVSS 126 series
  the car then spun from 4.5 A on (measured while building this law), so it is left out.

All clip |M_z| to ``max_moment``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from controllers.optimal.gain_schedule import GainSchedule, scheduled_lqr
from controllers.optimal.state_feedback import StateFeedback
from linear_models import augment_with_reference, bicycle, reference_yaw_rate
from linear_models.reference import DEFAULT_TIME_CONSTANT
from vdc import backend as bk
from vdc.errors import ConfigError, did_you_mean
from vdc.params import VehicleParams
from vdc.validation import instance_argument, positive_argument

__all__ = [
    "DEFAULT_MOMENT_WEIGHT", "DEFAULT_SPEEDS", "DEFAULT_TRACKING_WEIGHTS", "LQRYawMoment",
    "SlidingModeYawMoment", "TrackingLawSettings", "tracking_weights", "yaw_tracking_model",
]

DEFAULT_SPEEDS = (10.0, 15.0, 20.0, 25.0, 30.0, 40.0)
"""[m/s] Design grid of the gain schedule (36 to 144 km/h)."""
DEFAULT_MAX_MOMENT = 6000.0
"""[N m] Largest corrective yaw moment requested: about what braking one front wheel at
μ = 1 gives on a mid-size car (4 kN × 0.78 m ≈ 3 kN m per wheel, two wheels of a side)."""


TRACKING_STATES = ("vy", "yaw_rate", "yaw_rate_reference",
                   "yaw_rate_error_integral")
"""States of :func:`yaw_tracking_model`, in its order."""
DEFAULT_TRACKING_WEIGHTS = MappingProxyType(
    {"vy": 1.0, "yaw_rate_error_integral": 30.0})
"""Q of the LQR and MPC laws: v_y [1/(m/s)²] (it damps the side slip) and ∫(r − r_d)
[1/rad²]; with R = 1e-8 /(N m)² these pass the FMVSS 126 series with margin (tests)."""
DEFAULT_MOMENT_WEIGHT = 1e-8
"""R on M_z [1/(N m)²]."""


def yaw_tracking_model(vehicle: VehicleParams, vx: float, tau: float = DEFAULT_TIME_CONSTANT):
    """Bicycle model + yaw-rate reference + error integral at speed ``vx`` [m/s].

    Parameters
    ----------
    vehicle : VehicleParams
        The design vehicle.
    vx : float
        Speed [m/s].
    tau : float
        Time constant of the reference filter [s].
    """
    return augment_with_reference(bicycle(vehicle, vx), reference_yaw_rate(vehicle, vx, tau))


@dataclass
class TrackingLawSettings:
    """What the LQR and MPC laws share: the yaw-tracking model and its weights.

    Parameters
    ----------
    vehicle : VehicleParams
        Parameters of the bicycle model (use ``PlanarVehicle.bicycle_parameters()``).
    dt : float
        Sample time [s] (the integral is advanced, and the MPC steps, at this rate).
    state_weights : mapping
        Q by state name of :func:`yaw_tracking_model` (``yaw_rate_error`` weights
        (r − r_d)²); see :func:`tracking_weights`.
    moment_weight : float
        R on M_z [1/(N m)²].
    speeds : sequence of float
        Design grid [m/s].
    max_moment : float
        |M_z| limit [N m].
    tau : float
        Time constant of the reference filter [s].
    """

    vehicle: VehicleParams
    dt: float = 0.01
    state_weights: Mapping[str, float] = field(
        default_factory=lambda: dict(DEFAULT_TRACKING_WEIGHTS))
    moment_weight: float = DEFAULT_MOMENT_WEIGHT
    speeds: Sequence[float] = DEFAULT_SPEEDS
    max_moment: float = DEFAULT_MAX_MOMENT
    tau: float = DEFAULT_TIME_CONSTANT


@dataclass
class LQRYawMoment(TrackingLawSettings):
    """Gain-scheduled LQR yaw-moment law (parameters: :class:`TrackingLawSettings`)."""

    schedule: GainSchedule = field(init=False)

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        positive_argument("max_moment", self.max_moment, "N m")
        self.schedule = scheduled_lqr(
            lambda v: yaw_tracking_model(self.vehicle, v, self.tau), self.speeds,
            tracking_weights(self.state_weights), {"yaw_moment": self.moment_weight})
        self._feedback = StateFeedback(
            self.schedule, self.dt, limits={"yaw_moment": (-self.max_moment, self.max_moment)})

    def reset(self) -> None:
        self.start()

    def start(self) -> None:
        self._feedback.reset()

    def moment(self, signals: Mapping[str, float]) -> float:
        return self._feedback.step(0.0, signals, {})["yaw_moment"]

    @property
    def symbolic_memory(self) -> np.ndarray:
        """The memory of :meth:`symbolic_moment` at ``start()``: the feedback's states
        (only the error integral moves)."""
        return np.zeros(len(self.schedule.state_names))

    def symbolic_moment(self, memory, signals: Mapping):
        """(next memory, M_z [N m]) of one sample on CasADi symbols, as :meth:`moment`.

        Parameters
        ----------
        memory : casadi.SX
            The law's memory (:attr:`symbolic_memory` at the start).
        signals : mapping
            The ESC signals on symbols, by name.
        """
        next_memory, command = self._feedback.sample(memory, signals, {})
        return next_memory, command["yaw_moment"]


def tracking_weights(weights: Mapping[str, float]) -> np.ndarray:
    """Q on the states of :func:`yaw_tracking_model` from weights by name.

    Names are the model's states, plus ``yaw_rate_error``, which weights (r − r_d)².

    Parameters
    ----------
    weights : mapping of str to float
        Weight by state name.
    """
    weights = dict(weights)
    error = float(weights.pop("yaw_rate_error", 0.0))
    valid = (*TRACKING_STATES, "yaw_rate_error")
    q = np.zeros((len(TRACKING_STATES), len(TRACKING_STATES)))
    for name, value in weights.items():
        if name not in TRACKING_STATES:
            raise ConfigError(f"state_weights names {name!r}, not one of {valid}."
                              f"{did_you_mean(str(name), valid)}")
        index = TRACKING_STATES.index(name)
        q[index, index] = float(value)
    difference = np.array([0.0, 1.0, -1.0, 0.0])  # r − r_d
    return q + error * np.outer(difference, difference)


@dataclass
class SlidingModeYawMoment:
    """Sliding-mode yaw-moment law on s = r − r_d with a boundary layer.

    Parameters
    ----------
    vehicle : VehicleParams
    dt : float
        Sample time [s] (ṙ_d by a backward difference).
    reaching_rate : float
        η [rad/s²] (I_z η is the largest moment the switching term asks for).
    boundary_layer : float
        φ [rad/s].
    max_moment : float
        |M_z| limit [N m].
    """

    vehicle: VehicleParams
    dt: float = 0.01
    reaching_rate: float = 3.0
    boundary_layer: float = 0.05
    max_moment: float = DEFAULT_MAX_MOMENT

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        for name in ("dt", "reaching_rate", "boundary_layer", "max_moment"):
            positive_argument(name, getattr(self, name))
        self.reset()

    def reset(self) -> None:
        self.start()

    def start(self) -> None:
        self._previous_reference = None

    def moment(self, signals: Mapping[str, float]) -> float:
        reference = signals["yaw_rate_reference"]
        previous = reference if self._previous_reference is None else self._previous_reference
        self._previous_reference = reference
        return float(self._moment(signals, previous))

    def _moment(self, signals: Mapping, previous):
        """M_z = I_z (ṙ_d − η sat(s/φ)), clipped; on numbers or CasADi symbols."""
        reference = signals["yaw_rate_reference"]
        surface = signals["yaw_rate"] - reference
        switching = self.reaching_rate * bk.clip(surface / self.boundary_layer, -1, 1)
        moment = self.vehicle.yaw_inertia * ((reference - previous) / self.dt - switching)
        return bk.clip(moment, -self.max_moment, self.max_moment)

    @property
    def symbolic_memory(self) -> np.ndarray:
        """[sampled since start(), the last r_d [rad/s]]."""
        return np.zeros(2)

    def symbolic_moment(self, memory, signals: Mapping):
        """(next memory, M_z [N m]) of one sample on CasADi symbols, as :meth:`moment`.

        Parameters
        ----------
        memory : casadi.SX
            The law's memory (:attr:`symbolic_memory` at the start).
        signals : mapping
            The ESC signals on symbols, by name.
        """
        reference = signals["yaw_rate_reference"]
        previous = bk.where(memory[0], memory[1], reference)
        return [1.0, reference], self._moment(signals, previous)
