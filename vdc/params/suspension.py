"""Suspension parameters: quarter car, one suspension corner, half car and full car."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

from vdc.conventions import GRAVITY
from vdc.params.vehicle import VehicleParams
from vdc.validation import (
    known_fields,
    require_finite_fields,
    require_nonnegative,
    require_positive,
)

__all__ = ["ROLL_AGREEMENT", "ROLL_FIELDS", "FullCarParams", "HalfCarParams",
           "QuarterCarParams", "SuspensionCorner"]

ROLL_AGREEMENT = 0.01
"""Relative gap allowed between a full car's vehicle roll stiffness or damping and its
suspension's (:meth:`FullCarParams.axle_roll_stiffness`, :meth:`FullCarParams.axle_roll_damping`)
for the two to be one car."""
ROLL_FIELDS = ("roll_stiffness_front", "roll_stiffness_rear", "roll_damping_front",
               "roll_damping_rear")
"""The vehicle's roll values that a full car's springs, bars and dampers give."""


@known_fields
@dataclass(frozen=True, kw_only=True)
class QuarterCarParams:
    """Two-mass quarter-car model (lecture slides 109–115; Rajamani ch. 9).

    Defaults: a representative passenger-car corner, body mode near 1.1 Hz and wheel hop near
    11 Hz.
    """

    sprung_mass: float = 335.0
    """Sprung mass carried by the corner, m_s [kg]."""
    unsprung_mass: float = 40.0
    """Unsprung mass (wheel, hub, brake, part of the links), m_u [kg]."""
    spring_stiffness: float = 17_000.0
    """Suspension spring rate at the wheel, k_s [N/m]."""
    damping: float = 1_500.0
    """Suspension damping at the wheel, c_s [N s/m]."""
    tire_stiffness: float = 190_000.0
    """Tyre vertical stiffness, k_t [N/m]."""
    tire_damping: float = 0.0
    """Tyre vertical damping, c_t [N s/m] (usually neglected)."""

    def __post_init__(self) -> None:
        require_finite_fields(self)
        require_positive(self, "sprung_mass", "unsprung_mass", "spring_stiffness", "tire_stiffness")
        require_nonnegative(self, "damping", "tire_damping")

    @property
    def body_frequency(self) -> float:
        """Uncoupled body natural frequency sqrt(k_s k_t / (k_s + k_t) / m_s) / 2π [Hz].

        The body sits on the spring and tyre in series (ride rate).
        """
        ride_rate = self.spring_stiffness * self.tire_stiffness / (
            self.spring_stiffness + self.tire_stiffness
        )
        return math.sqrt(ride_rate / self.sprung_mass) / (2 * math.pi)

    @property
    def wheel_hop_frequency(self) -> float:
        """Uncoupled wheel-hop frequency sqrt((k_s + k_t) / m_u) / 2π [Hz]."""
        return math.sqrt((self.spring_stiffness + self.tire_stiffness) / self.unsprung_mass) / (
            2 * math.pi
        )

    @property
    def body_damping_ratio(self) -> float:
        """Body damping ratio ζ = c_s / (2 sqrt(k_s m_s)) [-]."""
        return self.damping / (2 * math.sqrt(self.spring_stiffness * self.sprung_mass))

    @property
    def static_tire_deflection(self) -> float:
        """Static tyre compression (m_s + m_u) g / k_t [m]."""
        return (self.sprung_mass + self.unsprung_mass) * GRAVITY / self.tire_stiffness


@known_fields
@dataclass(frozen=True, kw_only=True)
class SuspensionCorner:
    """Suspension of one corner, used by the half- and full-car sets."""

    unsprung_mass: float = 40.0
    """Unsprung mass of the corner, m_u [kg]."""
    spring_stiffness: float = 17_000.0
    """Spring rate at the wheel, k_s [N/m]."""
    damping: float = 1_500.0
    """Damping at the wheel, c_s [N s/m]."""
    tire_stiffness: float = 190_000.0
    """Tyre vertical stiffness, k_t [N/m]."""
    tire_damping: float = 0.0
    """Tyre vertical damping, c_t [N s/m]."""

    def __post_init__(self) -> None:
        require_finite_fields(self)
        require_positive(self, "unsprung_mass", "spring_stiffness", "tire_stiffness")
        require_nonnegative(self, "damping", "tire_damping")


@known_fields
@dataclass(frozen=True, kw_only=True)
class HalfCarParams:
    """Half car in the pitch plane: one side of the vehicle, one front and one rear corner.

    It carries half of the vehicle's sprung mass and half of its pitch inertia (lecture
    slides 116–120).
    """

    vehicle: VehicleParams = field(default_factory=VehicleParams)
    """Vehicle mass, inertia and geometry (l_f, l_r)."""
    front: SuspensionCorner = field(default_factory=SuspensionCorner)
    """Front corner."""
    rear: SuspensionCorner = field(default_factory=SuspensionCorner)
    """Rear corner."""

    @property
    def sprung_mass(self) -> float:
        """Sprung mass of the half car, m_s / 2 [kg]."""
        return self.vehicle.sprung_mass / 2

    @property
    def pitch_inertia(self) -> float:
        """Pitch inertia of the half car, I_y / 2 [kg m²]."""
        return self.vehicle.pitch_inertia / 2


@known_fields
@dataclass(frozen=True, kw_only=True)
class FullCarParams:
    """Full car: sprung body (heave, roll, pitch) on four corners (lecture slides 121–128).

    Left and right corners of an axle share one :class:`SuspensionCorner`; the anti-roll bars
    add roll stiffness per axle.
    """

    vehicle: VehicleParams = field(default_factory=VehicleParams)
    """Vehicle mass, inertias and geometry (l_f, l_r, track widths)."""
    front: SuspensionCorner = field(default_factory=SuspensionCorner)
    """Front corners (left and right alike)."""
    rear: SuspensionCorner = field(default_factory=SuspensionCorner)
    """Rear corners (left and right alike)."""
    anti_roll_bar_front: float = 15_000.0
    """Front anti-roll bar stiffness, k_arb,f [N m/rad]."""
    anti_roll_bar_rear: float = 5_000.0
    """Rear anti-roll bar stiffness, k_arb,r [N m/rad]."""

    def __post_init__(self) -> None:
        require_finite_fields(self)
        require_nonnegative(self, "anti_roll_bar_front", "anti_roll_bar_rear")

    def axle_roll_stiffness(self) -> tuple[float, float]:
        """(front, rear) roll stiffness of the springs and bars, k_s t²/2 + k_arb [N m/rad]."""
        v = self.vehicle
        return (self.front.spring_stiffness * v.track_front**2 / 2 + self.anti_roll_bar_front,
                self.rear.spring_stiffness * v.track_rear**2 / 2 + self.anti_roll_bar_rear)

    def axle_roll_damping(self) -> tuple[float, float]:
        """(front, rear) roll damping of the dampers (compression), c_s t²/2 [N m s/rad]."""
        v = self.vehicle
        return (self.front.damping * v.track_front**2 / 2,
                self.rear.damping * v.track_rear**2 / 2)

    def suspension_roll(self) -> dict[str, float]:
        """The vehicle's :data:`ROLL_FIELDS` as the springs, bars and dampers give them
        (:meth:`axle_roll_stiffness`, :meth:`axle_roll_damping`)."""
        return dict(zip(ROLL_FIELDS, (*self.axle_roll_stiffness(), *self.axle_roll_damping()),
                        strict=True))

    def roll_disagreements(self) -> dict[str, tuple[float, float]]:
        """Field → (the vehicle's value, the suspension's) of each roll value that differs
        from the suspension's by more than :data:`ROLL_AGREEMENT`: empty for one car."""
        return {name: (getattr(self.vehicle, name), own)
                for name, own in self.suspension_roll().items()
                if abs(getattr(self.vehicle, name) - own)
                > ROLL_AGREEMENT * max(getattr(self.vehicle, name), own, 1.0)}

    def with_roll_from_suspension(self) -> FullCarParams:
        """The same car with its vehicle's ``roll_stiffness_*`` and ``roll_damping_*`` those
        of its springs, bars and dampers (:meth:`suspension_roll`): what the planar plant's
        roll stands in for, so that the planar and the 14-DOF plants of it are one car."""
        return dataclasses.replace(self, vehicle=dataclasses.replace(
            self.vehicle, **self.suspension_roll()))
