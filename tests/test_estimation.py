"""Controllers closed on sensors and estimators: the requirements, judged on the truth."""

from __future__ import annotations

import functools

import numpy as np
import pytest
from quoted_numbers import check_quoted

from controllers.estimation.measured_abs import abs_on_measurements
from controllers.estimation.measured_esc import esc_on_measurements
from controllers.estimation.measured_tcs import tcs_on_measurements
from controllers.estimation.road_friction import RoadFrictionEstimator
from controllers.estimation.side_slip_ekf import SideSlipEKF
from controllers.estimation.side_slip_observer import KinematicSideSlipObserver
from controllers.estimation.vehicle_speed import VehicleSpeedEstimator
from controllers.estimation.wheel_loads import WheelLoadEstimator
from controllers.slip.abs_rule import RuleBasedABS
from controllers.yaw.esc import ESC
from vdc import simulate
from vdc.conventions import WHEELS, traction_slip
from vdc.errors import ConfigError, ParameterError
from vdc.maneuvers import STEER_START, SWD_DWELL, SWD_FREQUENCY, Maneuver, maneuver
from vdc.maneuvers.fmvss126 import sine_with_dwell_run, sine_with_dwell_series, sine_with_dwell_test
from vdc.metrics import ideal_stopping_distance, longest_lock, stopping_distance
from vdc.plants import HydraulicBrake, PlanarVehicle, series
from vdc.plants.actuators import BAR
from vdc.sensors import WheelSpeedSensor
from vdc.simulation import Standstill
from vdc.simulation.measured import Measured
from vdc.tires.peak_slip import peak_slip

KPH = 1 / 3.6
SPEED = 100 * KPH
BRAKE_START = 0.2        # [s] the driver's brake onset
PLANT_DT = 5e-4          # [s] as the ideal-measurement ABS tests (wheel stiffness near 12 km/h)
STOPPING_BOUND = 1.15    # acceptance: within 115 % of v²/(2 μ_peak g)
LOCK_LIMIT = 0.05        # acceptance: no wheel locked (κ < −0.9) for > 50 ms above 15 km/h
SPEED_TOLERANCE = 0.03   # acceptance: |v̂ − v| within 3 % of v ...
SPEED_FLOOR = 0.5        # ... or 0.5 m/s, above 15 km/h
SEEDS = range(10)        # acceptance: the sensors' noise at its documented level, 10 seeds

CAR = PlanarVehicle()
PLANT = series(HydraulicBrake(), CAR)


def _peak_friction(mu: float) -> float:
    """The tyre's peak braking friction F_x,max / F_z at the static wheel loads."""
    loads = (CAR.vehicle.static_load_front / 2, CAR.vehicle.static_load_rear / 2)
    return float(np.mean([abs(peak_slip(CAR.tire, fz, mu).force) / fz for fz in loads]))


def _braking(mu: float) -> Maneuver:
    signals = {f"brake_pressure_command_{w}": (
        lambda t: 150 * BAR * np.clip((t - BRAKE_START) / 0.15, 0, 1)) for w in WHEELS}
    signals.update({f"mu_{w}": mu for w in WHEELS})
    return Maneuver("pressure_braking", signals, 25.0, SPEED, info={"brake_start": BRAKE_START})


QUOTED_OVER_IDEAL = {0.9: "abs_on_sensors.largest_over_ideal_mu_90",
                     0.6: "abs_on_sensors.largest_over_ideal_mu_60",
                     0.35: "abs_on_sensors.largest_over_ideal_mu_35",
                     0.2: "abs_on_sensors.largest_over_ideal_mu_20"}
"""The largest stopping distance over the ideal one on each road, as docs/estimation.md
quotes it."""


@pytest.mark.slow
@pytest.mark.parametrize("mu", list(QUOTED_OVER_IDEAL))
def test_abs_on_wheel_speed_sensors_and_the_speed_estimate_stops_short(mu):
    """No true vx in the loop: the ABS reads the estimate, the sensors' wheel speeds and
    pressures (Measured refuses any other read), over 10 sensor seeds."""
    ideal = ideal_stopping_distance(SPEED, _peak_friction(mu))
    over_ideal = []
    for seed in SEEDS:
        controllers = abs_on_measurements(CAR.vehicle, seed=seed)
        assert "vx" not in controllers["abs"].reads
        run = simulate(PLANT, controllers, _braking(mu), stop=[Standstill()], plant_dt=PLANT_DT)
        assert run.stop_reason.startswith("standstill")
        over_ideal.append(stopping_distance(run, signal="vx") / ideal)
        assert over_ideal[-1] <= STOPPING_BOUND, seed
        for wheel in WHEELS:
            assert longest_lock(run.time, run[f"longitudinal_slip_{wheel}"],
                                run["vx"]) <= LOCK_LIMIT, (seed, wheel)
        moving = run["vx"] > 15 * KPH
        error = np.abs(run["vx_estimate"] - run["vx"])[moving]
        allowed = np.maximum(SPEED_TOLERANCE * run["vx"][moving], SPEED_FLOOR)
        assert np.all(error <= allowed), seed
    check_quoted(QUOTED_OVER_IDEAL[mu], max(over_ideal))


def _speed_sample(estimator, speeds, acceleration) -> dict[str, float]:
    """One sample of ``estimator`` on wheel speeds R ω [m/s] (fl, fr, rl, rr) and a_x."""
    radius = estimator.vehicle.wheel_radius
    readings = {f"wheel_speed_measured_{w}": v / radius
                for w, v in zip(WHEELS, speeds, strict=True)}
    return estimator.step(0.0, {}, {**readings,
                                    "longitudinal_acceleration_measured": acceleration})


def test_speed_estimate_follows_the_fastest_wheel_while_braking_and_the_mean_rolling():
    """Direct samples: rolling, the mean wheel; braking, pulled up fast to the fastest wheel
    and down only slowly toward it."""
    estimator = VehicleSpeedEstimator(yaw_rate_signal=None, dt=0.01)
    sample = functools.partial(_speed_sample, estimator)
    assert sample([20.0, 20.0, 21.0, 21.0], 0.0)["vx_estimate"] == pytest.approx(20.5)
    up = sample([22.0, 18.0, 18.0, 18.0], -5.0)["vx_estimate"]
    assert up == pytest.approx(20.45 + (22.0 - 20.45) * (1 - np.exp(-0.01 / 0.01)))
    before = estimator.estimate
    down = sample([15.0, 15.0, 15.0, 15.0], -5.0)["vx_estimate"]
    predicted = before - 0.05
    assert down == pytest.approx(predicted + (15.0 - predicted) * (1 - np.exp(-0.01 / 1.5)))


def test_measured_refuses_reads_it_cannot_give_and_names_it():
    abs_controller = RuleBasedABS()
    with pytest.raises(ConfigError, match=r"does not read 'brake_presure_fl'.*"
                                          r"Did you mean 'brake_pressure_fl'"):
        Measured(abs_controller, {"brake_presure_fl": "brake_pressure_measured_fl"})
    with pytest.raises(ConfigError, match=r"reads \['wheel_speed_fl'"):
        Measured(abs_controller, {"vx": "vx_estimate"})
    with pytest.raises(ConfigError, match="does not name what it reads"):
        Measured(object(), {"vx": "vx_estimate"})


def test_an_estimator_wired_to_a_missing_signal_is_refused_before_the_run():
    with pytest.raises(ConfigError, match=r"'speed' reads 'wheel_speed_measured_fl', which is "
                                          r"no output of Series, schedule, reference"):
        simulate(PLANT, {"speed": VehicleSpeedEstimator()}, _braking(0.9), 0.1)
    controllers = {"wheels": WheelSpeedSensor(),
                   "abs": Measured(RuleBasedABS(), {"vx": "vx_estimat", **{
                       f"wheel_speed_{w}": f"wheel_speed_measured_{w}" for w in WHEELS}},
                       truth=tuple(f"brake_pressure_{w}" for w in WHEELS))}
    with pytest.raises(ConfigError, match="'abs' reads 'vx_estimat'"):
        simulate(PLANT, controllers, _braking(0.9), 0.1)
    with pytest.raises(ParameterError, match="wheel_signals"):
        VehicleSpeedEstimator(wheel_signals=("wheel_speed_measured_fl",))


FRICTION_STEP = 1.5       # [s] the road's μ steps from 0.9 to 0.3 while the ABS brakes
FRICTION_TOLERANCE = 0.05  # acceptance: |μ̂ − μ| ≤ 0.05 ...
FRICTION_SETTLING = 0.5    # ... from 0.5 s after the step on (while braking above 15 km/h)


@pytest.mark.slow
def test_friction_estimate_follows_a_step_from_09_to_03_within_half_a_second():
    """Straight ABS braking on sensors; the road friction estimate reads only the sensors'
    readings and the speed and wheel-load estimates."""
    signals = {f"brake_pressure_command_{w}": (
        lambda t: 150 * BAR * np.clip((t - BRAKE_START) / 0.15, 0, 1)) for w in WHEELS}
    signals.update({f"mu_{w}": (lambda t: np.where(t < FRICTION_STEP, 0.9, 0.3))
                    for w in WHEELS})
    test = Maneuver("friction_step_braking", signals, 25.0, SPEED)
    after, before_step = [], []
    for seed in SEEDS:
        controllers = abs_on_measurements(CAR.vehicle, seed=seed)
        abs_controller = controllers.pop("abs")
        controllers["wheel_loads"] = WheelLoadEstimator(vehicle=CAR.vehicle, dt=0.002)
        controllers["friction"] = RoadFrictionEstimator(vehicle=CAR.vehicle, tire=CAR.tire,
                                                        dt=0.002)
        controllers["abs"] = abs_controller
        run = simulate(PLANT, controllers, test, stop=[Standstill()], plant_dt=PLANT_DT)
        judged = (run["vx"] > 15 * KPH) & (run.time > FRICTION_STEP + FRICTION_SETTLING)
        error = np.abs(run["mu_estimate"] - 0.3)[judged]
        assert np.max(error) <= FRICTION_TOLERANCE, (seed, np.max(error))
        updating = judged & (run["vx"] > 8.0)  # the estimator's min_speed: held below it
        assert np.min(run["mu_confidence"][updating]) > 0.5, seed
        # before the step the ABS keeps the wheels below μ = 0.9's peak slip (0.075 > its
        # 5 % release): the estimate knows the road is high-μ, less closely
        before = (run.time > BRAKE_START + FRICTION_SETTLING) & (run.time < FRICTION_STEP)
        assert np.min(run["mu_estimate"][before]) > 0.8, seed
        after.append(run["mu_estimate"][judged])
        before_step.append(run["mu_estimate"][before])
    after, before_step = np.concatenate(after), np.concatenate(before_step)
    check_quoted("friction_step.largest_error", np.max(np.abs(after - 0.3)))
    check_quoted("friction_step.lowest_after", np.min(after))
    check_quoted("friction_step.highest_after", np.max(after))
    check_quoted("friction_step.lowest_before", np.min(before_step))
    check_quoted("friction_step.highest_before", np.max(before_step))


WET = 0.5                 # acceptance: the FMVSS 126 series on a μ = 0.5 road ...
WET_BASE = 20.6           # [deg] A of the default car (measured on the dry road)
SIDE_SLIP_RMS = 1.0       # [deg] acceptance: the β estimate's RMS error over the dwell
WORST_AMPLITUDES = (103.0, 134.0, 270.0)  # [deg] ≈ 5 A, 6.5 A and the series' largest
RESPONSIVENESS_SHARE = 0.85  # stated: estimates keep 85 % of the displacement told μ gives
HYDRAULIC = series(HydraulicBrake(), CAR)


def _dwell(run) -> np.ndarray:
    """The samples of the 500 ms dwell at the second peak (FMVSS 126)."""
    start = STEER_START + 3 / (4 * SWD_FREQUENCY)
    return (run.time >= start) & (run.time <= start + SWD_DWELL)


def _side_slip_rms_deg(run) -> float:
    error = np.degrees(run["side_slip_estimate"] - run["side_slip"])[_dwell(run)]
    return float(np.sqrt(np.mean(error**2)))


@pytest.mark.slow
def test_esc_on_estimates_passes_the_wet_series_told_nothing():
    """Every amplitude of the series on μ = 0.5 meets the FMVSS 126 yaw-rate ratios with ESC
    reading only sensors and estimates (β, v_x, v_y, F_z and μ estimated; the filter starts
    at μ = 1). The β estimate is within 1° RMS over each dwell."""
    worst_rms = 0.0

    def make():
        return esc_on_measurements(CAR, seed=0)

    series_result = sine_with_dwell_series(HYDRAULIC, CAR.vehicle, make, base=WET_BASE,
                                           mu=WET)
    assert series_result.stable, series_result.to_pandas()
    for amplitude in WORST_AMPLITUDES:
        told = sine_with_dwell_run(HYDRAULIC, CAR.vehicle, amplitude, {
            "esc": ESC(CAR.bicycle_parameters(), assumed_mu=WET)}, mu=WET)[0]
        for seed in SEEDS:
            metrics, run = sine_with_dwell_run(HYDRAULIC, CAR.vehicle, amplitude,
                                               esc_on_measurements(CAR, seed=seed), mu=WET)
            assert metrics.stable, (amplitude, seed, metrics)
            assert metrics.lateral_displacement >= (RESPONSIVENESS_SHARE
                                                    * told.lateral_displacement)
            worst_rms = max(worst_rms, _side_slip_rms_deg(run))
    assert worst_rms <= SIDE_SLIP_RMS


def test_esc_on_estimates_stays_out_of_a_gentle_manoeuvre():
    """Sensor noise and bias do not make ESC brake in a 20° step steer at 80 km/h."""
    test = maneuver("step_steer", amplitude_deg=20.0, vehicle=CAR.vehicle, speed_kph=80.0)
    for seed in (0, 1, 2):
        run = simulate(HYDRAULIC, esc_on_measurements(CAR, seed=seed), test)
        assert max(np.max(run[f"brake_pressure_command_{w}"]) for w in WHEELS) == 0.0


def test_esc_on_estimates_refuses_an_allocation_no_estimate_feeds():
    with pytest.raises(ConfigError, match="lateral forces"):
        esc_on_measurements(CAR, allocation="qp")


class _Published:
    """A block publishing a constant signal (what an estimator would)."""

    dt, output_names = 0.01, ()

    def __init__(self, name: str, value: float) -> None:
        self.published_names, self.value = (name,), value
        self.signal_units = {name: "-"}
        self.dt = 0.002

    def reset(self) -> None:
        """Nothing to forget."""

    def step(self, t, y, r):
        return {self.published_names[0]: self.value}


def test_esc_on_a_friction_signal_runs_as_if_told_that_friction():
    """ESC reading μ = 0.5 from a published signal gives the run of ESC told μ = 0.5 (the
    same bound, the same wheel limits), a second code path for friction_signal."""
    test = sine_with_dwell_test(CAR.vehicle, 134.0, 80.0, WET)
    told = simulate(HYDRAULIC, {"esc": ESC(CAR.bicycle_parameters(), assumed_mu=WET)}, test,
                    fused=False)
    read = simulate(HYDRAULIC, {"mu": _Published("mu_estimate", WET), "esc": ESC(
        CAR.bicycle_parameters(), friction_signal="mu_estimate")}, test)
    np.testing.assert_array_equal(read.states, told.states)
    assert np.any(told["esc_active"])


def test_side_slip_filter_jacobians_are_the_model_steps_derivatives():
    """F = ∂f/∂z and H = ∂h/∂z of the filter equal central differences of the bicycle's own
    RK4 step and outputs (numbers from the plant, not from the filter)."""
    from vdc.plants import NonlinearBicycle

    model = NonlinearBicycle(vehicle=CAR.vehicle, tire=CAR.tire)
    ekf = SideSlipEKF(model=model, dt=0.01)
    z, p = np.array([0.4, 0.25, 0.6]), np.array([22.0, 0.05, 800.0])
    step = model.step_function(0.01)

    def model_values(state):
        x = np.zeros(len(model.state_names))
        x[model.state_names.index("vx")], x[model.state_names.index("vy")] = p[0], state[0]
        x[model.state_names.index("yaw_rate")] = state[1]
        u = {"steer_front": p[1], "yaw_moment": p[2], "longitudinal_force": 0.0, "mu": state[2]}
        x_next, y = (np.asarray(v).ravel() for v in step(x, [u[n] for n in model.input_names]))
        return (np.array([x_next[model.state_names.index("vy")],
                          x_next[model.state_names.index("yaw_rate")], state[2]]),
                np.array([y[model.output_names.index("yaw_rate")],
                          y[model.output_names.index("lateral_acceleration")]]))

    F, H = (np.asarray(ekf._functions[n](z, p)[1]) for n in ("predict", "measure"))
    for column in range(3):
        h = 1e-6 * np.eye(3)[column]
        (f_plus, h_plus), (f_minus, h_minus) = model_values(z + h), model_values(z - h)
        np.testing.assert_allclose(F[:, column], (f_plus - f_minus) / 2e-6, rtol=1e-5,
                                   atol=1e-6)
        np.testing.assert_allclose(H[:, column], (h_plus - h_minus) / 2e-6, rtol=1e-5,
                                   atol=1e-5)


def test_bad_estimator_settings_are_refused_by_name():
    with pytest.raises(ParameterError, match="deepest"):
        RoadFrictionEstimator(excitation=1.0, deepest=0.8)
    with pytest.raises(ParameterError, match="friction_process"):
        SideSlipEKF(friction_process=-0.1)
    with pytest.raises(ParameterError, match="time_constant"):
        WheelLoadEstimator(time_constant=0.0)
    with pytest.raises(ParameterError, match="slow_time_constant"):
        VehicleSpeedEstimator(slow_time_constant=-1.0)


def test_kinematic_observer_settles_at_bias_times_its_time_constant():
    """v̇_y = b − v_y / τ with the model at v_y = 0 (no steer) and a_y − r v_x = b: the
    estimate settles at b τ, the closed form of its bias drift."""
    observer = KinematicSideSlipObserver(time_constant=0.8, dt=0.01)
    readings = {"lateral_acceleration_measured": 0.05 + 0.1 * 20.0,
                "yaw_rate_measured": 0.1, "steer_front_measured": 0.0, "vx_estimate": 20.0}
    for _ in range(2000):
        last = observer.step(0.0, {}, readings)
    assert last["vy_estimate"] == pytest.approx(0.05 * 0.8, rel=1e-6)
    assert last["side_slip_estimate"] == pytest.approx(np.arctan2(0.04, 20.0), rel=1e-6)


def test_both_side_slip_estimates_follow_a_step_steer_on_sensors():
    """40° step steer at 80 km/h (β up to 1.8°) on the IMU's, steering and wheel-speed
    sensors' readings: the EKF within 0.25° RMS, the kinematic observer within 0.4°."""
    test = maneuver("step_steer", amplitude_deg=40.0, vehicle=CAR.vehicle, speed_kph=80.0)
    blocks = esc_on_measurements(CAR)
    controllers = {name: blocks[name] for name in (
        "wheel_speed_sensors", "imu", "steering_sensor", "speed_estimator")}
    controllers["kinematic"] = KinematicSideSlipObserver(
        vehicle=CAR.bicycle_parameters(), side_slip_name="side_slip_kinematic_estimate",
        vy_name="vy_kinematic_estimate")
    controllers["filter"] = SideSlipEKF(model=blocks["side_slip_filter"].model,
                                        yaw_moment_signal=None)
    run = simulate(CAR, controllers, test)

    def rms_deg(name):
        return float(np.degrees(np.sqrt(np.mean((run[name] - run["side_slip"]) ** 2))))

    assert np.degrees(np.max(np.abs(run["side_slip"]))) > 1.5
    assert rms_deg("side_slip_estimate") <= 0.25
    assert rms_deg("side_slip_kinematic_estimate") <= 0.4
    check_quoted("step_steer_on_sensors.peak_side_slip_deg",
                 np.degrees(np.max(np.abs(run["side_slip"]))))
    check_quoted("step_steer_on_sensors.ekf_rms_deg", rms_deg("side_slip_estimate"))
    check_quoted("step_steer_on_sensors.kinematic_rms_deg",
                 rms_deg("side_slip_kinematic_estimate"))


def test_slip_targets_read_from_a_friction_signal_are_the_peak_at_that_friction():
    """SlipPI reading μ̂ = 0.3 per wheel from a published signal runs exactly as SlipPI told
    the peak slip at μ = 0.3 (front and rear loads alike here: the front's peak)."""
    from controllers.slip.slip_control import SlipPI

    front = peak_slip(CAR.tire, CAR.vehicle.static_load_front / 2, 0.3).braking_slip
    rear = peak_slip(CAR.tire, CAR.vehicle.static_load_rear / 2, 0.3).braking_slip
    test = maneuver("straight_braking", speed_kph=60, mu=0.3, duration=1.0)
    reader = SlipPI(CAR.vehicle, friction_signal="mu_estimate", tire=CAR.tire)
    blocks = {f"mu_{w}": _Published(f"mu_estimate_{w}", 0.3) for w in WHEELS}
    run = simulate(CAR, {**blocks, "slip": reader}, test, fused=False)
    for wheel, expected in (("fl", front), ("rr", rear)):
        targets = run[f"braking_slip_reference_{wheel}"][run.time > 0.5]
        assert targets == pytest.approx(expected, abs=2e-3)  # the table's interpolation
    with pytest.raises(ConfigError, match="needs the tyre"):
        SlipPI(CAR.vehicle, friction_signal="mu_estimate")


def test_the_friction_estimate_is_never_below_what_the_car_uses():
    """Cornering at a_y = 0.5 g with no excited source, from a prior of 0.3: the estimate
    rises to the used friction √(a_x² + a_y²)/g (filtered over 0.1 s), and not beyond."""
    estimator = RoadFrictionEstimator(vehicle=CAR.vehicle, tire=CAR.tire, initial=0.3,
                                      loads=False, dt=0.01)
    radius = CAR.vehicle.wheel_radius
    readings = {"vx_estimate": 20.0, "longitudinal_acceleration_measured": 0.0,
                "lateral_acceleration_measured": 0.5 * 9.80665,
                **{f"wheel_speed_measured_{w}": 20.0 / radius for w in WHEELS},
                **{f"brake_pressure_measured_{w}": 0.0 for w in WHEELS}}
    values = [estimator.step(0.01 * k, {}, readings)["mu_estimate"] for k in range(200)]
    assert values[-1] == pytest.approx(0.5, rel=1e-6)
    assert values[9] == pytest.approx(0.5 * (1 - np.exp(-1.0)), rel=1e-9)  # 10 samples = τ
    assert max(values) <= 0.5 + 1e-12


TCS_SLIP_BAND = 0.05       # acceptance: |s − s*| ≤ 0.05 ...
TCS_JUDGED_FROM = 10 * KPH  # ... from 10 km/h: a 48-tooth wheel gives an edge every 14 ms there
TRACTION_SHARE = 0.8       # acceptance: at least 80 % of the traction limit


@pytest.mark.slow
def test_tcs_on_sensors_launches_on_split_mu_near_the_traction_limit():
    """Split-μ launch (0.2 left / 0.9 right) with TCS reading the speed estimate and the
    wheel-speed readings only, 10 seeds. Below 10 km/h the TCS regulates the speed difference
    (slip floor 2 m/s): no pulse wheel resolves 10 % slip at a crawl."""
    test = maneuver("split_mu_launch", drive_torque=2000.0, mu_left=0.2, mu_right=0.9,
                    duration=4.0)
    radius, launch = CAR.vehicle.wheel_radius, test.info["launch_start"]
    shares, slip_errors = [], []
    for seed in SEEDS:
        controllers = tcs_on_measurements(CAR.vehicle, seed=seed)
        assert "vx" not in controllers["tcs"].reads
        run = simulate(CAR, controllers, test, integrator="cvodes")
        settled = run.time > launch + 0.3
        start = int(np.argmax(settled))
        limit = np.mean([
            abs(peak_slip(CAR.tire, run["normal_load_fl"][k], 0.2, "traction").force)
            + abs(peak_slip(CAR.tire, run["normal_load_fr"][k], 0.9, "traction").force)
            for k in range(start, run.time.size, 100)]) / CAR.vehicle.mass
        acceleration = (run["vx"][-1] - run["vx"][start]) / (run.time[-1] - run.time[start])
        assert acceleration >= TRACTION_SHARE * limit, seed
        shares.append(acceleration / limit)
        judged = run["vx"] > TCS_JUDGED_FROM
        for wheel in ("fl", "fr"):
            slip = np.asarray(traction_slip(run[f"wheel_speed_{wheel}"], radius, run["vx"]))
            slip_errors.append(np.max(np.abs(slip[judged] - 0.1)))
            assert slip_errors[-1] <= TCS_SLIP_BAND, (seed, wheel)
    check_quoted("tcs_on_sensors.lowest_share", min(shares))
    check_quoted("tcs_on_sensors.highest_share", max(shares))
    check_quoted("tcs_on_sensors.largest_slip_error", max(slip_errors))


def test_speed_estimate_with_the_driven_wheels_known_follows_the_free_ones():
    """Driving: the undriven (rear) wheels' mean, whatever the driven ones do; below
    low_speed slowly; braking: the fastest rear wheel."""
    estimator = VehicleSpeedEstimator(driven=("fl", "fr"), yaw_rate_signal=None, dt=0.01)
    sample = functools.partial(_speed_sample, estimator)
    assert sample([9.0, 0.0, 5.0, 5.2], 2.0)["vx_estimate"] == pytest.approx(5.1)
    before = estimator.estimate
    predicted = before + 0.02
    value = sample([12.0, 3.0, 5.0, 5.0], 2.0)["vx_estimate"]  # a spinning, a braked wheel
    assert value == pytest.approx(predicted + (5.0 - predicted) * (1 - np.exp(-0.01 / 0.05)))
    with pytest.raises(ParameterError, match="driven"):
        VehicleSpeedEstimator(driven=("fl", "front"))
