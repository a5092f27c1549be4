"""ESC upper level by linear MPC: the yaw-tracking model of the LQR law, with moment bounds.

The prediction model is :func:`controllers.yaw.yaw_moment.yaw_tracking_model` (bicycle + yaw-rate
reference filter + error integral) discretised at the controller rate; the driver's steer is
the measured disturbance, held over the horizon. The MPC adds what LQR cannot state: the
moment bound |M_z| ≤ M_max and a build-up rate bound (the brake hydraulics cannot change the
moment faster than ``moment_rate`` [N m/s]).

The speed dependence is handled as in the LQR law but without interpolation: one
:class:`~controllers.predictive.mpc.LinearMPC` per grid speed (each set up once), and each
sample uses the one nearest the measured v_x.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from controllers.predictive.mpc import LinearMPC
from controllers.yaw.yaw_moment import TrackingLawSettings, tracking_weights, yaw_tracking_model
from linear_models import discretize
from vdc.params import VehicleParams
from vdc.validation import instance_argument, positive_argument

__all__ = ["MPCYawMoment"]

DEFAULT_MOMENT_RATE = 60_000.0
"""[N m/s] Largest change of the requested moment: 6 kN m in 0.1 s, about what the ESC pump
builds on one wheel (1500 bar/s × 25 N m/bar × 0.78 m / 0.31 m)."""


@dataclass
class MPCYawMoment(TrackingLawSettings):
    """Linear-MPC yaw-moment law on a speed grid.

    Parameters are those of :class:`~controllers.yaw.yaw_moment.TrackingLawSettings`, and

    Parameters
    ----------
    horizon : int
        N prediction steps.
    moment_rate : float
        |dM_z/dt| bound [N m/s].
    """

    horizon: int = 20
    moment_rate: float = DEFAULT_MOMENT_RATE
    controllers: tuple[LinearMPC, ...] = field(init=False)

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        positive_argument("dt", self.dt, "s")
        positive_argument("max_moment", self.max_moment, "N m")
        positive_argument("moment_rate", self.moment_rate, "N m/s")
        weights = tracking_weights(self.state_weights)
        step = self.moment_rate * self.dt
        self._speeds = np.asarray(self.speeds, dtype=float)
        self.controllers = tuple(
            LinearMPC(discretize(yaw_tracking_model(self.vehicle, v, self.tau), self.dt),
                      self.horizon, weights, {"yaw_moment": self.moment_weight},
                      inputs=("yaw_moment",),
                      input_bounds={"yaw_moment": (-self.max_moment, self.max_moment)},
                      rate_bounds={"yaw_moment": (-step, step)}, formulation="condensed")
            for v in self._speeds)
        self.reset()

    def reset(self) -> None:
        """Forget everything: statuses, and each grid MPC's log and solver state."""
        self.statuses: list[str] = []
        for controller in self.controllers:
            controller.reset()
        self.start()

    def start(self) -> None:
        """A new intervention: zero integral and moment, no old plan to fall back on.

        The QPs are not set up again (that took 4.5 ms for the six grid MPCs, inside the
        closed loop); their warm start from the last intervention is harmless.
        """
        self._integral = 0.0
        self._previous = 0.0
        for controller in self.controllers:
            controller.forget_plan()

    def moment(self, signals: Mapping[str, float]) -> float:
        controller = self.controllers[int(np.argmin(np.abs(self._speeds - signals["vx"])))]
        state = {"vy": signals["vy"],
                 "yaw_rate": signals["yaw_rate"],
                 "yaw_rate_reference": signals["yaw_rate_reference"],
                 "yaw_rate_error_integral": self._integral}
        solution = controller.solve(state, disturbance={"steer_front": signals["steer_front"]},
                                    previous_input={"yaw_moment": self._previous})
        self.statuses.append(solution.status)
        self._integral += self.dt * signals["yaw_rate_error"]
        self._previous = float(solution.applied[0])
        return self._previous
