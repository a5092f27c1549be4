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

import math
from dataclasses import dataclass, field

from vdc.cornering import side_slip_gain
from vdc.params import VehicleParams
from vdc.signals import read_signals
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
        self.lateral_velocity = 0.0

    def step(self, t, y, r) -> dict[str, float]:
        signals = read_signals(self.reads, y, r)
        speed = signals[self.speed_signal]
        if speed < self.min_speed:
            self.lateral_velocity = 0.0
        else:
            model = speed * side_slip_gain(self.vehicle, speed) * signals[self.steer_signal]
            kinematics = (signals[self.lateral_acceleration_signal]
                          - signals[self.yaw_rate_signal] * speed)
            self.lateral_velocity += self.dt * (kinematics + (model - self.lateral_velocity)
                                                / self.time_constant)
        return {self.side_slip_name: math.atan2(self.lateral_velocity,
                                                max(speed, self.min_speed)),
                self.vy_name: self.lateral_velocity}
