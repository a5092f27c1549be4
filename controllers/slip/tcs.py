"""Traction control: engine-torque reduction plus brake intervention on a spinning wheel.

The driven axle has an open differential: both driven wheels receive half of the engine torque
T_e. A wheel on low friction spins first and, through the differential, limits the other to
the same torque (the lecture's split-μ case, slide 27). Braking the spinning wheel with T_b
restores the balance: the high-μ wheel then transmits T_e / 2 while the low-μ wheel's net
torque is T_e / 2 − T_b.

Slip is the lecture's acceleration form s = (ω R − v_x) / max(ω R, v_min) (0 rolling, 1 a
wheel spinning at standstill), defined through launch. Per sample:

- brake: a PI on each driven wheel's slip above the target brakes a spinning wheel
  (never more than its share of the demand);
- engine: T_e is the driver's demand, cut by a PI limit while even the smaller driven-wheel
  slip (the wheel with grip) exceeds the target, and rate limited like an engine.

References
----------
Lecture slides 21–28; Rajamani 2012 sec. 6.4; Bosch, *Automotive Handbook*, "Traction
control system".
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from controllers.slip.slip_control import require_slip_target
from vdc.conventions import V_MIN, traction_slip
from vdc.params import VehicleParams
from vdc.validation import instance_argument, nonnegative_argument, positive_argument

__all__ = ["TractionControl"]

@dataclass
class TractionControl:
    """TCS for one driven axle with an open differential.

    Parameters
    ----------
    vehicle : VehicleParams
    target : float
        Traction-slip target s* in (0, 1).
    driven : tuple of str
        The driven wheels (left, right).
    engine_gain, engine_kp : float
        Integral [N m/s per unit slip] and proportional [N m per unit slip] gains of the
        engine-torque limit on the gripping wheel's slip error.
    brake_gain, brake_kp : float
        The same for the brake intervention on a spinning wheel.
    torque_rate_limit : float
        Engine torque rate [N m/s] either way.
    dt : float
        Sample time [s].
    slip_floor_speed : float
        v_s [m/s] of the slip's denominator max(ω R, v_s): the regularisation speed by
        default. On sensors about 2 m/s: below it the TCS regulates the speed difference
        ω R − v_x to s* v_s instead of the slip, since a pulse wheel cannot resolve 10 % slip at
        a crawl (a 48-tooth wheel gives an edge every 40 ms at 1 m/s).

    Notes
    -----
    Reads ``vx``, ``wheel_speed_<w>`` and the driver's ``drive_torque_<w>`` demands (``r``);
    drives ``drive_torque_<w>`` and ``brake_torque_<w>`` of the driven wheels.

    """

    vehicle: VehicleParams = field(default_factory=VehicleParams)
    target: float = 0.1
    driven: tuple[str, ...] = ("fl", "fr")
    engine_gain: float = 100_000.0
    engine_kp: float = 300.0
    brake_gain: float = 100_000.0
    brake_kp: float = 300.0
    torque_rate_limit: float = 8_000.0
    dt: float = 0.005
    slip_floor_speed: float = V_MIN
    output_names: tuple[str, ...] = field(init=False)

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        require_slip_target(self.target)
        for name in ("engine_gain", "engine_kp", "brake_gain", "brake_kp"):
            nonnegative_argument(name, getattr(self, name))
        positive_argument("torque_rate_limit", self.torque_rate_limit, "N m/s")
        positive_argument("dt", self.dt, "s")
        positive_argument("slip_floor_speed", self.slip_floor_speed, "m/s")
        self.output_names = (*(f"drive_torque_{w}" for w in self.driven),
                             *(f"brake_torque_{w}" for w in self.driven))
        self.published_names = tuple(f"traction_slip_reference_{w}" for w in self.driven)
        self.reads = ("vx", *(f"wheel_speed_{w}" for w in self.driven))
        """What a sample measures."""
        self.reset()

    def reset(self) -> None:
        """Engine torque, its limit and the brake integrators to their rest values."""
        self.engine_torque = 0.0
        self._engine_limit = None
        self._brake = dict.fromkeys(self.driven, 0.0)

    def slips(self, y) -> dict[str, float]:
        """Traction slip of each driven wheel.

        Parameters
        ----------
        y : mapping of str to float
            The sample's measurements.
        """
        radius = self.vehicle.wheel_radius
        return {w: float(traction_slip(y[f"wheel_speed_{w}"], radius, y["vx"],
                                       self.slip_floor_speed)) for w in self.driven}

    def step(self, t, y, r) -> dict[str, float]:
        demand = sum(max(r.get(f"drive_torque_{w}", 0.0), 0.0) for w in self.driven)
        per_wheel = demand / len(self.driven)
        slips = self.slips(y)
        brake = {}
        for wheel in self.driven:  # brake intervention on a spinning wheel
            error = slips[wheel] - self.target
            self._brake[wheel] = float(np.clip(
                self._brake[wheel] + self.brake_gain * error * self.dt, 0.0, per_wheel))
            brake[wheel] = float(np.clip(self._brake[wheel] + self.brake_kp * error, 0.0,
                                         per_wheel))
        # engine: the driver's demand, cut while even the gripping wheel slips too much
        error = min(slips.values()) - self.target
        if self._engine_limit is None:
            self._engine_limit = demand
        # the limit falls with the excess slip and recovers at the engine's rate once gripping
        change = -self.engine_gain * error if error > 0 else self.torque_rate_limit
        self._engine_limit = float(np.clip(self._engine_limit + change * self.dt, 0.0, demand))
        wanted = float(np.clip(self._engine_limit - self.engine_kp * error, 0.0, demand))
        step = self.torque_rate_limit * self.dt
        self.engine_torque = float(np.clip(wanted, self.engine_torque - step,
                                           self.engine_torque + step))
        command = {f"drive_torque_{w}": self.engine_torque / len(self.driven) for w in self.driven}
        command.update({f"brake_torque_{w}": brake[w] for w in self.driven})
        command.update({name: self.target for name in self.published_names})
        return command
