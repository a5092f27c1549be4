"""Driver models: a preview path follower (lecture slide 140, with the path's curvature) and a
speed follower.

Both follow the Controller protocol of :func:`vdc.simulate` (``dt``, ``output_names``,
``reset()``, ``step(t, y, r)``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from vdc.conventions import WHEELS
from vdc.cornering import curvature_gain
from vdc.maneuvers.paths import Path
from vdc.params import VehicleParams
from vdc.validation import instance_argument, nonnegative_argument, positive_argument

__all__ = ["PreviewDriver", "SpeedDriver"]

PREVIEW_DISTANCE = 20.0
"""[m] The lecture's preview distance (slide 140)."""
LOW_SPEED = 1.0
"""[m/s] Floor of the speed in the steer law, which divides the yaw rate by the speed."""
SEARCH_WINDOW = 3000
"""Path points searched ahead of the last match (300 m at 0.1 m spacing)."""


@dataclass
class PreviewDriver:
    """Path follower that steers back onto the path within a preview distance ahead.

    From the car's position, course angle ψ + β and speed v, with e the path's lateral offset
    from the car (left positive) and e_ψ the path's heading less the course angle, both at the
    nearest path point, the driver aims at the path curvature

        κ* = κ_path(s + v τ) + 2 (3 e + 2 L e_ψ) / L²

    The first term is the path's own curvature a time τ ahead, τ a share of the side-slip time
    constant m v / (C_f + C_r) of the linear single-track model (its state-matrix entry
    ∂v̇_y/∂v_y = −(C_f + C_r)/(m v)), the lag with which the car's course follows its steer;
    the second is the curvature at the car of the cubic that meets the path at the preview point,
    L = ``preview_distance`` ahead, with the path's heading there (the lateral error and
    heading at the preview point). On the path the errors then obey
    e'' + (4/L) e' + (6/L²) e = 0 in distance: damping ratio 0.82, settled within about L.
    The road-wheel steer is the steady-state steer of κ* (δ = κ* / G, G the curvature gain
    1 / (L_w + K v²) of :func:`vdc.cornering.curvature_gain`) corrected by the error of the
    car's yaw curvature r/v, as a driver feels the car turning less than asked near the limit:

        δ = (κ* + k_p (κ* − r/v) + k_i ∫(κ* − r/v) dt) / G

    limited to ± ``max_handwheel_deg`` over the steering ratio (no integration at the stop).

    The defaults (τ at 0.85 of the side-slip time constant, k_p = 1, k_i = 6 1/s) were chosen
    on the built-in sedan on a grid of τ 0.85-1.15 and k_i 3-6: both cone tests clear with the
    smallest path deviation (18 m slalom at 60 km/h 0.108 m, ISO 3888-1 at 80 km/h 0.075 m).

    The lecture's law, a PID on the lateral error of the point 20 m ahead (slide 140), cannot
    follow a cone test at that preview: its path gain on the 18 m slalom is 0.16 and it hits
    every cone; the path's curvature is what a driver who sees the path ahead steers by.

    Parameters
    ----------
    path : Path
    vehicle : VehicleParams
        Mass, axle cornering stiffnesses (for τ and the understeer gradient K), wheelbase L_w
        and steering ratio: the driver's knowledge of the car.
    preview_distance : float
        L [m].
    lag_fraction : float
        τ / (m v / (C_f + C_r)) [-]: how far ahead the path's curvature is read.
    curvature_feedback : float
        k_p [-] on the yaw-curvature error.
    curvature_integral : float
        k_i [1/s] on its integral.
    dt : float
        Sample time [s].
    max_handwheel_deg : float
        Handwheel range [deg].
    publish_steer : bool
        Also publish the angle as ``driver_steer`` [rad]: what a controller that acts on
        the driver's steer (torque vectoring) reads, since the plant does not measure it.
    output_names : tuple of str
        The input it drives (``steer_front``).

    Notes
    -----
    Reads ``x_position``, ``y_position``, ``yaw_angle``, ``side_slip``, ``vx``, ``yaw_rate``;
    drives ``steer_front``.

    """

    path: Path
    vehicle: VehicleParams = field(default_factory=VehicleParams)
    preview_distance: float = PREVIEW_DISTANCE
    lag_fraction: float = 0.85
    curvature_feedback: float = 1.0
    curvature_integral: float = 6.0
    dt: float = 0.01
    max_handwheel_deg: float = 720.0
    publish_steer: bool = False
    output_names: tuple[str, ...] = ("steer_front",)

    def __post_init__(self) -> None:
        instance_argument("path", self.path, Path)
        instance_argument("vehicle", self.vehicle, VehicleParams)
        positive_argument("preview_distance", self.preview_distance, "m")
        for name in ("lag_fraction", "curvature_feedback", "curvature_integral"):
            nonnegative_argument(name, getattr(self, name))
        positive_argument("dt", self.dt, "s")
        positive_argument("max_handwheel_deg", self.max_handwheel_deg, "deg")
        self._spacing = self.path.length / max(self.path.x.size - 1, 1)
        self.published_names = ("driver_steer",) if self.publish_steer else ()
        self.signal_units = {"driver_steer": "rad"}
        self.reset()

    def reset(self) -> None:
        """Forget the path position and the curvature-error integral."""
        self._index, self._integral = 0, 0.0

    def errors(self, x: float, y: float, course: float) -> tuple[int, float, float]:
        """(nearest path point, lateral offset e [m] of the path from the car, left positive,
        heading error e_ψ [rad] of the path against the course angle).

        Parameters
        ----------
        x, y : float
            The car's position [m].
        course : float
            Its course angle ψ + β [rad].
        """
        window = slice(max(self._index - 50, 0), self._index + SEARCH_WINDOW)
        dx, dy = self.path.x[window] - x, self.path.y[window] - y
        self._index = index = window.start + int(np.argmin(dx**2 + dy**2))
        heading = float(self.path.heading[index])
        across = math.cos(heading) * (self.path.y[index] - y) - math.sin(heading) * (
            self.path.x[index] - x)
        heading_error = (heading - course + math.pi) % (2 * math.pi) - math.pi
        return index, across, heading_error

    def aim(self, index: int, lateral: float, heading: float, speed: float) -> float:
        """The curvature κ* [1/m] the driver aims at.

        Parameters
        ----------
        index : int
            The nearest path point.
        lateral : float
            The path's lateral offset e [m].
        heading : float
            The heading error e_ψ [rad].
        speed : float
            The car's speed [m/s].
        """
        v = self.vehicle
        lag = self.lag_fraction * v.mass * speed / (v.cornering_stiffness_front
                                                    + v.cornering_stiffness_rear)
        ahead = min(index + round(speed * lag / self._spacing), self.path.x.size - 1)
        preview = self.preview_distance
        return float(self.path.curvature[ahead]) + 2 * (
            3 * lateral + 2 * preview * heading) / preview**2

    def step(self, t, y, r) -> dict[str, float]:
        speed = max(float(y["vx"]), LOW_SPEED)
        index, lateral, heading = self.errors(y["x_position"], y["y_position"],
                                              y["yaw_angle"] + y["side_slip"])
        target = self.aim(index, lateral, heading, speed)
        error = target - y["yaw_rate"] / speed
        steer = (target + self.curvature_feedback * error
                 + self.curvature_integral * self._integral) / curvature_gain(self.vehicle, speed)
        limit = math.radians(self.max_handwheel_deg) / self.vehicle.steering_ratio
        if abs(steer) < limit:  # conditional integration: no wind-up at the stop
            self._integral += error * self.dt
        steer = float(np.clip(steer, -limit, limit))
        return {"steer_front": steer, **({"driver_steer": steer} if self.publish_steer else {})}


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
    dt : float
        Sample time [s].
    publish_drive : bool
        Publish the total drive torque as ``drive_torque_demand`` [N m] instead of driving
        the wheels: for a controller that splits it (torque vectoring). It still brakes.

    Notes
    -----
    Reads ``vx`` and ``r[reference]``; drives ``drive_torque_<w>`` (or publishes
    ``drive_torque_demand``) and ``brake_torque_<w>``.

    """

    kp: float = 1500.0
    ki: float = 300.0
    driven: tuple[str, ...] = ("fl", "fr")
    brake_share_front: float = 0.65
    max_torque: float = 6000.0
    reference: str = "speed_reference"
    dt: float = 0.01
    publish_drive: bool = False
    output_names: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        positive_argument("dt", self.dt, "s")
        positive_argument("max_torque", self.max_torque, "N m")
        drives = () if self.publish_drive else tuple(f"drive_torque_{w}" for w in WHEELS)
        self.output_names = (*drives, *(f"brake_torque_{w}" for w in WHEELS))
        self.published_names = ("drive_torque_demand",) if self.publish_drive else ()
        self.signal_units = {"drive_torque_demand": "N m"}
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
        if self.publish_drive:
            command["drive_torque_demand"] = max(torque, 0.0)
        if torque >= 0:
            for wheel in self.driven if not self.publish_drive else ():
                command[f"drive_torque_{wheel}"] = torque / len(self.driven)
        else:
            front, rear = self.brake_share_front / 2, (1 - self.brake_share_front) / 2
            shares = {"fl": front, "fr": front, "rl": rear, "rr": rear}
            for wheel, share in shares.items():
                command[f"brake_torque_{wheel}"] = -torque * share
        return command
