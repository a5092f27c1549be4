"""Rigid-body vehicle parameters: mass, inertias, geometry, axle stiffnesses, aerodynamics."""

from __future__ import annotations

import math
from dataclasses import dataclass

from vdc.conventions import GRAVITY
from vdc.errors import ParameterError
from vdc.validation import (
    known_fields,
    require_finite_fields,
    require_in_range,
    require_nonnegative,
    require_positive,
)

__all__ = ["VehicleParams"]


@known_fields
@dataclass(frozen=True, kw_only=True)
class VehicleParams:
    """Parameters of a four-wheeled vehicle, SI units.

    The defaults describe a representative mid-size passenger car (front-engined sedan,
    1500 kg, 2.7 m wheelbase, mildly understeering: K ≈ 0.53 deg/g on its Magic Formula
    tyres). They are not a particular production car; the ranges follow Rajamani (2006)
    ch. 2–3 and Jazar (2008) ch. 7–10.
    Use ``dataclasses.replace`` for variants and :mod:`vdc.params.presets` for named sets.
    """

    mass: float = 1500.0
    """Total vehicle mass, m [kg]."""
    sprung_mass: float = 1340.0
    """Sprung (body) mass, m_s [kg]; the rest is the four unsprung corners."""
    yaw_inertia: float = 2500.0
    """Yaw moment of inertia about the centre of gravity, I_z [kg m²]."""
    roll_inertia: float = 550.0
    """Roll moment of inertia of the sprung mass about its roll axis, I_x = I_x,cg + m_s h²
    [kg m²] (at least m_s h²)."""
    pitch_inertia: float = 2100.0
    """Pitch moment of inertia of the sprung mass, I_y [kg m²]."""
    lf: float = 1.2
    """Distance from the centre of gravity to the front axle, l_f [m]."""
    lr: float = 1.5
    """Distance from the centre of gravity to the rear axle, l_r [m]."""
    track_front: float = 1.55
    """Front track width, t_f [m]."""
    track_rear: float = 1.55
    """Rear track width, t_r [m]."""
    cg_height: float = 0.55
    """Height of the centre of gravity above ground, h_cg [m]."""
    roll_center_height: float = 0.10
    """Height of the roll axis under the centre of gravity, h_rc [m]."""
    cornering_stiffness_front: float = 118_420.0
    """Front axle cornering stiffness (both tyres), C_f [N/rad]: the default Magic Formula
    tyre's at the static front wheel load, 2 C_α(F_zf / 2). The nonlinear plants fit their
    tyres to it (:mod:`vdc.tires.axle_tires`)."""
    cornering_stiffness_rear: float = 109_340.0
    """Rear axle cornering stiffness (both tyres), C_r [N/rad]: the default Magic Formula
    tyre's at the static rear wheel load."""
    wheel_radius: float = 0.31
    """Effective rolling radius of each wheel, R [m]."""
    wheel_inertia: float = 1.2
    """Spin inertia of one wheel with its share of brake and driveline, I_w [kg m²]."""
    drag_coefficient: float = 0.30
    """Aerodynamic drag coefficient, C_d [-]."""
    frontal_area: float = 2.2
    """Frontal area, A_F [m²]."""
    air_density: float = 1.225
    """Air density, ρ [kg/m³] (ISA sea level)."""
    rolling_resistance: float = 0.012
    """Rolling resistance coefficient, f_r [-] (force f_r F_z per wheel)."""
    steering_ratio: float = 16.0
    """Handwheel angle per road-wheel steer angle, i_s [-]."""
    roll_stiffness_front: float = 45_000.0
    """Front axle roll stiffness (springs and anti-roll bar), k_φf [N m/rad]."""
    roll_stiffness_rear: float = 35_000.0
    """Rear axle roll stiffness, k_φr [N m/rad]."""
    roll_damping_front: float = 2_500.0
    """Front axle roll damping, c_φf [N m s/rad]."""
    roll_damping_rear: float = 2_000.0
    """Rear axle roll damping, c_φr [N m s/rad]."""

    def __post_init__(self) -> None:
        require_finite_fields(self)
        require_positive(
            self, "mass", "sprung_mass", "yaw_inertia", "roll_inertia", "pitch_inertia",
            "lf", "lr", "track_front", "track_rear", "cg_height",
            "cornering_stiffness_front", "cornering_stiffness_rear", "wheel_radius",
            "wheel_inertia", "steering_ratio", "air_density",
        )
        require_nonnegative(
            self, "drag_coefficient", "frontal_area", "rolling_resistance",
            "roll_stiffness_front", "roll_stiffness_rear", "roll_damping_front",
            "roll_damping_rear",
        )
        require_in_range(self, "sprung_mass", 0.0, self.mass, open_lower=True)
        require_in_range(self, "roll_center_height", 0.0, self.cg_height, open_upper=True)
        about_roll_axis = self.sprung_mass * self.roll_arm**2
        if self.roll_inertia < about_roll_axis:
            raise ParameterError(
                f"VehicleParams.roll_inertia is taken about the roll axis and must be at least "
                f"m_s h² = {about_roll_axis:.6g} kg m² (parallel-axis theorem: I_x = I_x,cg + "
                f"m_s h², h = cg_height − roll_center_height = {self.roll_arm:.4g} m); got "
                f"{self.roll_inertia!r}"
            )

    @property
    def wheelbase(self) -> float:
        """Wheelbase L = l_f + l_r [m]."""
        return self.lf + self.lr

    @property
    def weight(self) -> float:
        """Weight m g [N]."""
        return self.mass * GRAVITY

    @property
    def static_load_front(self) -> float:
        """Static front axle load W_f = m g l_r / L [N]."""
        return self.weight * self.lr / self.wheelbase

    @property
    def static_load_rear(self) -> float:
        """Static rear axle load W_r = m g l_f / L [N]."""
        return self.weight * self.lf / self.wheelbase

    @property
    def static_wheel_loads(self) -> tuple[float, float, float, float]:
        """Static normal load of each wheel (fl, fr, rl, rr) [N]: half of its axle load."""
        front, rear = self.static_load_front / 2, self.static_load_rear / 2
        return (front, front, rear, rear)

    @property
    def roll_arm(self) -> float:
        """Height of the centre of gravity above the roll axis, h = h_cg − h_rc [m]."""
        return self.cg_height - self.roll_center_height

    @property
    def roll_stiffness_share_front(self) -> float:
        """Front share of the total roll stiffness k_φf / (k_φf + k_φr) [-] (0.5 if both 0)."""
        total = self.roll_stiffness_front + self.roll_stiffness_rear
        return self.roll_stiffness_front / total if total > 0 else 0.5

    @property
    def aero_drag_factor(self) -> float:
        """½ ρ C_d A_F [kg/m]: aerodynamic drag = factor · (v_x − v_wind)² (lecture slide 89)."""
        return 0.5 * self.air_density * self.drag_coefficient * self.frontal_area

    @property
    def yaw_radius_of_gyration(self) -> float:
        """k_z = sqrt(I_z / m) [m]; k_z² / (l_f l_r) ≈ 1 for most cars."""
        return math.sqrt(self.yaw_inertia / self.mass)
