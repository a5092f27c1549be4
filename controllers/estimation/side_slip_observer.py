"""Side slip by the kinematic observer blended with the linear model: the classic ESC estimate.

Kinematics hold whatever the tyres do: v̇_y = a_y − r v_x (ISO 8855 body axes, a_y the
accelerometer's reading). Integrated alone they drift with the accelerometer's bias (β error
b t / v_x) and with the road's bank. The linear single-track model gives a value that does not
drift but is wrong where the tyres saturate, its steady state v_y,model = v_x G_β(v_x) δ
(G_β the side-slip gain, :func:`vdc.cornering.side_slip_gain`). The observer integrates the
kinematics and pulls toward the model with the time constant τ:

    v̂_y ← v̂_y + dt (a_y − r v̂_x) + (dt / τ) (v_y,model − v̂_y),   β̂ = atan(v̂_y / v̂_x)

so a bias b leaves a steady error of b τ in v_y, and the model's error enters filtered over τ.
Below ``min_speed`` v̂_y is held at 0.

References: van Zanten 2000 (SAE 2000-01-1633: kinematic and model-based side-slip
estimates in ESC); Kiencke & Nielsen 2005 (side-slip observers).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from vdc import backend as bk
from vdc.cornering import side_slip_gain, side_slip_gain_expression, understeer_gradient
from vdc.params import VehicleParams
from vdc.signals import read_signals
from vdc.symbolic_law import SymbolicLaw, build_reading_law
from vdc.validation import instance_argument, positive_argument

__all__ = ["KinematicSideSlipObserver"]


@dataclass
class KinematicSideSlipObserver:
    """Publishes ``side_slip_estimate`` [rad] and ``vy_estimate`` [m/s] (by default; other
    names with ``side_slip_name`` and ``vy_name``, to run beside the EKF).

    Parameters
    ----------
    vehicle : VehicleParams
        The design vehicle of the model branch (its axle cornering stiffnesses:
        ``PlanarVehicle.bicycle_parameters()``).
    time_constant : float
        τ [s] of the pull toward the model (long: trust the kinematics; short: the model).
    min_speed : float
        [m/s] below which v̂_y is held at 0.
    lateral_acceleration_signal, yaw_rate_signal, steer_signal, speed_signal : str
        The signals read.
    side_slip_name, vy_name : str
        The names it publishes β and v_y under.
    dt : float
        Sample time [s].
    output_names : tuple of str
        The plant inputs it drives (none).

    """

    vehicle: VehicleParams = field(default_factory=VehicleParams)
    time_constant: float = 1.0
    min_speed: float = 5.0
    lateral_acceleration_signal: str = "lateral_acceleration_measured"
    yaw_rate_signal: str = "yaw_rate_measured"
    steer_signal: str = "steer_front_measured"
    speed_signal: str = "vx_estimate"
    side_slip_name: str = "side_slip_estimate"
    vy_name: str = "vy_estimate"
    dt: float = 0.01
    output_names: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        for name in ("time_constant", "dt"):
            positive_argument(name, getattr(self, name), "s")
        positive_argument("min_speed", self.min_speed, "m/s")
        self.reads = (self.lateral_acceleration_signal, self.yaw_rate_signal, self.steer_signal,
                      self.speed_signal)
        self.published_names = (self.side_slip_name, self.vy_name)
        self.signal_units = {self.side_slip_name: "rad", self.vy_name: "m/s"}
        self.reset()

    def reset(self) -> None:
        """Straight ahead."""
        self._memory = [0.0]

    @property
    def lateral_velocity(self) -> float:
        """v̂_y [m/s] after the last sample."""
        return self._memory[0]

    def step(self, t, y, r) -> dict[str, float]:
        """One sample: :meth:`_sample` on numbers (the body the fused loop runs on symbols)."""
        self._memory, values = self._sample(self._memory, read_signals(self.reads, y, r))
        return {name: float(value) for name, value in values.items()}

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw | None:
        """The sample as a :class:`~vdc.symbolic_law.SymbolicLaw`: the same body as
        :meth:`step`, on symbols; None for an oversteering design vehicle, whose model gain
        has a critical speed the symbolic gain does not check.

        Parameters
        ----------
        measured : tuple of str
            The plant's output names.
        """
        if understeer_gradient(self.vehicle) < 0:
            return None
        return build_reading_law(self, measured, np.zeros(1), self._sample)

    def _sample(self, memory, signals):
        """One sample on numbers or symbols: (the next memory [v̂_y [m/s]], β̂ and v̂_y)."""
        speed = signals[self.speed_signal]
        slow = speed < self.min_speed
        if bk.is_symbolic(speed):
            gain = side_slip_gain_expression(self.vehicle, speed)
        else:  # on numbers the gain is checked (a steady state exists) where it is used
            gain = 0.0 if slow else side_slip_gain(self.vehicle, speed)
        model = speed * gain * signals[self.steer_signal]
        kinematics = (signals[self.lateral_acceleration_signal]
                      - signals[self.yaw_rate_signal] * speed)
        lateral_velocity = memory[0]
        lateral_velocity = bk.where(slow, 0.0, lateral_velocity + self.dt * (
            kinematics + (model - lateral_velocity) / self.time_constant))
        return [lateral_velocity], {
            self.side_slip_name: bk.arctan2(lateral_velocity, bk.maximum(speed, self.min_speed)),
            self.vy_name: lateral_velocity}
