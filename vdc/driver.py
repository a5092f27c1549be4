"""Driver models: a preview path follower (lecture slide 140) and a speed follower.

Both follow the Controller protocol of :func:`vdc.simulate` (``dt``, ``output_names``,
``reset()``, ``step(t, y, r)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from vdc.conventions import WHEELS
from vdc.params import VehicleParams
from vdc.paths import Path
from vdc.validation import instance_argument, nonnegative_argument, positive_argument

__all__ = ["PreviewDriver", "SpeedDriver"]

PREVIEW_DISTANCE = 20.0
"""[m] The lecture's preview distance (slide 140)."""
SEARCH_WINDOW = 3000
"""Path points searched ahead of the last match (300 m at 0.1 m spacing)."""


@dataclass
class PreviewDriver:
    """PID on the lateral error of the path at a preview point ahead of the car.

    The preview point lies ``preview_distance`` ahead along the car's heading; the error e is
    the path's lateral offset from it in car axes (left positive). The road-wheel steer is
    δ_f = k_p e + k_i ∫e dt + k_d ė, limited to the handwheel range ± ``max_handwheel_deg``
    over the steering ratio.

    Parameters
    ----------
    path : Path
    vehicle : VehicleParams
        For the steering ratio.
    preview_distance : float
        L [m].
    kp, ki, kd : float
        Gains [rad/m], [rad/(m s)], [rad s/m] on the road-wheel angle.
    dt : float
        Sample time [s].

    Reads ``x_position``, ``y_position``, ``yaw_angle``; drives ``steer_front``.
    """

    path: Path
    vehicle: VehicleParams = field(default_factory=VehicleParams)
    preview_distance: float = PREVIEW_DISTANCE
    kp: float = 0.02
    ki: float = 0.002
    kd: float = 0.004
    dt: float = 0.01
    max_handwheel_deg: float = 720.0
    output_names: tuple[str, ...] = ("steer_front",)

    def __post_init__(self) -> None:
        instance_argument("path", self.path, Path)
        instance_argument("vehicle", self.vehicle, VehicleParams)
        positive_argument("preview_distance", self.preview_distance, "m")
        positive_argument("dt", self.dt, "s")
        for name in ("kp", "ki", "kd"):
            nonnegative_argument(name, getattr(self, name))
        self.reset()

    def reset(self) -> None:
        """Forget the error integral, the last error and the path position."""
        self._integral, self._last_error, self._index = 0.0, None, 0

    def lateral_error(self, x: float, y: float, heading: float) -> float:
        """Signed distance from the preview point to the path (path to the left: > 0) [m].

        Measured across the local path tangent, so it stays defined past the path's end (the
        last segment extended).
        """
        px = x + self.preview_distance * math.cos(heading)
        py = y + self.preview_distance * math.sin(heading)
        window = slice(max(self._index - 50, 0), self._index + SEARCH_WINDOW)
        dx, dy = self.path.x[window] - px, self.path.y[window] - py
        self._index = window.start + int(np.argmin(dx**2 + dy**2))
        i = min(self._index, self.path.x.size - 2)
        tx, ty = self.path.x[i + 1] - self.path.x[i], self.path.y[i + 1] - self.path.y[i]
        norm = math.hypot(tx, ty)
        return (tx * (self.path.y[i] - py) - ty * (self.path.x[i] - px)) / norm

    def step(self, t, y, r) -> dict[str, float]:
        error = self.lateral_error(y["x_position"], y["y_position"], y["yaw_angle"])
        rate = 0.0 if self._last_error is None else (error - self._last_error) / self.dt
        self._last_error = error
        limit = math.radians(self.max_handwheel_deg) / self.vehicle.steering_ratio
        command = self.kp * error + self.ki * self._integral + self.kd * rate
        if abs(command) < limit:  # conditional integration: no wind-up at the stop
            self._integral += error * self.dt
        return {"steer_front": float(np.clip(command, -limit, limit))}


@dataclass
class SpeedDriver:
    """PI on the speed error to drive torque (driven wheels) or brake torque (all wheels).

    Parameters
    ----------
    kp : float
        [N m per m/s] of total wheel torque.
    ki : float
        [N m per m].
    driven : tuple of str
        Driven wheels, sharing the drive torque equally.
    brake_share_front : float
        Front share of the brake torque.
    max_torque : float
        Largest total drive or brake torque [N m].
    reference : str
        Name of the speed reference in ``r`` [m/s].

    Reads ``vx`` and ``r[reference]``; drives ``drive_torque_<w>`` and ``brake_torque_<w>``.
    """

    kp: float = 1500.0
    ki: float = 300.0
    driven: tuple[str, ...] = ("fl", "fr")
    brake_share_front: float = 0.65
    max_torque: float = 6000.0
    reference: str = "speed_reference"
    dt: float = 0.01
    output_names: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        positive_argument("dt", self.dt, "s")
        positive_argument("max_torque", self.max_torque, "N m")
        self.output_names = (*(f"drive_torque_{w}" for w in WHEELS),
                             *(f"brake_torque_{w}" for w in WHEELS))
        self.reset()

    def reset(self) -> None:
        """Forget the error integral."""
        self._integral = 0.0

    def step(self, t, y, r) -> dict[str, float]:
        error = r[self.reference] - y["vx"]
        torque = self.kp * error + self.ki * self._integral
        if abs(torque) < self.max_torque:
            self._integral += error * self.dt
        torque = float(np.clip(torque, -self.max_torque, self.max_torque))
        command = dict.fromkeys(self.output_names, 0.0)
        if torque >= 0:
            for wheel in self.driven:
                command[f"drive_torque_{wheel}"] = torque / len(self.driven)
        else:
            front, rear = self.brake_share_front / 2, (1 - self.brake_share_front) / 2
            shares = {"fl": front, "fr": front, "rl": rear, "rr": rear}
            for wheel, share in shares.items():
                command[f"brake_torque_{wheel}"] = -torque * share
        return command
