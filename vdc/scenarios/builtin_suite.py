"""The built-in scenario suite: one function per scenario, each stating its requirements.

Requirements are those of the tests (``tests/``) and of the standards in
``docs/simulation.md`` and ``docs/slip_control.md``; scenarios without a requirement (the
uncontrolled sine with dwell) are informational.
"""

from __future__ import annotations

import numpy as np

from controllers.abs_rule import RuleBasedABS
from controllers.esc import ESC
from controllers.tcs import TractionControl
from vdc import cornering, simulate
from vdc.closed_loop import Standstill
from vdc.conventions import GRAVITY, WHEELS, traction_slip
from vdc.driver import PreviewDriver, SpeedDriver
from vdc.fmvss126 import sine_with_dwell_run, sine_with_dwell_series
from vdc.maneuvers import Maneuver, maneuver
from vdc.metrics import (
    FMVSS126_DISPLACEMENT_LIMIT,
    FMVSS126_RATIO_LIMITS,
    circle_understeer_gradient,
    cone_hits,
    dynamic_tire_load_ratio,
    ideal_stopping_distance,
    longest_lock,
    path_deviation,
    rms,
    sine_with_dwell_metrics,
    step_response_metrics,
    stopping_distance,
    weighted_rms_acceleration,
)
from vdc.paths import Path
from vdc.plants import FullCar, HydraulicBrake, PlanarVehicle, series
from vdc.plants.actuators import BAR
from vdc.roads import iso8608_profile, wheel_road_inputs
from vdc.scenarios import Check, Scenario, ScenarioResult
from vdc.tires import MagicFormula
from vdc.tires.magic_formula import LateralCoefficients
from vdc.tires.peak_slip import peak_slip

__all__ = ["BUILTIN"]

KPH = 1 / 3.6
BRAKE_START = 0.2
ABS_PLANT_DT = 5e-4  # [s] the wheel's low-speed slip stiffness needs it (docs/slip_control.md)
STOPPING_BOUND = 1.15
LOCK_LIMIT = 0.05
SPLIT_MU_YAW_RATE = 0.15


def _peak_friction(car: PlanarVehicle, mu: float) -> float:
    loads = (car.vehicle.static_load_front / 2, car.vehicle.static_load_rear / 2)
    return float(np.mean([abs(peak_slip(car.tire, fz, mu).force) / fz for fz in loads]))


def _abs_braking(mu_per_wheel: dict, driver: bool, split_options: bool):
    car = PlanarVehicle()
    signals = {f"brake_pressure_command_{w}": (
        lambda t: 150 * BAR * np.clip((t - BRAKE_START) / 0.15, 0, 1)) for w in WHEELS}
    signals.update({f"mu_{w}": mu_per_wheel[w] for w in WHEELS})
    controllers = {"abs": RuleBasedABS(vehicle=car.vehicle, yaw_moment_delay=split_options,
                                       select_low_rear=split_options)}
    if driver:
        line = np.arange(-10.0, 400.0, 0.1)
        controllers["driver"] = PreviewDriver(Path(line, 0 * line, np.zeros((0, 2)), "lane"))
    run = simulate(series(HydraulicBrake(), car), controllers,
                   Maneuver("braking", signals, 25.0, 100 * KPH),
                   stop=[Standstill("speed")], plant_dt=ABS_PLANT_DT)
    return car, run


def _abs_uniform(mu: float) -> ScenarioResult:
    car, run = _abs_braking(dict.fromkeys(WHEELS, mu), driver=False, split_options=False)
    distance = stopping_distance(run.time, run["speed"], BRAKE_START)
    ratio = distance / ideal_stopping_distance(100 * KPH, _peak_friction(car, mu))
    lock = max(longest_lock(run.time, run[f"longitudinal_slip_{w}"], run["vx"]) for w in WHEELS)
    return ScenarioResult(
        f"abs_mu_{mu:g}", {"stopping_distance_m": distance, "distance_over_ideal": ratio,
                           "longest_lock_s": lock},
        [Check("distance_over_ideal", ratio, "<=", STOPPING_BOUND),
         Check("longest_lock_s", lock, "<=", LOCK_LIMIT)],
        {"run": run}, ("vx", "braking_slip_fl", "brake_pressure_fl", "wheel_speed_fl"))


def abs_dry() -> ScenarioResult:
    """Rule-based ABS, straight braking from 100 km/h on μ = 0.9."""
    return _abs_uniform(0.9)


def abs_ice() -> ScenarioResult:
    """Rule-based ABS, straight braking from 100 km/h on μ = 0.2."""
    return _abs_uniform(0.2)


def abs_split_mu() -> ScenarioResult:
    """Rule-based ABS with yaw-moment delay and select-low on split μ (0.9 / 0.2), driver."""
    _, run = _abs_braking({"fl": 0.9, "rl": 0.9, "fr": 0.2, "rr": 0.2}, driver=True,
                          split_options=True)
    moving = run["vx"] > 15 * KPH
    yaw = float(np.max(np.abs(run["yaw_rate"][moving])))
    return ScenarioResult(
        "abs_split_mu", {"stopping_distance_m": stopping_distance(run.time, run["speed"],
                                                                  BRAKE_START),
                         "max_yaw_rate_rad_s": yaw,
                         "max_lateral_offset_m": float(np.max(np.abs(run["y_position"])))},
        [Check("max_yaw_rate_rad_s", yaw, "<=", SPLIT_MU_YAW_RATE)],
        {"run": run}, ("vx", "yaw_rate", "y_position", "brake_pressure_fl", "brake_pressure_fr"))


def tcs_split_mu_launch() -> ScenarioResult:
    """TCS launch on split μ (0.2 / 0.9), front drive, against the traction limit."""
    car = PlanarVehicle()
    test = maneuver("split_mu_launch", drive_torque=2000.0, duration=4.0)
    controller = TractionControl(vehicle=car.vehicle)
    run = simulate(car, [controller], test, integrator="cvodes")
    settled = run.time > test.info["launch_start"] + 0.3
    start = int(np.argmax(settled))
    acceleration = (run["vx"][-1] - run["vx"][start]) / (run.time[-1] - run.time[start])
    limit = np.mean([
        abs(peak_slip(car.tire, run["normal_load_fl"][k], 0.2, "traction").force)
        + abs(peak_slip(car.tire, run["normal_load_fr"][k], 0.9, "traction").force)
        for k in range(start, run.time.size, 200)]) / car.vehicle.mass
    errors = [float(np.max(np.abs(np.asarray(traction_slip(
        run[f"wheel_speed_{w}"], car.vehicle.wheel_radius, run["vx"]))[settled]
        - controller.target))) for w in ("fl", "fr")]
    return ScenarioResult(
        "tcs_split_mu_launch", {"acceleration_m_s2": acceleration,
                                "share_of_traction_limit": acceleration / limit,
                                "max_slip_error": max(errors)},
        [Check("share_of_traction_limit", acceleration / limit, ">=", 0.8),
         Check("max_slip_error", max(errors), "<=", 0.05)],
        {"run": run}, ("vx", "wheel_speed_fl", "wheel_speed_fr", "drive_torque_fl",
                       "brake_torque_fl"))


def sine_with_dwell_no_esc() -> ScenarioResult:
    """FMVSS 126 sine with dwell at 180° on the uncontrolled car (informational)."""
    car = PlanarVehicle()
    test = maneuver("sine_with_dwell", amplitude_deg=180.0, vehicle=car.vehicle)
    run = simulate(car, None, test)
    result = sine_with_dwell_metrics(run.time, run["steer_front"], run["yaw_rate"],
                                     run["x_position"], run["y_position"],
                                     test.info["beginning_of_steer"],
                                     test.info["completion_of_steer"])
    return ScenarioResult(
        "sine_with_dwell_no_esc", {"ratio_at_1_00": result.ratio_at_1_00,
                                   "ratio_at_1_75": result.ratio_at_1_75,
                                   "lateral_displacement_m": result.lateral_displacement,
                                   "stable": float(result.stable)},
        [], {"run": run}, ("steer_front", "yaw_rate", "side_slip", "y_position"))


def _esc_series(name: str, upper: str, allocation: str) -> ScenarioResult:
    """The FMVSS 126 series at 80 km/h with ESC; the run at 270° kept for the figures."""
    car = PlanarVehicle()
    plant = series(HydraulicBrake(), car)
    design = car.bicycle_parameters()

    def make_esc():
        return {"esc": ESC(design, upper=upper, allocation=allocation)}

    result = sine_with_dwell_series(plant, car.vehicle, make_esc)
    worst = result.worst()
    _, run = sine_with_dwell_run(plant, car.vehicle, result.amplitudes[-1], make_esc())
    return ScenarioResult(
        name, {"base_amplitude_deg": result.base_amplitude, "runs": len(result.amplitudes),
               "max_ratio_at_1_00": worst["ratio_at_1_00"],
               "max_ratio_at_1_75": worst["ratio_at_1_75"],
               "min_lateral_displacement_m": worst["lateral_displacement"]},
        [Check("max_ratio_at_1_00", worst["ratio_at_1_00"], "<=", FMVSS126_RATIO_LIMITS[1.00]),
         Check("max_ratio_at_1_75", worst["ratio_at_1_75"], "<=", FMVSS126_RATIO_LIMITS[1.75]),
         Check("min_lateral_displacement_m", worst["lateral_displacement"], ">=",
               FMVSS126_DISPLACEMENT_LIMIT)],
        {"run": run}, ("steer_front", "yaw_rate", "brake_pressure_fl", "brake_pressure_fr"))


def esc_lqr_sine_with_dwell() -> ScenarioResult:
    """FMVSS 126 series (1.5 A … 270°) with LQR ESC, single-wheel braking: ratios ≤ 35 %/20 %,
    lateral displacement ≥ 1.83 m from 5 A on."""
    return _esc_series("esc_lqr_sine_with_dwell", "lqr", "single_wheel")


def esc_mpc_sine_with_dwell() -> ScenarioResult:
    """FMVSS 126 series with MPC ESC and the QP brake allocation: the same requirements."""
    return _esc_series("esc_mpc_sine_with_dwell", "mpc", "qp")


def double_lane_change() -> ScenarioResult:
    """ISO 3888-1 at 80 km/h with a 12 m preview driver: no cone may be hit."""
    car = PlanarVehicle()
    test = maneuver("double_lane_change", speed_kph=80.0)
    driver = PreviewDriver(test.path, preview_distance=12.0, kp=0.04, ki=0.0)
    run = simulate(car, {"driver": driver, "speed": SpeedDriver()}, test)
    hits = cone_hits(run["x_position"], run["y_position"], run["yaw_angle"], test.path.cones)
    largest, _ = path_deviation(run["x_position"], run["y_position"], test.path)
    return ScenarioResult(
        "double_lane_change", {"cone_hits": hits, "max_path_deviation_m": largest,
                               "max_lateral_acceleration": float(np.max(np.abs(
                                   run["lateral_acceleration"])))},
        [Check("cone_hits", hits, "<=", 0)],
        {"run": run}, ("steer_front", "lateral_acceleration", "y_position", "yaw_rate"))


def constant_radius() -> ScenarioResult:
    """ISO 4138 constant radius 100 m to 0.3 g: the gradient of the bicycle model within 3 %."""
    rear = MagicFormula(lateral=LateralCoefficients(a3=1.5 * LateralCoefficients().a3))
    car = PlanarVehicle(tire_rear=rear)
    test = maneuver("constant_radius", radius=100.0, start_speed_kph=20.0, end_speed_kph=63.0,
                    duration=60.0)
    run = simulate(car, {"driver": PreviewDriver(test.path), "speed": SpeedDriver()}, test)
    gradient = circle_understeer_gradient(run["steer_front"], run["yaw_rate"], run["vx"],
                                          run["lateral_acceleration"], car.vehicle.wheelbase,
                                          mask=run.time > 5.0)
    expected = cornering.understeer_gradient(car.bicycle_parameters())
    error = abs(gradient.linear_range / expected - 1)
    return ScenarioResult(
        "constant_radius", {"understeer_gradient_deg_per_g": np.degrees(gradient.linear_range)
                            * GRAVITY, "relative_error": error},
        [Check("relative_error", error, "<=", 0.03)],
        {"run": run}, ("steer_front", "lateral_acceleration", "vx"))


def step_steer() -> ScenarioResult:
    """ISO 7401 step steer at 80 km/h to about 4 m/s² (informational response times)."""
    car = PlanarVehicle()
    run = simulate(car, None, maneuver("step_steer", amplitude_deg=25.0, vehicle=car.vehicle))
    yaw = step_response_metrics(run.time, run["steer_front"], run["yaw_rate"])
    return ScenarioResult(
        "step_steer", {"yaw_rate_response_time_s": yaw.response_time,
                       "yaw_rate_overshoot": yaw.overshoot,
                       "steady_lateral_acceleration": float(run["lateral_acceleration"][-1])},
        [], {"run": run}, ("steer_front", "yaw_rate", "lateral_acceleration"))


def ride_class_c() -> ScenarioResult:
    """Full car at 72 km/h over an ISO 8608 class C road, 10 s (informational ride numbers)."""
    plant = FullCar()
    speed = 20.0
    left = iso8608_profile("C", length=400.0, seed=1)
    right = iso8608_profile("C", length=400.0, seed=2)
    inputs = wheel_road_inputs(left, speed, plant.params.vehicle.wheelbase, right)
    run = simulate(plant, None, inputs, t_final=10.0)
    loads = plant.static_tire_loads
    return ScenarioResult(
        "ride_class_c", {
            "wk_weighted_rms_m_s2": weighted_rms_acceleration(run.time,
                                                              run["heave_acceleration"]),
            "rms_suspension_travel_m": rms(run["suspension_travel_fl"]),
            "dynamic_tire_load_ratio": dynamic_tire_load_ratio(run["dynamic_tire_force_fl"],
                                                               loads[0])},
        [], {"run": run}, ("heave_acceleration", "suspension_travel_fl",
                           "dynamic_tire_force_fl"))


BUILTIN = {s.name: s for s in (
    Scenario("abs_dry", abs_dry.__doc__, abs_dry),
    Scenario("abs_ice", abs_ice.__doc__, abs_ice),
    Scenario("abs_split_mu", abs_split_mu.__doc__, abs_split_mu),
    Scenario("tcs_split_mu_launch", tcs_split_mu_launch.__doc__, tcs_split_mu_launch),
    Scenario("sine_with_dwell_no_esc", sine_with_dwell_no_esc.__doc__, sine_with_dwell_no_esc),
    Scenario("esc_lqr_sine_with_dwell", esc_lqr_sine_with_dwell.__doc__,
             esc_lqr_sine_with_dwell),
    Scenario("esc_mpc_sine_with_dwell", esc_mpc_sine_with_dwell.__doc__,
             esc_mpc_sine_with_dwell),
    Scenario("double_lane_change", double_lane_change.__doc__, double_lane_change),
    Scenario("constant_radius", constant_radius.__doc__, constant_radius),
    Scenario("step_steer", step_steer.__doc__, step_steer),
    Scenario("ride_class_c", ride_class_c.__doc__, ride_class_c),
)}
"""The built-in suite by name."""
