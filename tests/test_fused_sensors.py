"""Loops closed on sensors and estimators fuse: every sensor, the estimators (speed, side-slip
EKF and kinematic observer, wheel loads, road friction), TCS, ESC on a friction estimate and
the Measured wrapper offer symbolic laws whose samples equal their numeric steps, noise
included (drawn in advance from the same seeded stream), and the ABS and TCS chains on
sensors and the ESC chain on estimates run fused as they run numerically, every logged
signal to 1e-9."""

from __future__ import annotations

import math

import casadi as ca
import numpy as np
import pytest
from test_fused_loop import AGREEMENT, _no_python_step, assert_same_run, both_loops

from controllers.estimation.measured_abs import abs_on_measurements
from controllers.estimation.measured_esc import esc_on_measurements
from controllers.estimation.measured_tcs import tcs_on_measurements
from controllers.estimation.road_friction import RoadFrictionEstimator
from controllers.estimation.side_slip_ekf import SideSlipEKF
from controllers.estimation.side_slip_observer import KinematicSideSlipObserver
from controllers.estimation.vehicle_speed import VehicleSpeedEstimator
from controllers.estimation.wheel_loads import WheelLoadEstimator
from controllers.slip.abs_rule import RuleBasedABS
from controllers.slip.friction_estimation import FrictionEstimator
from controllers.slip.tcs import TractionControl
from vdc.conventions import WHEELS
from vdc.errors import ConfigError
from vdc.fmi import export
from vdc.maneuvers import Maneuver, maneuver
from vdc.maneuvers.fmvss126 import sine_with_dwell_test
from vdc.plants import HydraulicBrake, NonlinearBicycle, PlanarVehicle, series
from vdc.plants.actuators import BAR
from vdc.sensors import IMU, BrakePressureSensor, SteeringAngleSensor, WheelSpeedSensor
from vdc.simulation import Standstill
from vdc.simulation.measured import Measured

CAR = PlanarVehicle()
BRAKED_CAR = series(HydraulicBrake(), CAR)
SAMPLES = 400
"""Samples of the sensor-level comparisons."""


def law_samples(block, signals: list[dict], measured: tuple[str, ...]) -> list[np.ndarray]:
    """What ``block``'s symbolic law publishes at each sample of ``signals`` (a dict per
    sample of every signal it reads), with its drawn numbers, after a reset."""
    block.reset()
    law = block.symbolic_law(measured)
    drawn = (law.draws.table(len(signals)) if law.draws is not None
             else np.zeros((len(signals), 0)))
    memory, published = law.memory, []
    for sample, values in enumerate(signals):
        y = [values[name] for name in law.measured]
        r = [*(values[name] for name in law.given), *drawn[sample]]
        memory, _, out = (np.array(v).ravel() for v in law.function(memory, y, r))
        published.append(out)
    return published


def step_samples(block, signals: list[dict], measured: tuple[str, ...]) -> list[np.ndarray]:
    """What ``block``'s numeric step publishes at each sample, after a reset."""
    block.reset()
    published = []
    for sample, values in enumerate(signals):
        y = {name: value for name, value in values.items() if name in measured}
        r = {name: value for name, value in values.items() if name not in measured}
        out = block.step(sample * block.dt, y, r)
        published.append(np.array([out[name] for name in block.published_names]))
    return published


def assert_law_is_step(block, signals, measured) -> None:
    numeric = np.array(step_samples(block, signals, measured))
    symbolic = np.array(law_samples(block, signals, measured))
    assert symbolic.shape == numeric.shape
    np.testing.assert_allclose(symbolic, numeric, rtol=1e-12, atol=1e-12)


def wheel_signals(seed: int = 0) -> list[dict]:
    """Wheel speeds that brake to a lock, spin back up and stop: every branch of the
    edge-timing sensor (edges in a sample, none, the timeout)."""
    rng = np.random.default_rng(seed)
    time = np.arange(SAMPLES) * 0.002
    base = np.clip(80.0 * (1 - time / 0.7), 0.0, None)
    signals = []
    for k, t in enumerate(time):
        lock = 0.0 if 0.25 < t < 0.40 else 1.0  # longer than the timeout
        signals.append({f"wheel_speed_{w}": base[k] * lock * (1 + 0.05 * rng.standard_normal())
                        for w in WHEELS})
    return signals


@pytest.mark.parametrize("sensor", [
    WheelSpeedSensor(seed=4),
    WheelSpeedSensor(seed=5, noise=0.3, latency=0.004, teeth=44, pitch_error=0.01),
], ids=["pitch_errors", "noise_latency"])
def test_the_wheel_speed_sensors_law_is_its_step(sensor):
    assert_law_is_step(sensor, wheel_signals(), tuple(f"wheel_speed_{w}" for w in WHEELS))


def test_the_wheel_speed_sensor_counts_and_times_every_tooth_edge():
    """Independent of the body: a wheel turning at a constant ω passes exactly the edges a
    full revolution holds, and the reading is the mean speed over whole teeth (ω itself)."""
    sensor = WheelSpeedSensor(seed=1, pitch_error=0.0, dt=0.001)
    omega = 2 * math.pi * 5.3
    out = [sensor.step(k * sensor.dt, {f"wheel_speed_{w}": omega for w in WHEELS}, {})
           for k in range(200)]
    readings = np.array([o["wheel_speed_measured_fl"] for o in out[1:]])
    np.testing.assert_allclose(readings, omega, rtol=1e-9)


def test_the_imus_law_is_its_step_with_roll_and_a_lever_arm():
    rng = np.random.default_rng(2)
    names = ("longitudinal_acceleration", "lateral_acceleration", "yaw_rate", "roll_rate",
             "roll_angle")
    signals = [dict(zip(names, rng.normal(0.0, [3, 3, 0.4, 0.2, 0.05]), strict=True))
               for _ in range(SAMPLES)]
    imu = IMU(seed=3, roll=True, offset=(0.4, -0.2, 0.3), latency=0.006)
    assert_law_is_step(imu, signals, names)


@pytest.mark.parametrize("sensor", [
    BrakePressureSensor(seed=7, latency=0.002),
    SteeringAngleSensor(seed=8, noise=0.2 * math.pi / 180),
], ids=["pressure", "steering"])
def test_the_channel_sensors_law_is_its_step(sensor):
    rng = np.random.default_rng(3)
    scale = 0.05 if isinstance(sensor, SteeringAngleSensor) else 80 * BAR
    signals = [{name: scale * abs(rng.standard_normal()) for name in sensor.reads}
               for _ in range(SAMPLES)]
    assert_law_is_step(sensor, signals, tuple(n for n in sensor.reads if "pressure" in n))


def test_a_sensors_drawn_noise_is_the_stream_its_step_draws():
    sensor = BrakePressureSensor(seed=11, resolution=0.0)
    signals = [{name: 10 * BAR for name in sensor.reads}] * 5
    readings = np.array(step_samples(sensor, signals, sensor.reads))
    sensor.reset()
    drawn = sensor.symbolic_law(sensor.reads).draws.table(5)
    np.testing.assert_allclose(readings, 10 * BAR + sensor.noise * drawn, rtol=1e-15)


def test_the_speed_estimators_law_is_its_step_through_faulty_readings():
    """Braking, driving and rolling samples, with a NaN wheel now and then and a NaN first
    sample (no estimate published until a free wheel reads)."""
    estimator = VehicleSpeedEstimator(driven=("fl", "fr"))
    rng = np.random.default_rng(5)
    signals = []
    for k in range(SAMPLES):
        speeds = 60.0 + 5 * rng.standard_normal(4)
        if k == 0 or rng.random() < 0.1:
            speeds[rng.integers(4) if k else slice(2, 4)] = math.nan
        values = {f"wheel_speed_measured_{w}": s for w, s in zip(WHEELS, speeds, strict=True)}
        values["longitudinal_acceleration_measured"] = rng.choice([-8.0, 0.1, 3.0, math.nan])
        values["yaw_rate_measured"] = 0.1 * rng.standard_normal()
        signals.append(values)
    numeric = np.array(step_samples(estimator, signals, ()))
    symbolic = np.array(law_samples(estimator, signals, ()))
    assert math.isnan(numeric[0, 0]) and math.isnan(symbolic[0, 0])
    np.testing.assert_allclose(symbolic[1:], numeric[1:], rtol=1e-13)


def test_measured_rewires_its_controllers_law_to_the_sources():
    """An ABS reading a published speed, a plant output under another name and its own truth:
    the wrapper's law equals its step."""
    abs_ = RuleBasedABS(dt=0.002)
    sources = {"vx": "vx_estimate", **{f"wheel_speed_{w}": f"wheel_speed_measured_{w}"
                                       for w in WHEELS}}
    wrapped = Measured(abs_, sources, truth=tuple(f"brake_pressure_{w}" for w in WHEELS))
    law = wrapped.symbolic_law(("brake_pressure_fl", "brake_pressure_fr", "brake_pressure_rl",
                                "brake_pressure_rr", "vx"))
    assert law.measured == tuple(f"brake_pressure_{w}" for w in WHEELS)
    assert "vx_estimate" in law.given and "vx" not in law.given
    rng = np.random.default_rng(6)
    memory = law.memory
    for k in range(50):
        values = {"vx_estimate": 20.0, **{f"wheel_speed_measured_{w}": 60 * rng.random()
                                          for w in WHEELS},
                  **{f"brake_pressure_{w}": 80 * BAR for w in WHEELS},
                  **{f"brake_pressure_command_{w}": 100 * BAR for w in WHEELS}}
        expected = wrapped.step(k * 0.002, {n: values[n] for n in law.measured}, values)
        memory, commands, _ = law.function(memory, [values[n] for n in law.measured],
                                           [values[n] for n in law.given])
        found = dict(zip(abs_.output_names, np.array(commands).ravel(), strict=True))
        for name in abs_.output_names:
            assert found[name] == pytest.approx(expected[name], rel=1e-13)


def test_the_tcs_law_is_its_step():
    tcs = TractionControl(dt=0.002)
    rng = np.random.default_rng(7)
    signals = [{"vx": 5.0 + k * 0.01, "wheel_speed_fl": 20 + 10 * rng.random(),
                "wheel_speed_fr": 16 + 5 * rng.random(), "drive_torque_fl": 1000.0,
                "drive_torque_fr": 1000.0} for k in range(SAMPLES)]
    law = tcs.symbolic_law(tcs.reads)
    tcs.reset()
    memory = law.memory
    for k, values in enumerate(signals):
        expected = tcs.step(k * tcs.dt, values, values)
        memory, commands, _ = law.function(memory, [values[n] for n in law.measured],
                                           [values[n] for n in law.given])
        np.testing.assert_allclose(np.array(commands).ravel(),
                                   [expected[n] for n in tcs.output_names], rtol=1e-13)


def test_the_side_slip_filters_law_is_its_step():
    """Below and above its minimum speed, with ESC's yaw moment: the prediction through the
    model's step, the Joseph-form update and the friction bounds on symbols."""
    ekf = SideSlipEKF(model=NonlinearBicycle(vehicle=CAR.vehicle, tire=CAR.tire), dt=0.01)
    rng = np.random.default_rng(1)
    signals = [{"yaw_rate_measured": 0.3 * math.sin(k / 20) + 0.01 * rng.standard_normal(),
                "lateral_acceleration_measured": 6 * math.sin(k / 20)
                + 0.3 * rng.standard_normal(),
                "steer_front_measured": 0.05 * math.sin(k / 20),
                "vx_estimate": 3.0 if k < 5 else 22.0,
                "yaw_moment_command": 1000 * rng.standard_normal()} for k in range(300)]
    numeric = np.array(step_samples(ekf, signals, ()))
    assert np.all(numeric[:5, 1] == 0.0) and np.any(numeric[5:, 1] != 0.0)
    np.testing.assert_allclose(np.array(law_samples(ekf, signals, ())), numeric, rtol=1e-12,
                               atol=1e-15)


def test_the_kinematic_side_slip_observers_law_is_its_step():
    """Below and above its minimum speed, with an accelerometer bias: the kinematics pulled
    toward the linear model, on symbols."""
    observer = KinematicSideSlipObserver(vehicle=CAR.bicycle_parameters(), dt=0.01)
    signals = [{"lateral_acceleration_measured": 5 * math.sin(k / 25) + 0.05,
                "yaw_rate_measured": 0.25 * math.sin(k / 25),
                "steer_front_measured": 0.04 * math.sin(k / 25 + 0.2),
                "vx_estimate": 4.0 if k < 10 else 25.0} for k in range(300)]
    numeric = np.array(step_samples(observer, signals, ()))
    assert np.all(numeric[:10] == 0.0) and np.ptp(numeric[10:, 1]) > 0.1
    np.testing.assert_allclose(np.array(law_samples(observer, signals, ())), numeric,
                               rtol=1e-12, atol=1e-15)


def test_an_observer_on_an_oversteering_design_vehicle_runs_only_numerically():
    """Its model gain has a critical speed, which only the numeric gain checks."""
    import dataclasses

    from vdc.cornering import understeer_gradient

    design = CAR.bicycle_parameters()
    oversteering = dataclasses.replace(design,
                                       cornering_stiffness_rear=design.cornering_stiffness_front
                                       * design.lr / design.lf / 2)
    assert understeer_gradient(oversteering) < 0
    assert KinematicSideSlipObserver(vehicle=oversteering).symbolic_law(()) is None


def test_the_wheel_load_estimators_law_is_its_step():
    rng = np.random.default_rng(4)
    signals = [{"longitudinal_acceleration_measured": rng.normal(0, 3),
                "lateral_acceleration_measured": rng.normal(0, 5)} for _ in range(100)]
    estimator = WheelLoadEstimator(vehicle=CAR.vehicle)
    np.testing.assert_allclose(np.array(law_samples(estimator, signals, ())),
                               np.array(step_samples(estimator, signals, ())), rtol=1e-13)


@pytest.mark.parametrize("lateral", [False, True])
def test_the_road_friction_estimators_law_is_its_step(lateral):
    """Straight braking with every wheel cycling through the excitation band, turns that
    stop the wheels' updates, the lateral estimate becoming confident."""
    estimator = RoadFrictionEstimator(vehicle=CAR.vehicle, tire=CAR.tire, lateral=lateral,
                                      dt=0.01)
    rng = np.random.default_rng(1)
    signals = []
    for k in range(300):
        speed = 25 - 0.05 * k
        values = {"vx_estimate": speed,
                  "longitudinal_acceleration_measured": -6 + rng.normal(0, 0.3),
                  "lateral_acceleration_measured": rng.normal(0, 0.8),
                  "mu_lateral_estimate": 0.8, "mu_lateral_confidence": 0.6 if k > 100 else 0.2}
        for i, w in enumerate(WHEELS):
            slip = 0.02 + 0.1 * abs(math.sin(k / 15 + i))
            values[f"wheel_speed_measured_{w}"] = speed * (1 - slip) / CAR.vehicle.wheel_radius
            values[f"brake_pressure_measured_{w}"] = max(0.0, 60 * BAR * math.sin(k / 30))
            values[f"normal_load_estimate_{w}"] = 4000 + 300 * rng.standard_normal()
        signals.append(values)
    numeric = np.array(step_samples(estimator, signals, ()))
    assert np.ptp(numeric[:, 2]) > 0.05  # the wheels' estimates moved
    np.testing.assert_allclose(np.array(law_samples(estimator, signals, ())), numeric,
                               rtol=1e-12)


@pytest.mark.parametrize("mu", [0.3, 0.6, 1.1])
def test_the_friction_estimate_solves_the_tyre_for_the_measured_force(mu):
    """Independent of the halving: the force of the tyre itself at μ, λ beyond the peak, is
    solved back to μ within the grid's 0.01 (one update with dt ≫ τ moves μ̂ all the way)."""
    load = 4000.0
    estimator = FrictionEstimator(CAR.tire, load, initial=0.5, excitation=0.1)
    slip = 1.5 * estimator.peak(mu)
    force = abs(float(CAR.tire.forces(-slip, 0.0, load, mu, 0.0, 20.0).Fx))
    estimate, confidence = estimator.sample(0.5, 0.0, slip, force, 1.0, load)
    assert abs(estimate - mu) <= 0.01 and confidence == 1.0


# ----------------------------------------------------------------- the chains, fused
def _braking(mu: float) -> Maneuver:
    signals = {f"brake_pressure_command_{w}": (
        lambda t: 150 * BAR * np.clip((t - 0.2) / 0.15, 0, 1)) for w in WHEELS}
    signals.update({f"mu_{w}": mu for w in WHEELS})
    return Maneuver("pressure_braking", signals, 25.0, 80 / 3.6)


@pytest.mark.parametrize("mu", [0.9, 0.35])
def test_abs_on_sensors_fused_is_the_numeric_run(mu):
    """Wheel-speed, IMU and pressure sensors (noise and pitch errors), the speed estimate and
    the ABS on them, to standstill: the same run to 1e-9 on every logged signal."""
    numeric, fused = both_loops(BRAKED_CAR, lambda: abs_on_measurements(CAR.vehicle, seed=3),
                                _braking(mu), stop=[Standstill()], plant_dt=5e-4)
    assert numeric.stop_reason.startswith("standstill")
    assert_same_run(numeric, fused)


def test_tcs_on_sensors_fused_is_the_numeric_run():
    test = maneuver("split_mu_launch", drive_torque=2000.0, mu_left=0.2, mu_right=0.9,
                    duration=4.0)
    numeric, fused = both_loops(CAR, lambda: tcs_on_measurements(CAR.vehicle, seed=2), test,
                                plant_dt=5e-4)
    assert np.max(numeric["brake_torque_fl"]) > 0  # TCS acted on the spinning wheel
    assert_same_run(numeric, fused)


def test_esc_on_estimates_fused_is_the_numeric_run():
    """Every sensor, the speed estimate, the side-slip filter, the wheel loads and the road
    friction fused from the wheels and the filter, ESC on all of it with μ̂ setting its bound
    and limits: through the 270° sine with dwell on a wet road, one generated function, the
    numeric run to 1e-9."""
    test = sine_with_dwell_test(CAR.vehicle, 270.0, 80.0, mu=0.6)
    numeric, fused = both_loops(BRAKED_CAR, lambda: esc_on_measurements(CAR, seed=2), test,
                                plant_dt=1e-3)
    assert np.max(numeric["esc_active"]) == 1.0  # ESC intervened
    assert np.ptp(numeric["mu_estimate"]) > 0.0
    assert_same_run(numeric, fused)


def test_a_sensor_chain_runs_fused_by_default_and_compiled_equals_the_vm():
    """``fused="auto"`` takes the fused loop (no controller's Python step runs), and the
    compiled segments give the virtual machine's run."""
    from vdc import simulate

    runs = []
    for compiled in (False, True):
        controllers = abs_on_measurements(CAR.vehicle, seed=1)
        for controller in controllers.values():
            controller.step = _no_python_step
        runs.append(simulate(BRAKED_CAR, controllers, _braking(0.6), stop=[Standstill()],
                             plant_dt=5e-4, compiled=compiled))
    for table in ("states", "outputs", "published"):
        a, b = getattr(runs[0], table), getattr(runs[1], table)
        assert np.max(np.abs(a - b) / (1 + np.abs(a))) <= AGREEMENT


def test_a_noisy_sensor_is_refused_by_an_fmu_by_name(tmp_path):
    with pytest.raises(ConfigError, match="draws random numbers.*noise"):
        export(tmp_path / "car.fmu", BRAKED_CAR,
               controllers={"pressure_sensors": BrakePressureSensor()})


def test_the_law_of_a_sensor_reads_what_the_plant_does_not_output_from_r():
    sensor = SteeringAngleSensor()
    law = sensor.symbolic_law(CAR.output_names)
    assert law.measured == () and law.given == {"steer_front": None}
    assert law.draws is None  # no noise by default: no numbers drawn
    assert isinstance(law.function, ca.Function)
