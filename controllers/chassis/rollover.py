"""Rollover stability control: the outer front wheel braked, and the drive torque cut, in
proportion to how far the predicted load-transfer ratio exceeds a threshold.

A vehicle tips when its inner wheels lift, i.e. when the load-transfer ratio
LTR = (F_z,right − F_z,left) / ΣF_z reaches ±1 (:mod:`vdc.metrics.rollover`). Braking the outer
front wheel takes the moment that tips the car away at its root: the braked tyre's lateral
force falls (its friction is shared with the braking force), the yaw moment of the braking
force turns the car out of the curve, and the car slows, all of which lower the lateral
acceleration m a_y that loads the outer side (Palkovics, El-Gindy & Pacejka, 1994; Chen &
Peng, "Differential-braking-based rollover prevention for sport utility vehicles", 2001).
The law, per sample:

    ρ     ← a ρ + (1 − a) (LTR − LTR_prev) / dt,    a = exp(−dt / τ_f)   (its rate, filtered)
    LTR_p = LTR + T_lead ρ                                   (the ratio T_lead ahead)
    s     = clip((|LTR_p| − LTR_on) / (LTR_full − LTR_on), 0, 1)
    T_b   = s T_max on the outer front wheel (right if LTR_p > 0, else left)
    T_d,w = (1 − s) T_d,w,driver                             (the drive torque cut)

The rate is filtered (τ_f = 50 ms): unfiltered, the lead's difference quotient amplifies the
load transfer's ripple (ten times at T_lead = 0.1 s and 10 ms), and with active anti-roll bars
in the loop the brake chattered between zero and full torque in the NHTSA fishhook; at
T_lead = 50 ms and τ_f = 50 ms it does not, with or without the bars (tests).

The brake torque reaches :class:`vdc.plants.HydraulicBrake` as a pressure command T_b / k_p,
added to the driver's; the commands of the other wheels are the driver's. Active anti-roll
bars, where fitted, run beside it as their own controller
(:class:`controllers.ride.active_anti_roll_bar.ActiveAntiRollBar`): they cut the roll, but the
load transfer, m a_y h_cg / t in total, they mostly move between the axles, so this law brakes
about as much with them (16 % less in the NHTSA fishhook of the tall SUV).

References
----------
Chen & Peng, "Differential-braking-based rollover prevention for sport utility vehicles with
human-in-the-loop evaluations", Vehicle System Dynamics 36(4–5), 2001. Palkovics, El-Gindy &
Pacejka, "Modelling of the roll-over process with vehicle dynamics simulation", 1994. NHTSA,
"Fishhook" test of the rollover resistance rating (Forkenbrock et al., DOT HS 809 513, 2002).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from vdc import backend as bk
from vdc.conventions import WHEELS
from vdc.errors import ConfigError, ParameterError
from vdc.plants import HydraulicBrake
from vdc.symbolic_law import SampledController
from vdc.validation import (
    instance_argument,
    nonnegative_argument,
    positive_argument,
    refuse_unused_settings,
)

__all__ = ["RolloverStabilityControl"]

PUBLISHED_UNITS = {"load_transfer_ratio_predicted": "-", "rollover_brake_torque": "N m",
                   "rollover_intervention": "-"}
"""What a sample publishes, with units: LTR_p, T_b and s."""


@dataclass(kw_only=True)
class RolloverStabilityControl(SampledController):
    """Rollover stability control on ``series(HydraulicBrake(), PlanarVehicle(roll=True))``
    (Controller protocol; the law in the module docstring).

    Parameters
    ----------
    brake : HydraulicBrake
        The actuator: its ``torque_gain`` turns torque into pressure command.
    ltr_on : float
        |LTR_p| from which it acts [-].
    ltr_full : float
        |LTR_p| at which it brakes with ``max_torque`` and cuts all drive [-].
    lead_time : float
        T_lead, how far ahead the ratio is predicted [s].
    rate_filter_time : float
        τ_f, the time constant of the ratio's rate filter [s].
    max_torque : float
        T_max, the outer front wheel's brake torque at full intervention [N m].
    dt : float
        Sample time [s].
    cut_drive : bool
        Also command ``drive_torque_<w>``, the driver's cut by (1 − s); ``False`` leaves the
        drive torques to another controller (a speed driver, a torque vectoring).

    Notes
    -----
    Measures ``load_transfer_ratio``; reads the driver's ``brake_pressure_command_<w>`` (and
    ``drive_torque_<w>``) from the manoeuvre (0 where none gives them); commands them per
    wheel; publishes :data:`PUBLISHED_UNITS`.
    """

    brake: HydraulicBrake = field(default_factory=HydraulicBrake)
    ltr_on: float = 0.6
    ltr_full: float = 0.9
    lead_time: float = 0.05
    rate_filter_time: float = 0.05
    max_torque: float = 3000.0
    dt: float = 0.01
    cut_drive: bool = True
    output_names: tuple[str, ...] = field(init=False)
    published_names = tuple(PUBLISHED_UNITS)
    signal_units = PUBLISHED_UNITS

    def __post_init__(self) -> None:
        instance_argument("brake", self.brake, HydraulicBrake)
        if tuple(self.brake.wheels) != WHEELS:
            raise ConfigError(f"rollover stability control brakes the front wheels of {WHEELS}; "
                              f"the brake actuator has {tuple(self.brake.wheels)}")
        positive_argument("ltr_on", self.ltr_on)
        if not self.ltr_on < self.ltr_full <= 1.0:
            raise ParameterError(f"the ratios must satisfy 0 < ltr_on < ltr_full <= 1; got "
                                 f"ltr_on = {self.ltr_on!r}, ltr_full = {self.ltr_full!r}")
        nonnegative_argument("lead_time", self.lead_time, "s")
        if self.lead_time == 0:
            refuse_unused_settings(self, ("rate_filter_time",), "with lead_time = 0")
        self._decay = math.exp(-self.dt / positive_argument("rate_filter_time",
                                                            self.rate_filter_time, "s"))
        positive_argument("max_torque", self.max_torque, "N m")
        positive_argument("dt", self.dt, "s")
        self._brakes = tuple(f"brake_pressure_command_{w}" for w in WHEELS)
        self._drives = tuple(f"drive_torque_{w}" for w in WHEELS) if self.cut_drive else ()
        self.output_names = (*self._brakes, *self._drives)
        self.reads = ("load_transfer_ratio",)
        """What a sample measures."""
        self.demands = self.output_names
        """What a sample reads of the driver (from ``r``)."""
        self.reset()

    @property
    def memory_start(self) -> np.ndarray:
        """The memory after ``reset``: [a ratio was seen, the last LTR, its filtered rate]."""
        return np.zeros(3)

    def sample(self, memory, y, r):
        """One sample on numbers or CasADi symbols: (the next memory's entries, the commands
        and published values).

        Parameters
        ----------
        memory : sequence or casadi.SX
            [a ratio was seen (0 or 1), the last LTR, its filtered rate ρ [1/s]].
        y : mapping
            ``load_transfer_ratio``.
        r : mapping
            The driver's brake pressure commands [Pa] and drive torques [N m] by name.
        """
        ratio = y["load_transfer_ratio"]
        previous = bk.where(memory[0], memory[1], ratio)
        rate = self._decay * memory[2] + (1.0 - self._decay) * (ratio - previous) / self.dt
        predicted = ratio + self.lead_time * rate
        share = bk.clip((bk.abs_(predicted) - self.ltr_on) / (self.ltr_full - self.ltr_on),
                        0.0, 1.0)
        torque = share * self.max_torque
        pressure = torque / self.brake.torque_gain
        right = predicted > 0  # the right side carries more: a left turn, the outer wheel fr
        values = {name: r[name] for name in self._brakes}
        values["brake_pressure_command_fr"] = r["brake_pressure_command_fr"] + bk.where(
            right, pressure, 0.0)
        values["brake_pressure_command_fl"] = r["brake_pressure_command_fl"] + bk.where(
            right, 0.0, pressure)
        values.update({name: (1.0 - share) * r[name] for name in self._drives})
        values.update({"load_transfer_ratio_predicted": predicted,
                       "rollover_brake_torque": torque, "rollover_intervention": share})
        return [1.0, ratio, rate], values
