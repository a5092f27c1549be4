"""The built-in scenario suite, as the tables a scenario file holds.

Each entry is exactly what ``examples/scenarios/NAME.toml`` contains (``vdc scenarios --export
DIR`` writes them), read by the same strict parser. Requirements are those of the tests
(``tests/``) and of the standards in ``docs/simulation.md``, ``docs/slip_control.md`` and
``docs/esc.md``; scenarios without a requirement (the uncontrolled sine with dwell, the step
steer, the ride) are informational.
"""

from __future__ import annotations

from vdc.metrics import FMVSS126_DISPLACEMENT_LIMIT, FMVSS126_RATIO_LIMITS
from vdc.tires.magic_formula import LateralCoefficients

__all__ = ["BUILTIN_TABLES"]

STOPPING_BOUND = 1.15
"""Stopping distance over the ideal v²/(2 μ g) that ABS must stay below."""
LOCK_LIMIT = 0.05
"""[s] longest wheel lock allowed under ABS."""
TCS_SENSOR_SPEED_KPH = 10.0
"""[km/h] from which a TCS on wheel-speed sensors is judged on slip: a 48-tooth wheel gives an
edge every 14 ms there, every 40 ms at 1 m/s."""
SPLIT_MU_YAW_RATE = 0.15
"""[rad/s] largest yaw rate on split μ with the driver holding the lane."""
ABS_PLANT_STEP = 5e-4
"""[s] the wheel's low-speed slip stiffness needs it (docs/slip_control.md)."""
STIFF_REAR_A3 = 1.5 * LateralCoefficients().a3
"""Rear cornering-stiffness factor a3 of the ISO 4138 car: 1.5 × the SAE 870421 set."""

SEDAN = {"preset": "midsize_sedan"}
MAGIC_FORMULA = {"model": "magic_formula"}
MF61_TIR = {"model": "tir", "file": "MagicFormula61_Parameters"}
"""The MF 6.1 tyre of MFeval's sample .tir file, shipped with vdc (vdc/tires/data/SOURCES.md)."""
PLANAR = {"model": "planar"}
PLANAR_WITH_BRAKES = {"model": "planar", "actuators": ["hydraulic_brake"]}
FULL_VEHICLE_WITH_BRAKES = {"model": "full_vehicle", "actuators": ["hydraulic_brake"]}
"""The 14-DOF car (vdc.plants.FullVehicle) behind the brake hydraulics."""
FULL_CAR = {"preset": "passenger_full_car"}
CLASS_C_ROAD = {"iso8608_class": "C", "length": 300.0, "seed_left": 1, "seed_right": 2}
"""300 m of an ISO 8608 class C road (fixed seeds): longer than a stop from 100 km/h or a
sine with dwell."""


QUARTER_CAR = {"preset": "passenger_quarter_car"}
QUARTER_CAR_ROAD = {"profile": {"iso8608_class": "C", "length": 1300.0, "seed_left": 3,
                                "seed_right": 4}}
"""1300 m of class C: 60 s at 20 m/s, the body mode resolved to 0.017 Hz (fixed seed)."""
PASSIVE_QUARTER_CAR_WK = 1.095
"""[m/s²] W_k RMS of the passive quarter car on that road (scenario ride_quarter_car_passive):
the reference the active and semi-active requirements are stated against."""
BUMP_STOP_CLEARANCE = 0.08
"""[m] travel to the ride plants' bump stops (SuspensionNonlinearity)."""
BUMP_ROAD = {"profile": {"bump_height": 0.08, "bump_length": 2.0, "bump_position": 5.0,
                         "length": 60.0}}
"""An 80 mm, 2 m cosine bump at 36 km/h: a 2 kN LQR meets its bump stop on it."""
SUV = {"preset": "high_cg_suv"}
PLANAR_ROLL = {"model": "planar", "roll": True}
PASSIVE_FULL_CAR_WK = 0.531
"""[m/s²] W_k RMS of the passive full car in scenario ride_class_c."""
PASSIVE_FULL_VEHICLE_WK = 0.535
"""[m/s²] W_k RMS of the passive 14-DOF car (passenger_full_car) held at 72 km/h over the
class C road of ride_class_c (tests/test_full_vehicle.py measures it)."""
RIDE_ROAD = {"profile": {"iso8608_class": "C", "length": 400.0, "seed_left": 1,
                         "seed_right": 2}}
"""The full cars' ISO 8608 class C road: 400 m, 20 s at 72 km/h."""
PASSIVE_FISHHOOK_ROLL_DEG = 4.79
"""[deg] peak roll of the passive high_cg_suv in the NHTSA fishhook at 80 km/h."""
PASSIVE_FULL_VEHICLE_FISHHOOK_ROLL_DEG = 7.291
"""[deg] peak roll of the passive 14-DOF sedan (passenger_full_car) in the same fishhook
(tests/test_full_vehicle.py measures it)."""
TARGET_UNDERSTEER_DEG_PER_G = 1.0
"""[deg/g] what torque vectoring moves the ISO 4138 car's understeer gradient to (1.67 without
it, scenario constant_radius)."""
UNDERSTEER_TOLERANCE_DEG_PER_G = 0.1
"""[deg/g] how close to the target the measured gradient must come."""
ESC_SERIES_BRAKE_EFFORT = 1146.6
"""[bar s] what the brake-only LQR ESC spends on the FMVSS 126 series (scenario
esc_lqr_sine_with_dwell): the coordinator must spend less."""
WEAK_MOTORS = 300.0
"""[N m] at the wheel: motors too weak to hold the series alone, so the coordinator brakes."""
PASSIVE_STEP_STEER_SIDE_SLIP = 0.01496
"""[rad] peak |β| of the passive sedan in the ISO 7401 step steer of scenario step_steer."""
PASSIVE_STEP_STEER_YAW_RATE = 0.1812
"""[rad/s] its yaw rate at the end of the run (settled)."""


def _quarter_car_ride(name: str, description: str, controllers: dict,
                      requirements: dict) -> dict:
    wk = {"compute": "weighted_rms_acceleration_wk", "signal": "body_acceleration",
          **requirements.get("wk", {})}
    travel = {"compute": "rms_value", "signal": "suspension_travel",
              **requirements.get("travel", {})}
    load = {"compute": "dynamic_tire_load", "wheel": "", **requirements.get("load", {})}
    return {
        "name": name, "description": description, "vehicle": QUARTER_CAR,
        "plant": {"model": "quarter_car"},
        "maneuver": {"name": "road_ride", "speed_kph": 72.0, "duration": 60.0},
        "road": QUARTER_CAR_ROAD, "controllers": controllers,
        "metrics": {"wk_weighted_rms_m_s2": wk, "rms_suspension_travel_m": travel,
                    "dynamic_tire_load_ratio": load},
        "figures": {"signals": ["body_acceleration", "suspension_travel", "dynamic_tire_force",
                                "actuator_force"]},
    }


def _bump(name: str, description: str, controller: dict, requirements: dict) -> dict:
    return {
        "name": name, "description": description, "vehicle": QUARTER_CAR,
        "plant": {"model": "quarter_car"},
        "maneuver": {"name": "road_ride", "speed_kph": 36.0, "duration": 1.5},
        "road": BUMP_ROAD, "controllers": {"active": controller},
        "metrics": {
            "max_suspension_travel_m": {"compute": "max_abs", "signal": "suspension_travel",
                                        **requirements.get("travel", {})},
            "max_actuator_force_n": {"compute": "max_abs", "signal": "actuator_force",
                                     **requirements.get("force", {})},
            "rms_body_acceleration_m_s2": {"compute": "rms_value",
                                           "signal": "body_acceleration"},
        },
        "figures": {"signals": ["road_displacement", "suspension_travel", "actuator_force",
                                "body_acceleration"]},
    }


def _fishhook(name: str, description: str, controllers: dict, requirements: dict,
              plant: dict = PLANAR_ROLL, vehicle: dict = SUV) -> dict:
    return {
        "name": name, "description": description, "vehicle": vehicle, "tire": MAGIC_FORMULA,
        "plant": plant, "maneuver": {"name": "nhtsa_fishhook", "entry_speed_kph": 80.0},
        "controllers": controllers,
        "metrics": {
            "wheel_lift_s": {"compute": "wheel_lift", **requirements.get("lift", {})},
            "two_wheel_lift_s": {"compute": "two_wheel_lift", **requirements.get("lift", {})},
            "peak_roll_angle_deg": {"compute": "peak_roll_angle_deg",
                                    **requirements.get("roll", {})},
            "peak_load_transfer_ratio": {"compute": "peak_load_transfer"},
            "rollover_index": {"compute": "rollover_index_peak"},
            "final_speed_m_s": {"compute": "final_value", "signal": "speed"},
        },
        "figures": {"signals": ["steer_front", "roll_angle", "load_transfer_ratio",
                                "normal_load_fr"]},
    }


def _abs(name: str, description: str, mu, split: bool, sensors: bool = False,
         tire: dict = MAGIC_FORMULA, plant: dict = PLANAR_WITH_BRAKES, vehicle: dict = SEDAN,
         road_profile: dict | None = None) -> dict:
    controllers = {"abs": {"type": "rule_based_abs", "yaw_moment_delay": split,
                           "select_low_rear": split}}
    if sensors:
        controllers = {"abs": {"type": "abs_on_sensors", "seed": 0}}
    if split:
        controllers["driver"] = {"type": "preview_driver"}
        metrics = {
            "stopping_distance_m": {"compute": "stopping_distance"},
            "max_yaw_rate_rad_s": {"compute": "max_abs", "signal": "yaw_rate",
                                   "while_faster_than_kph": 15.0,
                                   "at_most": SPLIT_MU_YAW_RATE},
            "max_lateral_offset_m": {"compute": "max_abs", "signal": "y_position"},
        }
        signals = ["vx", "yaw_rate", "y_position", "brake_pressure_fl", "brake_pressure_fr"]
    else:
        metrics = {
            "stopping_distance_m": {"compute": "stopping_distance"},
            "distance_over_ideal": {"compute": "stopping_distance_over_ideal",
                                    "at_most": STOPPING_BOUND},
            "longest_lock_s": {"compute": "longest_wheel_lock", "at_most": LOCK_LIMIT},
        }
        signals = ["vx", "braking_slip_fl", "brake_pressure_fl", "wheel_speed_fl"]
        if sensors:
            signals = ["vx", "vx_estimate", "wheel_speed_fl", "wheel_speed_measured_fl",
                       "braking_slip_fl", "brake_pressure_fl"]
    return {
        "name": name, "description": description, "vehicle": vehicle, "tire": tire,
        "plant": plant,
        "maneuver": {"name": "pedal_braking", "speed_kph": 100.0, "pressure_bar": 150.0,
                     "start": 0.2, "rise_time": 0.15, "duration": 25.0},
        "road": {"mu": mu, **({"profile": road_profile} if road_profile else {})},
        "controllers": controllers,
        "simulation": {"plant_step_s": ABS_PLANT_STEP, "stop_at_standstill": True},
        "metrics": metrics, "figures": {"signals": signals},
    }


def _abs_full_vehicle(name: str, description: str, road_profile: dict | None) -> dict:
    """Rule-based ABS on the 14-DOF car, on a smooth road (held to the stopping bound) or on
    a rough one (reported: the bound is the smooth road's)."""
    table = _abs(name, description, 0.9, split=False, plant=FULL_VEHICLE_WITH_BRAKES,
                 vehicle=FULL_CAR, road_profile=road_profile)
    if road_profile is not None:
        del table["metrics"]["distance_over_ideal"]["at_most"]
    table["metrics"]["front_load_variation"] = {"compute": "wheel_load_variation",
                                                "wheel": "fl"}
    table["figures"]["signals"] = ["vx", "braking_slip_fl", "brake_pressure_fl",
                                   "normal_load_fl"]
    return table


def _full_car_h2(name: str, description: str, plant: dict, passive_wk: float) -> dict:
    """The full-car H2 suspension at 72 km/h over the full cars' class C road, on FullCar or
    on the 14-DOF car (with tyres, held at its speed by the speed driver)."""
    vehicle_plant = plant["model"] == "full_vehicle"
    metrics = {
        "wk_weighted_rms_m_s2": {"compute": "weighted_rms_acceleration_wk",
                                 "at_most": 0.8 * passive_wk},
        "rms_roll_acceleration": {"compute": "rms_value", "signal": "roll_acceleration"},
        "rms_pitch_acceleration": {"compute": "rms_value", "signal": "pitch_acceleration"},
        "dynamic_tire_load_ratio": {"compute": "dynamic_tire_load", "wheel": "fl",
                                    "at_most": 1 / 3},
    }
    controllers = {"h2": {"type": "h2_suspension"}}
    if vehicle_plant:
        metrics["final_speed_m_s"] = {"compute": "final_value", "signal": "vx"}
        controllers["speed"] = {"type": "speed_driver"}
    return {
        "name": name, "description": description, "vehicle": FULL_CAR,
        **({"tire": MAGIC_FORMULA} if vehicle_plant else {}), "plant": plant,
        "maneuver": {"name": "road_ride", "speed_kph": 72.0, "duration": 10.0},
        "road": RIDE_ROAD, "controllers": controllers, "metrics": metrics,
        "figures": {"signals": ["heave_acceleration", "roll_acceleration",
                                "actuator_force_fl", "suspension_travel_fl"]},
    }


def _tcs(name: str, description: str, controller: dict, judged_from_kph: float) -> dict:
    slip_error = {"compute": "traction_slip_error", "at_most": 0.05}
    if judged_from_kph:
        slip_error["while_faster_than_kph"] = judged_from_kph
    return {
        "name": name, "description": description,
        "vehicle": SEDAN, "tire": MAGIC_FORMULA, "plant": PLANAR,
        "maneuver": {"name": "split_mu_launch", "drive_torque": 2000.0, "duration": 4.0},
        "controllers": {"tcs": controller},
        "simulation": {"integrator": "cvodes"},
        "metrics": {
            "acceleration_m_s2": {"compute": "launch_acceleration"},
            "share_of_traction_limit": {"compute": "share_of_traction_limit", "at_least": 0.8},
            "max_slip_error": slip_error,
        },
        "figures": {"signals": ["vx", "wheel_speed_fl", "wheel_speed_fr", "drive_torque_fl",
                                "brake_torque_fl"]},
    }


def _cone_test(name: str, description: str, speed_kph: float) -> dict:
    """A cone test driven by the preview driver at its standard speed, held by the speed
    driver: no cone hit."""
    return {
        "name": name, "description": description,
        "vehicle": SEDAN, "tire": MAGIC_FORMULA, "plant": PLANAR,
        "maneuver": {"name": name, "speed_kph": speed_kph},
        "controllers": {"driver": {"type": "preview_driver"},
                        "speed": {"type": "speed_driver"}},
        "metrics": {
            "cone_hits": {"compute": "cones_hit", "at_most": 0.0},
            "max_path_deviation_m": {"compute": "max_path_deviation"},
            "max_lateral_acceleration": {"compute": "max_abs",
                                         "signal": "lateral_acceleration"},
        },
        "figures": {"signals": ["steer_front", "lateral_acceleration", "y_position",
                                "yaw_rate"]},
    }


def _esc_series(name: str, description: str, upper: str, allocation: str) -> dict:
    return {
        "name": name, "description": description, "vehicle": SEDAN, "tire": MAGIC_FORMULA,
        "plant": PLANAR_WITH_BRAKES, "maneuver": {"name": "fmvss126_series"},
        "controllers": {"esc": {"type": "esc", "upper": upper, "allocation": allocation}},
        "metrics": _esc_series_metrics(),
        "figures": {"signals": ["steer_front", "yaw_rate", "brake_pressure_fl",
                                "brake_pressure_fr"]},
    }


def _esc_series_metrics(displacement: bool = True) -> dict:
    """The FMVSS 126 series' metrics; the lateral displacement a requirement only on the
    standard's (dry) road."""
    return {
        "base_amplitude_deg": {"compute": "base_amplitude_deg"},
        "runs": {"compute": "series_runs"},
        "max_ratio_at_1_00": {"compute": "series_max_ratio_at_1_00",
                              "at_most": FMVSS126_RATIO_LIMITS[1.00]},
        "max_ratio_at_1_75": {"compute": "series_max_ratio_at_1_75",
                              "at_most": FMVSS126_RATIO_LIMITS[1.75]},
        "min_lateral_displacement_m": {
            "compute": "series_min_lateral_displacement",
            **({"at_least": FMVSS126_DISPLACEMENT_LIMIT} if displacement else {})},
        "brake_effort_bar_s": {"compute": "series_brake_effort"},
    }


BUILTIN_TABLES: dict[str, dict] = {table["name"]: table for table in (
    _abs("abs_dry", "Rule-based ABS, straight braking from 100 km/h on μ = 0.9 (ideal "
         "measurement: the true vx and wheel speeds).", 0.9, split=False),
    _abs("abs_ice", "Rule-based ABS, straight braking from 100 km/h on μ = 0.2 (ideal "
         "measurement).", 0.2, split=False),
    _abs("abs_dry_on_sensors", "Rule-based ABS on μ = 0.9 closed on wheel-speed, IMU and "
         "pressure sensors and the vehicle-speed estimate (no true vx in the loop).", 0.9,
         split=False, sensors=True),
    {
        "name": "abs_regen",
        "description": "Regenerative braking blended with the friction brakes in front of "
                       "ABS, front motors of 1.2 kN m and 80 kW: straight braking from 100 "
                       "km/h on μ = 0.3; regeneration hands over to the friction brakes once "
                       "ABS acts. Stops within 1.15 × the ideal distance with no wheel lock; "
                       "the energy returned is reported.",
        "vehicle": SEDAN, "tire": MAGIC_FORMULA,
        "plant": {"model": "planar", "actuators": ["electric_motor", "hydraulic_brake"]},
        "maneuver": {"name": "pedal_braking", "speed_kph": 100.0, "pressure_bar": 150.0,
                     "start": 0.2, "rise_time": 0.15, "duration": 25.0},
        "road": {"mu": 0.3},
        "controllers": {"brakes": {"type": "regenerative_braking"}},
        "simulation": {"plant_step_s": ABS_PLANT_STEP, "stop_at_standstill": True},
        "metrics": {
            "stopping_distance_m": {"compute": "stopping_distance"},
            "distance_over_ideal": {"compute": "stopping_distance_over_ideal",
                                    "at_most": STOPPING_BOUND},
            "longest_lock_s": {"compute": "longest_wheel_lock", "at_most": LOCK_LIMIT},
            "regenerated_energy_kj": {"compute": "regenerated_energy_kj"},
            "regenerated_share": {"compute": "regenerated_share"},
        },
        "figures": {"signals": ["vx", "regen_torque_fl", "brake_pressure_fl",
                                "braking_slip_fl"]},
    },
    _abs("abs_dry_tir", "Rule-based ABS on μ = 0.9 on the MF 6.1 tyres of a .tir file with "
         "steady slips: the reference of abs_dry_transient_tires.", 0.9, split=False,
         tire=MF61_TIR, plant={**PLANAR_WITH_BRAKES, "cornering_stiffness": "tires"}),
    _abs("abs_dry_transient_tires", "abs_dry_tir with transient tyres: each tyre's forces "
         "follow its slips over the .tir file's relaxation lengths (σ_κ 0.26-0.33 m, σ_α "
         "0.34-0.43 m at the sedan's static wheel loads), so the ABS cycles against a "
         "lagging force. Stops within 1.15 × the ideal distance with no wheel lock; compare "
         "abs_dry_tir for what the lag costs.", 0.9, split=False, tire=MF61_TIR,
         plant={**PLANAR_WITH_BRAKES, "cornering_stiffness": "tires", "transient_tires": True}),
    _abs_full_vehicle("abs_full_vehicle", "Rule-based ABS on the 14-DOF car (its suspension "
                      "carries the tyre loads, the body pitches), μ = 0.9 from 100 km/h on a "
                      "smooth road: within 1.15 × the ideal distance, no wheel lock; the "
                      "reference of abs_full_vehicle_class_c.", None),
    _abs_full_vehicle("abs_full_vehicle_class_c", "abs_full_vehicle over an ISO 8608 class C "
                      "road: the wheel loads swing by half their static value, and the "
                      "rule-based ABS (tuned on smooth roads, no rough-road detection) takes "
                      "the wheel decelerations for locking wheels and holds the pressure low. "
                      "No wheel lock; the distance, its ratio to the ideal and the front "
                      "wheel's load variation reported against the smooth road's.",
                      CLASS_C_ROAD),
    _abs("abs_ice_on_sensors", "Rule-based ABS on μ = 0.2 on sensors and the speed estimate.",
         0.2, split=False, sensors=True),
    _abs("abs_split_mu", "Rule-based ABS with yaw-moment delay and select-low on split μ "
         "(0.9 left / 0.2 right), driver holding the lane (ideal measurement).",
         {"fl": 0.9, "rl": 0.9, "fr": 0.2, "rr": 0.2}, split=True),
    _tcs("tcs_split_mu_launch", "TCS launch on split μ (0.2 / 0.9), front drive, against the "
         "traction limit (ideal measurement: the true vx and wheel speeds).",
         {"type": "traction_control"}, 0.0),
    _tcs("tcs_split_mu_launch_on_sensors", "TCS launch on split μ closed on wheel-speed "
         "sensors, the IMU and the speed estimate: the slip judged from 10 km/h, below which a "
         "pulse wheel cannot resolve it (TCS regulates the speed difference there).",
         {"type": "tcs_on_sensors", "seed": 0}, TCS_SENSOR_SPEED_KPH),
    {
        "name": "sine_with_dwell_no_esc",
        "description": "FMVSS 126 sine with dwell at 180° on the uncontrolled car "
                       "(informational).",
        "vehicle": SEDAN, "tire": MAGIC_FORMULA, "plant": PLANAR,
        "maneuver": {"name": "sine_with_dwell", "amplitude_deg": 180.0},
        "metrics": {
            "ratio_at_1_00": {"compute": "yaw_rate_ratio_at_1_00"},
            "ratio_at_1_75": {"compute": "yaw_rate_ratio_at_1_75"},
            "lateral_displacement_m": {"compute": "lateral_displacement"},
            "stable": {"compute": "stable"},
        },
        "figures": {"signals": ["steer_front", "yaw_rate", "side_slip", "y_position"]},
    },
    _esc_series("esc_lqr_sine_with_dwell", "FMVSS 126 series (1.5 A … 270°) with LQR ESC, "
                "single-wheel braking: ratios ≤ 35 %/20 %, lateral displacement ≥ 1.83 m from "
                "5 A on (ideal measurement: the true β, v_x, v_y, loads).", "lqr",
                "single_wheel"),
    _esc_series("esc_mpc_sine_with_dwell", "FMVSS 126 series with MPC ESC and the QP brake "
                "allocation: the same requirements (ideal measurement).", "mpc", "qp"),
    {
        **_esc_series("esc_lqr_sine_with_dwell_full_vehicle_class_c", "The FMVSS 126 series "
                      "with LQR ESC on the 14-DOF sedan (passenger_full_car) over an ISO 8608 "
                      "class C road, the base amplitude A measured on the level road: ratios "
                      "≤ 35 %/20 %, lateral displacement ≥ 1.83 m (ideal measurement).", "lqr",
                      "single_wheel"),
        "vehicle": FULL_CAR, "plant": FULL_VEHICLE_WITH_BRAKES,
        "road": {"profile": CLASS_C_ROAD},
    },
    {
        "name": "esc_lqr_wet_on_estimates",
        "description": "FMVSS 126 series on a μ = 0.5 road with LQR ESC told nothing: v_x, β, "
                       "v_y, the wheel loads and μ estimated from wheel-speed, IMU, steering "
                       "and pressure sensors. Ratios ≤ 35 %/20 % (the displacement of the "
                       "dry-road standard informational).",
        "vehicle": SEDAN, "tire": MAGIC_FORMULA, "plant": PLANAR_WITH_BRAKES,
        "maneuver": {"name": "fmvss126_series"}, "road": {"mu": 0.5},
        "controllers": {"esc": {"type": "esc_on_estimates", "seed": 0}},
        "metrics": _esc_series_metrics(displacement=False),
        "figures": {"signals": ["yaw_rate", "side_slip", "side_slip_estimate", "mu_estimate"]},
    },
    {
        "name": "esc_lqr_sine_with_dwell_mf61",
        "description": "FMVSS 126 sine with dwell at 270° with LQR ESC on MF 6.1 tyres read "
                       "from a .tir file: ratios ≤ 35 %/20 %, lateral displacement ≥ 1.83 m.",
        "vehicle": SEDAN, "tire": MF61_TIR,
        "plant": {**PLANAR_WITH_BRAKES, "cornering_stiffness": "tires"},
        "maneuver": {"name": "sine_with_dwell", "amplitude_deg": 270.0},
        "controllers": {"esc": {"type": "esc", "upper": "lqr", "allocation": "single_wheel"}},
        "metrics": {
            "ratio_at_1_00": {"compute": "yaw_rate_ratio_at_1_00",
                              "at_most": FMVSS126_RATIO_LIMITS[1.00]},
            "ratio_at_1_75": {"compute": "yaw_rate_ratio_at_1_75",
                              "at_most": FMVSS126_RATIO_LIMITS[1.75]},
            "lateral_displacement_m": {"compute": "lateral_displacement",
                                       "at_least": FMVSS126_DISPLACEMENT_LIMIT},
        },
        "figures": {"signals": ["steer_front", "yaw_rate", "brake_pressure_fl",
                                "brake_pressure_fr"]},
    },
    _cone_test("double_lane_change", "ISO 3888-1 at 80 km/h with the 20 m preview driver: no "
               "cone may be hit.", 80.0),
    _cone_test("slalom", "18 m pylon slalom, 9 cones, at 60 km/h with the 20 m preview driver: "
               "no cone may be hit.", 60.0),
    {
        "name": "constant_radius",
        "description": "ISO 4138 constant radius 100 m to 0.3 g: the gradient of the bicycle "
                       "model within 3 %.",
        "vehicle": SEDAN, "tire": MAGIC_FORMULA,
        "tire_rear": {"model": "magic_formula", "lateral": {"a3": STIFF_REAR_A3}},
        "plant": {**PLANAR, "cornering_stiffness": "tires"},
        "maneuver": {"name": "constant_radius", "radius": 100.0, "start_speed_kph": 20.0,
                     "end_speed_kph": 63.0, "duration": 60.0},
        "controllers": {"driver": {"type": "preview_driver"},
                        "speed": {"type": "speed_driver"}},
        "metrics": {
            "understeer_gradient_deg_per_g": {"compute": "understeer_gradient"},
            "relative_error": {"compute": "understeer_gradient_error", "at_most": 0.03},
        },
        "figures": {"signals": ["steer_front", "lateral_acceleration", "vx"]},
    },
    {
        "name": "constant_radius_torque_vectoring",
        "description": "The ISO 4138 constant radius run of constant_radius with front-axle "
                       "torque vectoring aiming at an understeer gradient of "
                       f"{TARGET_UNDERSTEER_DEG_PER_G} deg/g (the speed driver's drive torque "
                       "split left/right): measured within "
                       f"{UNDERSTEER_TOLERANCE_DEG_PER_G} deg/g of it.",
        "vehicle": SEDAN, "tire": MAGIC_FORMULA,
        "tire_rear": {"model": "magic_formula", "lateral": {"a3": STIFF_REAR_A3}},
        "plant": {**PLANAR, "cornering_stiffness": "tires"},
        "maneuver": {"name": "constant_radius", "radius": 100.0, "start_speed_kph": 20.0,
                     "end_speed_kph": 63.0, "duration": 60.0},
        "controllers": {
            "driver": {"type": "preview_driver", "publish_steer": True},
            "speed": {"type": "speed_driver", "publish_drive": True},
            "tv": {"type": "torque_vectoring", "steer_signal": "driver_steer",
                   "demand_signal": "drive_torque_demand",
                   "understeer_gradient_deg_per_g": TARGET_UNDERSTEER_DEG_PER_G}},
        "metrics": {
            "understeer_gradient_deg_per_g": {
                "compute": "understeer_gradient",
                "at_least": TARGET_UNDERSTEER_DEG_PER_G - UNDERSTEER_TOLERANCE_DEG_PER_G,
                "at_most": TARGET_UNDERSTEER_DEG_PER_G + UNDERSTEER_TOLERANCE_DEG_PER_G},
        },
        "figures": {"signals": ["steer_front", "lateral_acceleration", "drive_torque_fl",
                                "drive_torque_fr"]},
    },
    {
        "name": "sine_with_dwell_torque_vectoring",
        "description": "FMVSS 126 series (1.5 A … 270°) with front-axle torque vectoring alone "
                       "(1.2 kN m and 80 kW per wheel, no braking): ratios ≤ 35 %/20 %, "
                       "lateral displacement ≥ 1.83 m from 5 A on.",
        "vehicle": SEDAN, "tire": MAGIC_FORMULA, "plant": PLANAR,
        "maneuver": {"name": "fmvss126_series"},
        "controllers": {"tv": {"type": "torque_vectoring"}},
        "metrics": {name: metric for name, metric in _esc_series_metrics().items()
                    if name != "brake_effort_bar_s"},
        "figures": {"signals": ["steer_front", "yaw_rate", "drive_torque_fl",
                                "drive_torque_fr"]},
    },
    {
        "name": "sine_with_dwell_coordinator",
        "description": "FMVSS 126 series with the chassis coordinator: front-axle vectoring "
                       f"on motors of only {WEAK_MOTORS:g} N m first, rear steer next, the "
                       "brakes for the rest: ratios ≤ 35 %/20 %, lateral displacement ≥ "
                       "1.83 m from 5 A on, and less braking than the brake-only ESC's "
                       f"{ESC_SERIES_BRAKE_EFFORT} bar s.",
        "vehicle": SEDAN, "tire": MAGIC_FORMULA,
        "plant": {**PLANAR_WITH_BRAKES, "rear_steer": True},
        "maneuver": {"name": "fmvss126_series"},
        "controllers": {"coordinator": {"type": "chassis_coordinator",
                                        "max_motor_torque": WEAK_MOTORS}},
        "metrics": {**_esc_series_metrics(),
                    "brake_effort_bar_s": {"compute": "series_brake_effort",
                                           "at_most": ESC_SERIES_BRAKE_EFFORT}},
        "figures": {"signals": ["yaw_rate", "coordinator_moment_vectoring",
                                "coordinator_moment_rear_steer", "coordinator_moment_brakes"]},
    },
    {
        "name": "step_steer",
        "description": "ISO 7401 step steer at 80 km/h to about 4 m/s² (informational "
                       "response times).",
        "vehicle": SEDAN, "tire": MAGIC_FORMULA, "plant": PLANAR,
        "maneuver": {"name": "step_steer", "amplitude_deg": 25.0},
        "metrics": {
            "yaw_rate_response_time_s": {"compute": "yaw_rate_response_time"},
            "yaw_rate_overshoot": {"compute": "yaw_rate_overshoot"},
            "steady_lateral_acceleration": {"compute": "final_value",
                                            "signal": "lateral_acceleration"},
        },
        "figures": {"signals": ["steer_front", "yaw_rate", "lateral_acceleration"]},
    },
    {
        "name": "step_steer_rear_steer",
        "description": "The step steer of step_steer with active rear-wheel steering and its "
                       "front-steer overlay (zero-side-slip feed-forward, LQR feedback): peak "
                       "side slip at most a quarter of the passive car's "
                       f"{PASSIVE_STEP_STEER_SIDE_SLIP} rad, steady yaw rate within 10 % of "
                       f"its {PASSIVE_STEP_STEER_YAW_RATE} rad/s.",
        "vehicle": SEDAN, "tire": MAGIC_FORMULA, "plant": {**PLANAR, "rear_steer": True},
        "maneuver": {"name": "step_steer", "amplitude_deg": 25.0},
        "controllers": {"rws": {"type": "rear_wheel_steering", "front_overlay": True}},
        "metrics": {
            "peak_side_slip_rad": {"compute": "max_abs", "signal": "side_slip",
                                   "at_most": round(0.25 * PASSIVE_STEP_STEER_SIDE_SLIP, 6)},
            "steady_yaw_rate_rad_s": {"compute": "final_value", "signal": "yaw_rate",
                                      "at_least": round(0.9 * PASSIVE_STEP_STEER_YAW_RATE, 6),
                                      "at_most": round(1.1 * PASSIVE_STEP_STEER_YAW_RATE, 6)},
            "peak_rear_steer_rad": {"compute": "max_abs", "signal": "steer_rear"},
            "yaw_rate_response_time_s": {"compute": "yaw_rate_response_time"},
        },
        "figures": {"signals": ["steer_front", "steer_rear", "side_slip", "yaw_rate"]},
    },
    {
        "name": "ride_class_c",
        "description": "Full car at 72 km/h over an ISO 8608 class C road, 10 s "
                       "(informational ride numbers).",
        "vehicle": {"preset": "passenger_full_car"}, "plant": {"model": "full_car"},
        "maneuver": {"name": "road_ride", "speed_kph": 72.0, "duration": 10.0},
        "road": RIDE_ROAD,
        "metrics": {
            "wk_weighted_rms_m_s2": {"compute": "weighted_rms_acceleration_wk"},
            "rms_suspension_travel_m": {"compute": "rms_value",
                                        "signal": "suspension_travel_fl"},
            "dynamic_tire_load_ratio": {"compute": "dynamic_tire_load", "wheel": "fl"},
        },
        "figures": {"signals": ["heave_acceleration", "suspension_travel_fl",
                                "dynamic_tire_force_fl"]},
    },
    _full_car_h2("ride_full_car_h2", "Full car at 72 km/h over the class C road of "
                 "ride_class_c with the full-car H2 active suspension (3 kN actuators): W_k "
                 f"RMS at least 20 % below the passive car's {PASSIVE_FULL_CAR_WK} m/s², RMS "
                 "dynamic tyre load at most a third of the static load.",
                 {"model": "full_car"}, PASSIVE_FULL_CAR_WK),
    _full_car_h2("ride_full_vehicle_h2", "The full-car H2 active suspension of "
                 "ride_full_car_h2 (designed on the car's suspension) acting on the 14-DOF car, "
                 "held at 72 km/h by the speed driver over the same class C road: W_k RMS at "
                 f"least 20 % below the passive 14-DOF car's {PASSIVE_FULL_VEHICLE_WK} m/s², "
                 "RMS dynamic tyre load at most a third of the static load.",
                 {"model": "full_vehicle"}, PASSIVE_FULL_VEHICLE_WK),
    _quarter_car_ride(
        "ride_quarter_car_passive", "Passive quarter car at 72 km/h over 1300 m of ISO 8608 "
        "class C (informational: the reference of the ride controllers).", {}, {}),
    _quarter_car_ride(
        "ride_quarter_car_skyhook", "Continuous semi-active skyhook (damper 300–4000 N s/m, "
        "30 Hz valve) on the class C road: W_k RMS at least 15 % below the passive car's "
        f"{PASSIVE_QUARTER_CAR_WK} m/s².",
        {"sky": {"type": "hook_damping", "mode": "continuous"}},
        {"wk": {"at_most": 0.85 * PASSIVE_QUARTER_CAR_WK}}),
    _quarter_car_ride(
        "ride_quarter_car_h2", "H2 (LQR) active suspension, 3 kN actuator, on the class C "
        f"road: W_k RMS at least 30 % below the passive car's {PASSIVE_QUARTER_CAR_WK} m/s², "
        "3σ travel inside the 80 mm to the bump stops, RMS dynamic tyre load at most a third "
        "of the static load.",
        {"h2": {"type": "h2_suspension"}},
        {"wk": {"at_most": 0.70 * PASSIVE_QUARTER_CAR_WK},
         "travel": {"at_most": BUMP_STOP_CLEARANCE / 3}, "load": {"at_most": 1 / 3}}),
    _bump("bump_h2_saturated", "The H2 suspension limited to 2 kN over an 80 mm, 2 m bump at "
          "36 km/h (informational: it meets its bump stop, past 80 mm of travel).",
          {"type": "h2_suspension", "max_force": 2000.0}, {}),
    _bump("bump_mpc_preview", "The predictive suspension with 0.15 s of road preview, 2 kN, "
          "over the bump that drives the saturated H2 into its bump stop: travel inside the "
          "80 mm, force inside 2 kN.",
          {"type": "suspension_mpc", "preview": True, "max_force": 2000.0},
          {"travel": {"at_most": BUMP_STOP_CLEARANCE}, "force": {"at_most": 2000.0 + 1e-6}}),
    _fishhook("fishhook_passive", "NHTSA fishhook at 80 km/h (6.5 × the 0.3 g handwheel angle) "
              "on the tall high_cg_suv without roll control (informational: it lifts a "
              "wheel).", {}, {}),
    _fishhook("fishhook_active_bar", "The NHTSA fishhook of fishhook_passive with the active "
              "anti-roll bars (60 % front): no wheel lift, peak roll at most half the passive "
              f"car's {PASSIVE_FISHHOOK_ROLL_DEG}°.",
              {"bar": {"type": "active_anti_roll_bar", "front_share": 0.6}},
              {"lift": {"at_most": 0.0},
               "roll": {"at_most": 0.5 * PASSIVE_FISHHOOK_ROLL_DEG}}),
    _fishhook("fishhook_full_vehicle_active_bar", "The NHTSA fishhook of fishhook_passive on "
              "the 14-DOF sedan (passenger_full_car: its suspension carries the loads; "
              f"passive, it rolls {PASSIVE_FULL_VEHICLE_FISHHOOK_ROLL_DEG}° and lifts a wheel) "
              "with the active anti-roll bars acting through the bars' moments: no wheel lift, "
              "peak roll at most half the passive car's.",
              {"bar": {"type": "active_anti_roll_bar", "front_share": 0.6}},
              {"lift": {"at_most": 0.0},
               "roll": {"at_most": 0.5 * PASSIVE_FULL_VEHICLE_FISHHOOK_ROLL_DEG}},
              plant={"model": "full_vehicle"}, vehicle=FULL_CAR),
    _fishhook("fishhook_rollover_control", "The NHTSA fishhook of fishhook_passive with "
              "rollover stability control (the outer front wheel braked on the predicted "
              "load-transfer ratio, through the hydraulic brake): no wheel lift.",
              {"rsc": {"type": "rollover_stability_control"}}, {"lift": {"at_most": 0.0}},
              plant={**PLANAR_ROLL, "actuators": ["hydraulic_brake"]}),
)}
"""Scenario name → its tables."""
