"""The unit and plausible range of every number a scenario file can set.

A scenario setting is a constructor argument of a plant, parameter set, tyre, manoeuvre or
controller. Inside vdc every one of them is a plain SI number (or carries its unit in its name:
``speed_kph``, ``pressure_bar``, ``amplitude_deg``); a file may write that number or a quantity
with its unit (``build_rate = "1500 bar/s"``), converted here, at the edge
(:mod:`vdc.scenarios.quantities`). Each setting also has a range a real car or test lies in, so
that a number typed in another unit than the one the setting takes (1500 meant as bar/s, read
as Pa/s) is refused with its unit named instead of running another car.

A setting is looked up by its name: one name means one quantity everywhere in vdc (the table
below is checked against every settable number by the tests, and ``docs/settings.md`` is
generated from it).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

__all__ = ["SETTINGS", "Setting", "settings_markdown", "setting_for", "unit_comment"]


@dataclass(frozen=True)
class Setting:
    """A setting's unit (as pint writes it; ``"-"``: dimensionless) and plausible range.

    Parameters
    ----------
    unit : str
        The unit, as pint writes it (``"-"``: dimensionless).
    low, high : float
        The plausible range, in the unit.
    meaning : str
        What the setting is, in words.
    """

    unit: str
    low: float
    high: float
    meaning: str

    def contains(self, value: float) -> bool:
        """Whether ``value`` (in :attr:`unit`) is plausible.

        Parameters
        ----------
        value : float
            A value in the setting's unit.
        """
        return self.low <= value <= self.high

    def describe_range(self) -> str:
        """The range as text, with the unit."""
        unit = "" if self.unit == "-" else f" {self.unit}"
        return f"{self.low:g} to {self.high:g}{unit}"


def _s(unit: str, low: float, high: float, meaning: str) -> Setting:
    return Setting(unit, low, high, meaning)


INF = math.inf
MF_COEFFICIENT = _s("-", -1e5, 1e5, "coefficient of the lecture's Magic Formula fit (its "
                                     "formula sets the unit: kN and deg inputs)")

SETTINGS: dict[str, Setting] = {
    # ---- vehicle parameters (VehicleParams)
    "mass": _s("kg", 50.0, 60_000.0, "vehicle mass m"),
    "sprung_mass": _s("kg", 20.0, 60_000.0, "sprung mass m_s"),
    "unsprung_mass": _s("kg", 5.0, 2_000.0, "unsprung mass per corner m_u"),
    "yaw_inertia": _s("kg*m**2", 10.0, 1e6, "yaw inertia I_z"),
    "roll_inertia": _s("kg*m**2", 5.0, 1e6, "roll inertia I_x"),
    "pitch_inertia": _s("kg*m**2", 10.0, 1e6, "pitch inertia I_y"),
    "lf": _s("m", 0.2, 10.0, "CG to front axle l_f"),
    "lr": _s("m", 0.2, 10.0, "CG to rear axle l_r"),
    "track_front": _s("m", 0.3, 4.0, "front track t_f"),
    "track_rear": _s("m", 0.3, 4.0, "rear track t_r"),
    "cg_height": _s("m", 0.05, 4.0, "CG height h"),
    "roll_center_height": _s("m", 0.0, 3.0, "roll axis under the CG h_rc"),
    "cornering_stiffness_front": _s("N/rad", 5e3, 3e6, "front axle cornering stiffness C_f"),
    "cornering_stiffness_rear": _s("N/rad", 5e3, 3e6, "rear axle cornering stiffness C_r"),
    "wheel_radius": _s("m", 0.1, 1.5, "wheel radius R"),
    "wheel_inertia": _s("kg*m**2", 0.05, 100.0, "wheel spin inertia I_w"),
    "drag_coefficient": _s("-", 0.0, 2.0, "aerodynamic drag coefficient C_d"),
    "frontal_area": _s("m**2", 0.0, 15.0, "frontal area A"),
    "air_density": _s("kg/m**3", 0.5, 1.5, "air density ρ"),
    "rolling_resistance": _s("-", 0.0, 0.1, "rolling resistance coefficient f_r"),
    "steering_ratio": _s("-", 1.0, 50.0, "handwheel to road-wheel ratio i_s"),
    "roll_stiffness_front": _s("N*m/rad", 0.0, 1e7, "front roll stiffness"),
    "roll_stiffness_rear": _s("N*m/rad", 0.0, 1e7, "rear roll stiffness"),
    "roll_damping_front": _s("N*m*s/rad", 0.0, 1e6, "front roll damping"),
    "roll_damping_rear": _s("N*m*s/rad", 0.0, 1e6, "rear roll damping"),
    # ---- ride parameters
    "spring_stiffness": _s("N/m", 1e3, 1e7, "suspension spring rate k_s"),
    "damping": _s("N*s/m", 0.0, 1e5, "suspension damping c_s"),
    "tire_stiffness": _s("N/m", 1e4, 1e8, "tyre vertical stiffness k_t"),
    "tire_damping": _s("N*s/m", 0.0, 1e5, "tyre vertical damping c_t"),
    "anti_roll_bar_front": _s("N*m/rad", 0.0, 1e7, "front anti-roll bar roll stiffness"),
    "anti_roll_bar_rear": _s("N*m/rad", 0.0, 1e7, "rear anti-roll bar roll stiffness"),
    "bump_stop_clearance": _s("m", 0.0, 0.5, "travel before the bump stop"),
    "bump_stop_stiffness": _s("N/m", 0.0, 1e8, "bump stop rate"),
    "rebound_ratio": _s("-", 0.05, 20.0, "rebound over compression damping"),
    "spring_progression": _s("1/m^2", 0.0, 1e5, "rise of the spring rate with travel"),
    # ---- plants and actuators
    "load_transfer_time_constant": _s("s", 1e-4, 1.0, "load-transfer lag τ"),
    "v_min": _s("m/s", 1e-4, 5.0, "low-speed regularisation of the slips"),
    "roll_angle_limit": _s("rad", 1e-3, 1.0, "roll angle up to which the roll model holds"),
    "relaxation_length_longitudinal": _s("m", 0.0, 5.0, "transient tyre's relaxation length "
                                         "σ_κ (0: steady)"),
    "relaxation_length_lateral": _s("m", 0.0, 5.0, "transient tyre's relaxation length σ_α "
                                    "(0: steady)"),
    "build_rate": _s("Pa/s", 1e6, 1e10, "brake pressure build rate"),
    "dump_rate": _s("Pa/s", 1e6, 1e10, "brake pressure dump rate"),
    "max_pressure": _s("Pa", 1e6, 5e7, "largest brake pressure"),
    "time_constant": _s("s", 1e-4, 1.0, "actuator lag"),
    "torque_gain": _s("N*m/Pa", 1e-6, 1e-2, "brake torque per pressure"),
    # ---- tyres
    "cornering_stiffness": _s("N/rad", 1e3, 1e6, "tyre cornering stiffness C_α"),
    "longitudinal_stiffness": _s("N", 1e3, 2e6, "tyre longitudinal slip stiffness C_κ"),
    "cornering_stiffness_coefficient": _s("-", 0.5, 100.0, "C_α / F_z"),
    "longitudinal_stiffness_coefficient": _s("-", 0.5, 100.0, "C_κ / F_z"),
    "pneumatic_trail": _s("m", 0.0, 0.2, "pneumatic trail"),
    "trail_zero_slip": _s("-", 0.0, 1.0, "pneumatic trail at zero slip over the contact length"),
    "contact_half_length": _s("m", 0.01, 0.5, "half length of the contact patch a"),
    "adhesion_reduction": _s("s/m", 0.0, 0.2, "Dugoff road adhesion reduction ε_r"),
    "nominal_load": _s("N", 100.0, 1e5, "nominal tyre load F_z0"),
    "initial_slope_1": _s("N", 1e3, 2e6, "TMeasy initial slope at F_z0"),
    "initial_slope_2": _s("N", 1e3, 4e6, "TMeasy initial slope at 2 F_z0"),
    "peak_force_1": _s("N", 10.0, 2e5, "TMeasy peak force at F_z0"),
    "peak_force_2": _s("N", 10.0, 4e5, "TMeasy peak force at 2 F_z0"),
    "sliding_force_1": _s("N", 10.0, 2e5, "TMeasy sliding force at F_z0"),
    "sliding_force_2": _s("N", 10.0, 4e5, "TMeasy sliding force at 2 F_z0"),
    "peak_slip_1": _s("-", 1e-3, 2.0, "TMeasy peak slip at F_z0"),
    "peak_slip_2": _s("-", 1e-3, 2.0, "TMeasy peak slip at 2 F_z0"),
    "sliding_slip_1": _s("-", 1e-3, 5.0, "TMeasy sliding slip at F_z0"),
    "sliding_slip_2": _s("-", 1e-3, 5.0, "TMeasy sliding slip at 2 F_z0"),
    "reference_friction": _s("-", 0.05, 2.0, "friction of a .tir file's test surface"),
    "shape": _s("-", 0.1, 5.0, "Magic Formula shape factor C"),
    **{f"a{i}": MF_COEFFICIENT for i in range(1, 9)},
    # ---- road friction
    "mu": _s("-", 0.01, 2.0, "road friction μ"),
    "mu_before": _s("-", 0.01, 2.0, "road friction before the jump"),
    "mu_after": _s("-", 0.01, 2.0, "road friction after the jump"),
    "mu_left": _s("-", 0.01, 2.0, "road friction under the left wheels"),
    "mu_right": _s("-", 0.01, 2.0, "road friction under the right wheels"),
    "assumed_mu": _s("-", 0.01, 2.0, "road friction a controller assumes"),
    # ---- manoeuvres
    "speed_kph": _s("km/h", 0.0, 400.0, "test speed"),
    "start_speed_kph": _s("km/h", 0.0, 400.0, "speed at the start"),
    "end_speed_kph": _s("km/h", 0.0, 400.0, "speed at the end"),
    "entry_speed_kph": _s("km/h", 1.0, 400.0, "entry speed"),
    "amplitude_deg": _s("deg", -3600.0, 3600.0, "handwheel amplitude"),
    "rate_deg_s": _s("deg/s", 0.1, 5000.0, "handwheel rate"),
    "max_handwheel_deg": _s("deg", 1.0, 3600.0, "handwheel range"),
    "pressure_bar": _s("bar", 0.0, 500.0, "driver's brake pressure"),
    "frequency_hz": _s("Hz", 1e-3, 50.0, "steer frequency"),
    "start_hz": _s("Hz", 1e-3, 50.0, "sweep start frequency"),
    "end_hz": _s("Hz", 1e-3, 50.0, "sweep end frequency"),
    "cycles": _s("-", 0.1, 1000.0, "steer cycles"),
    "duration": _s("s", 1e-3, 86_400.0, "manoeuvre duration"),
    "start": _s("s", 0.0, 3600.0, "time the manoeuvre acts"),
    "rise_time": _s("s", 1e-3, 60.0, "ramp time"),
    "jump_time": _s("s", 0.0, 3600.0, "time of the friction jump"),
    "after": _s("s", 0.0, 60.0, "run time after the steer"),
    "dwell": _s("s", 0.0, 10.0, "dwell time"),
    "hold": _s("s", 0.0, 60.0, "hold time"),
    "sweep_time": _s("s", 0.1, 3600.0, "sweep duration"),
    "brake_torque": _s("N*m", 0.0, 50_000.0, "brake torque per wheel"),
    "drive_torque": _s("N*m", 0.0, 50_000.0, "drive torque"),
    "radius": _s("m", 1.0, 10_000.0, "turn radius"),
    "spacing": _s("m", 1.0, 200.0, "cone spacing"),
    "vehicle_width": _s("m", 0.5, 4.0, "vehicle width for the cone lane"),
    "lane_length": _s("m", 1.0, 100_000.0, "length of the test lane"),
    # ---- controllers
    "dt": _s("s", 1e-5, 1.0, "controller sample time"),
    "deceleration_threshold": _s("m/s**2", 0.5, 500.0, "ABS wheel deceleration threshold"),
    "acceleration_threshold": _s("m/s**2", 0.5, 500.0, "ABS wheel re-acceleration threshold"),
    "acceleration_time_constant": _s("s", 0.0, 1.0, "low-pass of the wheel acceleration"),
    "slip_release": _s("-", 1e-3, 1.0, "ABS release slip"),
    "slip_minimum": _s("-", 0.0, 1.0, "ABS slip below which deceleration alone holds"),
    "reapply_fraction": _s("-", 1e-3, 10.0, "reapply rate over the build rate"),
    "yaw_moment_rate": _s("Pa/s", 1e5, 1e10, "growth of the allowed front pressure "
                                             "difference"),
    "min_speed": _s("m/s", 0.0, 30.0, "speed below which the controller stands aside"),
    "target": _s("-", 1e-3, 1.0, "slip target"),
    "slip_floor_speed": _s("m/s", 0.0, 20.0, "speed below which TCS regulates a speed "
                                             "difference"),
    "engine_gain": _s("N*m/s", 0.0, 1e8, "TCS engine integral gain (per unit slip)"),
    "brake_gain": _s("N*m/s", 0.0, 1e8, "TCS brake integral gain (per unit slip)"),
    "engine_kp": _s("N*m", 0.0, 1e7, "TCS engine proportional gain (per unit slip)"),
    "brake_kp": _s("N*m", 0.0, 1e7, "TCS brake proportional gain (per unit slip)"),
    "torque_rate_limit": _s("N*m/s", 1.0, 1e7, "engine torque rate limit"),
    "max_torque": _s("N*m", 1.0, 1e5, "largest torque"),
    "max_force": _s("N", 1.0, 1e6, "largest actuator force"),
    "max_moment": _s("N*m", 1.0, 1e6, "largest anti-roll bar moment"),
    "stroke": _s("m", 1e-3, 1.0, "suspension stroke"),
    "kp": _s("N*s", 0.0, 1e7, "speed driver proportional gain (N m of wheel torque per m/s)"),
    "ki": _s("N", 0.0, 1e7, "speed driver integral gain (N m of wheel torque per m)"),
    "brake_share_front": _s("-", 0.0, 1.0, "front share of the driver's braking"),
    "preview_distance": _s("m", 0.5, 500.0, "driver preview distance"),
    "lag_fraction": _s("-", 0.0, 10.0, "driver look-ahead over the side-slip time constant"),
    "curvature_feedback": _s("-", 0.0, 100.0, "driver curvature-error gain"),
    "curvature_integral": _s("1/s", 0.0, 1000.0, "driver curvature-error integral gain"),
    "sky_damping": _s("N*s/m", 0.0, 1e6, "skyhook damping"),
    "ground_damping": _s("N*s/m", 0.0, 1e6, "groundhook damping"),
    "relative_damping": _s("N*s/m", 0.0, 1e6, "passive share of the damping"),
    "damper_bandwidth": _s("Hz", 0.1, 1e4, "damper valve bandwidth"),
    "feedforward": _s("-", 0.0, 5.0, "share of the anti-roll feed-forward"),
    "front_share": _s("-", 0.0, 1.0, "front share of the anti-roll moment"),
    "dead_band": _s("rad/s", 0.0, 5.0, "ESC activation dead band on the yaw-rate error"),
    "exit_band": _s("rad/s", 0.0, 5.0, "ESC exit band on the yaw-rate error"),
    "exit_time": _s("s", 0.0, 10.0, "time inside the exit band before ESC stands aside"),
    "moment_weight": _s("1/(N*m)**2", 0.0, 1e6, "LQR / MPC weight R on the yaw moment"),
    "reference_bound_factor": _s("-", 0.1, 1.5, "share of μ g / v_x the reference may reach"),
    "max_rear_steer": _s("rad", 0.0, 0.3, "largest rear-wheel steer angle"),
    "max_rear_steer_rate": _s("rad/s", 1e-3, 10.0, "largest rear-wheel steer rate"),
    "max_front_overlay": _s("rad", 1e-3, 0.3, "largest active front-steer overlay"),
    "tau": _s("s", 1e-3, 2.0, "time constant of the yaw-rate reference"),
    "steer_weight": _s("1/rad**2", 1e-6, 1e8, "LQR weight R on a steer command"),
    "ltr_on": _s("-", 0.05, 1.0, "load-transfer ratio from which rollover control acts"),
    "ltr_full": _s("-", 0.05, 1.0, "load-transfer ratio of full rollover intervention"),
    "lead_time": _s("s", 0.0, 1.0, "prediction horizon of the load-transfer ratio"),
    "rate_filter_time": _s("s", 1e-4, 1.0, "time constant of the load-transfer rate filter"),
    "understeer_gradient_deg_per_g": _s("deg/g_0", 0.0, 10.0, "target understeer gradient"),
    "max_motor_torque": _s("N*m", 0.0, 1e5, "largest motor torque at a wheel"),
    "max_motor_power": _s("W", 1.0, 1e7, "largest motor power at a wheel"),
    "max_motor_torque_rate": _s("N*m/s", 1.0, 1e8, "largest motor torque rate at a wheel"),
    "max_brake_torque": _s("N*m", 0.0, 1e5, "largest brake torque of a wheel"),
    "rear_steer_cost": _s("-", 1e-3, 1e3, "rear steer's cost against the vectoring's"),
    "fade_start_speed": _s("m/s", 0.1, 30.0, "speed below which regeneration fades"),
    "fade_end_speed": _s("m/s", 0.0, 30.0, "speed at which regeneration is gone"),
    "handover_time": _s("s", 1e-3, 2.0, "time a motor's braking share ramps in or out"),
    "bandwidth": _s("Hz", 0.1, 1e4, "an electric motor's torque bandwidth"),
}
"""Setting name → its unit and plausible range."""


def setting_for(name: str) -> Setting | None:
    """The unit and range of the setting ``name`` (None for a setting that is no number).

    Parameters
    ----------
    name : str
        The setting's key.
    """
    return SETTINGS.get(name)


def unit_comment(name: str) -> str | None:
    """The unit to write beside a number of the setting ``name`` in an exported file: none
    where it is dimensionless, unknown or already in the name (``speed_kph``).

    Parameters
    ----------
    name : str
        The setting's key.
    """
    setting = SETTINGS.get(name)
    if setting is None or setting.unit == "-" or name.endswith(
            ("_kph", "_deg", "_deg_s", "_bar", "_hz")):
        return None
    return setting.unit


def settings_markdown() -> str:
    """``docs/settings.md``: every setting with its unit and plausible range (generated)."""
    lines = [
        "# Scenario settings: units and plausible ranges",
        "",
        "Generated from `vdc/scenarios/setting_units.py` (do not edit by hand; regenerate with",
        "`python -c \"from vdc.scenarios.setting_units import settings_markdown as m; "
        "print(m(), end='')\" > docs/settings.md`).",
        "",
        "A number in a scenario file is read in the unit below; a string with a unit is",
        "converted to it (`build_rate = \"1500 bar/s\"` is `build_rate = 1.5e8`). A value",
        "outside the plausible range is refused with its unit named. `-`: dimensionless.",
        "",
        "| setting | unit | plausible range | meaning |",
        "|---|---|---|---|",
    ]
    for name in sorted(SETTINGS):
        setting = SETTINGS[name]
        lines.append(f"| `{name}` | {setting.unit} | {setting.low:g} to {setting.high:g} | "
                     f"{setting.meaning} |")
    return "\n".join(lines) + "\n"
