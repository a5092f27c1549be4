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

The sample is one body on numbers or symbols (:mod:`vdc.backend`): the numeric ``step`` and
the fused loop's symbolic law run the same expression.

References
----------
Lecture slides 21–28; Rajamani 2012 sec. 6.4; Bosch, *Automotive Handbook*, "Traction
control system".
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from controllers.slip.slip_control import require_slip_target
from vdc import backend as bk
from vdc.conventions import V_MIN, traction_slip
from vdc.params import VehicleParams
from vdc.symbolic_law import SymbolicLaw, build_law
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
        self._memory = [0.0] * (3 + len(self.driven))

    @property
    def engine_torque(self) -> float:
        """The engine torque [N m] commanded at the last sample (0 before the first)."""
        return self._memory[0]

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
        """One sample: :meth:`_sample` on numbers (the body the fused loop runs on symbols)."""
        self._memory, values = self._sample(
            self._memory, {n: y[n] for n in self.reads},
            {n: r.get(n, 0.0) for n in self.output_names[:len(self.driven)]})
        return {name: float(value) for name, value in values.items()}

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw:
        """The sample as a :class:`~vdc.symbolic_law.SymbolicLaw`: the same body as
        :meth:`step`, on symbols.

        Parameters
        ----------
        measured : tuple of str
            The signals the plant measures (read from ``y``; the driver's demands from ``r``).
        """
        demands = dict.fromkeys(self.output_names[:len(self.driven)], 0.0)
        return build_law(self, measured, self.reads, demands, np.zeros(3 + len(self.driven)),
                         self._sample)

    def _sample(self, memory, y, r):
        """One sample on numbers or symbols: (the next memory, the commands and the published
        slip targets). Memory: [engine torque [N m], whether the engine limit is set, the
        engine limit [N m], each driven wheel's brake integrator [N m]]."""
        engine_torque, limit_set, engine_limit = memory[0], memory[1], memory[2]
        demand = 0.0
        for wheel in self.driven:
            demand = demand + bk.maximum(r[f"drive_torque_{wheel}"], 0.0)
        per_wheel = demand / len(self.driven)
        radius = self.vehicle.wheel_radius
        slips = [traction_slip(y[f"wheel_speed_{w}"], radius, y["vx"], self.slip_floor_speed)
                 for w in self.driven]
        integrators, brake = [], {}
        for i, wheel in enumerate(self.driven):  # brake intervention on a spinning wheel
            error = slips[i] - self.target
            integrator = bk.clip(memory[3 + i] + self.brake_gain * error * self.dt, 0.0,
                                 per_wheel)
            integrators.append(integrator)
            brake[wheel] = bk.clip(integrator + self.brake_kp * error, 0.0, per_wheel)
        # engine: the driver's demand, cut while even the gripping wheel slips too much
        smallest = slips[0]
        for slip in slips[1:]:
            smallest = bk.minimum(smallest, slip)
        error = smallest - self.target
        engine_limit = bk.where(limit_set, engine_limit, demand)
        # the limit falls with the excess slip and recovers at the engine's rate once gripping
        change = bk.where(error > 0, -self.engine_gain * error, self.torque_rate_limit)
        engine_limit = bk.clip(engine_limit + change * self.dt, 0.0, demand)
        wanted = bk.clip(engine_limit - self.engine_kp * error, 0.0, demand)
        step = self.torque_rate_limit * self.dt
        engine_torque = bk.clip(wanted, engine_torque - step, engine_torque + step)
        command = {f"drive_torque_{w}": engine_torque / len(self.driven) for w in self.driven}
        command.update({f"brake_torque_{w}": brake[w] for w in self.driven})
        command.update({name: self.target for name in self.published_names})
        return [engine_torque, 1.0, engine_limit, *integrators], command
