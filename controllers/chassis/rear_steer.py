"""Active rear-wheel steering: a zero-side-slip feed-forward and an LQR feedback, both
scheduled over the forward speed.

The steady turn of the linear bicycle with rear steer δ_r (axle cornering stiffnesses C_f,
C_r; Abe, *Vehicle Handling Dynamics*, 2nd ed., 2015, sec. 8.2; Rajamani 2012, sec. 2.3):

    r_ss = v_x (δ_f − δ_r) / (L + K v_x²),       K = (m / L)(l_r / C_f − l_f / C_r)
    β_ss = G_β δ_f + (1 − G_β) δ_r,              G_β = (l_r − l_f m v_x² / (L C_r)) / (L + K v_x²)

(G_β the passive side-slip gain, :func:`vdc.cornering.side_slip_gain`). So β_ss = 0 for

    δ_r = k(v_x) δ_f,   k = −G_β / (1 − G_β)
                          = −(l_r − m l_f v_x² / (L C_r)) / (l_f + m l_r v_x² / (L C_f)),

counter-phase (k < 0) below v_0 = √(l_r L C_r / (l_f m)), where G_β changes sign, in phase
above (:func:`zero_side_slip_ratio`). The yaw rate depends on δ_f − δ_r alone, so rear steer
that cancels β changes the steady yaw-rate gain by the factor 1 − k: at 80 km/h on the mid-size
sedan k = 0.32 and the gain falls by 32 %. No rear steer alone can do better: keeping that gain
within 10 % limits |k| to 0.1, which leaves β_ss at (G_β + 0.1 (1 − G_β)) / G_β of the passive
car's (69 % for the sedan). With ``front_overlay`` an active front steer adds to the driver's
angle δ_d (an AFS or steer-by-wire system): δ_f = δ_d / (1 − k), δ_r = k δ_d / (1 − k) gives
β_ss = 0 at the passive yaw-rate gain.

The feedback acts on the errors from the reference car: β_d = 0 and r_d, the steady yaw rate
of the feed-forward car, v_x (δ_f − δ_r) / (L + K v_x²), lagged by τ (exactly discretised at
``dt``). Its gains are an LQR of the bicycle with rear steer (and the overlay), states v_y, r
and the integral of β (and of r − r_d with the overlay), designed on a grid of speeds and
interpolated (:class:`controllers.optimal.gain_schedule.GainSchedule`); the integrals remove
what the linear model leaves (the tyres' saturation, a cornering stiffness off the design's).
Below ``min_speed`` the feedback is off (the bicycle divides by v_x) and the feed-forward
alone steers. The commands are limited in angle and rate.

References
----------
Abe, *Vehicle Handling Dynamics*, 2nd ed., 2015, ch. 8 (four-wheel steering). Rajamani,
*Vehicle Dynamics and Control*, 2nd ed., 2012, sec. 2.3 and 8.4. Lecture note #2, slides 101–108
(the bicycle model and its steady state).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from controllers.optimal.gain_schedule import GainSchedule, scheduled_lqr
from controllers.optimal.state_feedback import StateFeedback
from linear_models import bicycle
from linear_models.reference import DEFAULT_TIME_CONSTANT
from linear_models.signals import named_state_space
from vdc import backend as bk
from vdc.cornering import understeer_gradient
from vdc.errors import ConfigError, ParameterError, did_you_mean
from vdc.params import VehicleParams
from vdc.symbolic_law import SampledController
from vdc.validation import instance_argument, positive_argument, refuse_unused_settings

__all__ = ["DEFAULT_REAR_STEER_WEIGHTS", "RearWheelSteering", "rear_steer_design_model",
           "zero_side_slip_ratio"]

DEFAULT_SPEEDS = (5.0, 10.0, 15.0, 20.0, 25.0, 30.0, 40.0)
"""[m/s] Design grid of the feedback's gain schedule (18 to 144 km/h)."""
DEFAULT_REAR_STEER_WEIGHTS = {"vy": 10.0, "side_slip_error_integral": 400.0,
                              "yaw_rate": 10.0, "yaw_rate_error_integral": 100.0}
"""Q of the feedback by state name: v_y [1/(m/s)²], ∫β [1/(rad s)²], r − r_d [s²/rad²] and
∫(r − r_d) [1/rad²] (the last two where the overlay is on)."""
STEER_WEIGHT = 100.0
"""R on each steer command [1/rad²]."""
PUBLISHED_UNITS = {"rear_steer_yaw_rate_reference": "rad/s", "rear_steer_feedforward": "rad"}
"""What a sample publishes, with units: r_d and the feed-forward's rear angle k δ_f."""


def zero_side_slip_ratio(vehicle: VehicleParams, vx):
    """k(v_x) = δ_r / δ_f that gives zero steady side slip (module docstring), on numbers or
    CasADi symbols.

    Parameters
    ----------
    vehicle : VehicleParams
        Mass, axle distances and axle cornering stiffnesses C_f, C_r [N/rad].
    vx : float or casadi.SX
        Forward speed v_x [m/s], ≥ 0.
    """
    m, lf, lr = vehicle.mass, vehicle.lf, vehicle.lr
    wheelbase = vehicle.wheelbase
    cf, cr = vehicle.cornering_stiffness_front, vehicle.cornering_stiffness_rear
    speed_squared = vx * vx
    return -(lr - m * lf * speed_squared / (wheelbase * cr)) / (
        lf + m * lr * speed_squared / (wheelbase * cf))


def rear_steer_design_model(vehicle: VehicleParams, vx: float, front_overlay: bool = False):
    """The bicycle with rear steer at ``vx`` [m/s], augmented with ∫β (and ∫r with the
    overlay): the model the feedback's LQR is designed on.

    States ``vy`` [m/s], ``yaw_rate`` [rad/s], ``side_slip_error_integral`` [rad s] (and
    ``yaw_rate_error_integral`` [rad]); controls ``steer_rear`` (and ``steer_front``, the
    overlay, which acts as the front steer does) [rad].

    Parameters
    ----------
    vehicle : VehicleParams
        The design vehicle.
    vx : float
        Forward speed [m/s].
    front_overlay : bool
        Add the front overlay as a control and the yaw-rate integral as a state.
    """
    model = bicycle(vehicle, vx, rear_steer=True)
    a, b = np.asarray(model.A), np.asarray(model.B)
    c, d = np.asarray(model.C), np.asarray(model.D)
    controls = ("steer_rear", "steer_front") if front_overlay else ("steer_rear",)
    columns = [list(model.input_labels).index(name) for name in controls]
    integrated = ("side_slip", "yaw_rate") if front_overlay else ("side_slip",)
    rows = [list(model.output_labels).index(name) for name in integrated]
    n, extra = a.shape[0], len(integrated)
    a_aug = np.block([[a, np.zeros((n, extra))], [c[rows], np.zeros((extra, extra))]])
    b_aug = np.vstack([b[:, columns], d[rows][:, columns]])
    states = (*model.state_labels, *(f"{name}_error_integral" for name in integrated))
    return named_state_space(a_aug, b_aug, np.eye(n + extra), np.zeros((n + extra, len(controls))),
                             states=states, inputs=controls, outputs=states,
                             name="rear_steer_design", controls=controls)


@dataclass(kw_only=True)
class RearWheelSteering(SampledController):
    """Active rear-wheel steering on ``PlanarVehicle(rear_steer=True)`` (Controller protocol).

    Parameters
    ----------
    vehicle : VehicleParams
        The design vehicle: its axle cornering stiffnesses set k(v_x) and the LQR (use
        ``PlanarVehicle.bicycle_parameters()``).
    feedback : bool
        Close the LQR feedback around the feed-forward (else the feed-forward alone).
    front_overlay : bool
        Also command ``steer_front``: the driver's angle plus an overlay that keeps the
        passive steady yaw-rate gain (module docstring).
    dt : float
        Sample time [s].
    max_rear_steer : float
        |δ_r| limit [rad] (5°: the range of production systems at low speed).
    max_rear_steer_rate : float
        |δ̇_r| limit [rad/s].
    max_front_overlay : float
        |δ_f − δ_d| limit of the overlay [rad].
    min_speed : float
        Speed below which the feedback is off [m/s].
    tau : float
        Time constant of the yaw-rate reference [s].
    state_weights : mapping
        Overrides of Q by state name (:data:`DEFAULT_REAR_STEER_WEIGHTS`).
    steer_weight : float
        R on each steer command [1/rad²].
    speeds : sequence of float
        The feedback's design grid [m/s].

    Notes
    -----
    Measures ``vx``, ``vy``, ``yaw_rate`` and ``side_slip``; reads the driver's
    ``steer_front`` from the manoeuvre; commands ``steer_rear`` (and ``steer_front``) [rad];
    publishes :data:`PUBLISHED_UNITS`.
    """

    vehicle: VehicleParams
    feedback: bool = True
    front_overlay: bool = False
    dt: float = 0.01
    max_rear_steer: float = math.radians(5.0)
    max_rear_steer_rate: float = math.radians(30.0)
    max_front_overlay: float = math.radians(5.0)
    min_speed: float = 3.0
    tau: float = DEFAULT_TIME_CONSTANT
    state_weights: Mapping[str, float] = field(default_factory=dict)
    steer_weight: float = STEER_WEIGHT
    speeds: Sequence[float] = DEFAULT_SPEEDS
    output_names: tuple[str, ...] = field(init=False)
    published_names = tuple(PUBLISHED_UNITS)
    signal_units = PUBLISHED_UNITS

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        if understeer_gradient(self.vehicle) < 0:
            raise ConfigError("RearWheelSteering is designed for an understeering vehicle (its "
                              "reference has no steady state above an oversteering car's "
                              "critical speed); this one has K < 0")
        for name, unit in (("dt", "s"), ("max_rear_steer", "rad"),
                           ("max_rear_steer_rate", "rad/s"), ("max_front_overlay", "rad"),
                           ("min_speed", "m/s"), ("tau", "s"), ("steer_weight", "1/rad²")):
            positive_argument(name, getattr(self, name), unit)
        if not self.front_overlay:
            refuse_unused_settings(self, ("max_front_overlay",), "without front_overlay")
        if not self.feedback:
            refuse_unused_settings(self, ("min_speed", "state_weights", "steer_weight",
                                          "speeds"), "without feedback")
        self.output_names = ("steer_rear", "steer_front") if self.front_overlay else (
            "steer_rear",)
        self.reads = ("vx", "vy", "yaw_rate", "side_slip")
        """What a sample measures."""
        self.demands = self.required_demands = ("steer_front",)
        """What a sample reads of the driver (from ``r``), which the run must give."""
        self._gradient = understeer_gradient(self.vehicle)
        """K [rad/(m/s²)] of the design vehicle."""
        self._decay = math.exp(-self.dt / self.tau)
        self._feedback = StateFeedback(self._schedule(), self.dt, limits={
            "steer_rear": (-self.max_rear_steer, self.max_rear_steer),
            **({"steer_front": (-self.max_front_overlay, self.max_front_overlay)}
               if self.front_overlay else {})})
        self.reset()

    def _schedule(self) -> GainSchedule:
        model = rear_steer_design_model(self.vehicle, 20.0, self.front_overlay)
        states = model.state_labels
        for name in self.state_weights:
            if name not in states:
                raise ConfigError(f"state_weights names {name!r}, not a state of the design "
                                  f"model {tuple(states)}.{did_you_mean(str(name), states)}")
        weights = {**{n: w for n, w in DEFAULT_REAR_STEER_WEIGHTS.items() if n in states},
                   **self.state_weights}
        if any(not math.isfinite(w) or w < 0 for w in weights.values()):
            raise ParameterError(f"state_weights must be finite and ≥ 0; got {weights}")
        return scheduled_lqr(
            lambda v: rear_steer_design_model(self.vehicle, v, self.front_overlay),
            self.speeds, weights, dict.fromkeys(model.input_labels, self.steer_weight))

    @property
    def memory_start(self) -> np.ndarray:
        """The memory after ``reset``: [r_d [rad/s], the last δ_r [rad], the feedback's
        states (its error integrals)]."""
        return np.zeros(2 + len(self._feedback.design.state_names))

    def sample(self, memory, y, r):
        """One sample on numbers or CasADi symbols: (the next memory's entries, the commands
        and published values).

        Parameters
        ----------
        memory : sequence or casadi.SX
            [r_d, the last δ_r, the feedback's states].
        y : mapping
            ``vx``, ``vy``, ``yaw_rate``, ``side_slip``.
        r : mapping
            ``steer_front``: the driver's angle δ_d [rad].
        """
        vehicle, vx, driver = self.vehicle, y["vx"], r["steer_front"]
        speed = bk.maximum(vx, 0.0)
        ratio = zero_side_slip_ratio(vehicle, speed)
        front = driver / (1.0 - ratio) if self.front_overlay else driver
        rear_feedforward = ratio * front
        gain = speed / (vehicle.wheelbase + self._gradient * speed * speed)
        reference = self._decay * memory[0] + (1.0 - self._decay) * gain * (
            front - rear_feedforward)
        on = speed >= self.min_speed
        errors = {"vx": speed, "vy": bk.where(on, y["vy"], 0.0),
                  "yaw_rate": bk.where(on, y["yaw_rate"] - reference, 0.0),
                  "side_slip": bk.where(on, y["side_slip"], 0.0),
                  "side_slip_reference": 0.0, "yaw_rate_reference": 0.0}
        feedback_memory = [memory[2 + i] for i in range(len(self._feedback.design.state_names))]
        if self.feedback:
            feedback_memory, correction = self._feedback.sample(feedback_memory, errors, errors)
        else:
            correction = dict.fromkeys(self.output_names, 0.0)
        wanted = bk.clip(rear_feedforward + bk.where(on, correction["steer_rear"], 0.0),
                         -self.max_rear_steer, self.max_rear_steer)
        step = self.max_rear_steer_rate * self.dt
        rear = bk.clip(wanted, memory[1] - step, memory[1] + step)
        values = {"steer_rear": rear, "rear_steer_yaw_rate_reference": reference,
                  "rear_steer_feedforward": rear_feedforward}
        if self.front_overlay:
            overlay = front - driver + bk.where(on, correction["steer_front"], 0.0)
            values["steer_front"] = driver + bk.clip(overlay, -self.max_front_overlay,
                                                     self.max_front_overlay)
        return [reference, rear, *feedback_memory], values
