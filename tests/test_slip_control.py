"""ABS and TCS closed around the nonlinear plants: the requirements, not trajectories."""

from __future__ import annotations

import functools

import numpy as np
import pytest

from controllers.slip.abs_rule import RuleBasedABS
from controllers.slip.friction_estimation import FrictionEstimator
from controllers.slip.slip_control import SlipPI, SlipSlidingMode, SlipTarget
from controllers.slip.tcs import TractionControl
from vdc import simulate
from vdc.conventions import GRAVITY, WHEELS, traction_slip
from vdc.errors import ConfigError, ParameterError
from vdc.maneuvers import Maneuver, maneuver
from vdc.maneuvers.driver import PreviewDriver
from vdc.maneuvers.paths import Path
from vdc.metrics import ideal_stopping_distance, longest_lock, stopping_distance
from vdc.plants import HydraulicBrake, PlanarVehicle, SingleWheel, series
from vdc.plants.actuators import BAR
from vdc.simulation import Standstill
from vdc.tires import default_models
from vdc.tires.peak_slip import PLATEAU_TOLERANCE, peak_slip

KPH = 1 / 3.6
SPEED = 100 * KPH
BRAKE_START = 0.2        # [s] the driver's brake onset in the braking manoeuvres
PLANT_DT = 5e-4          # [s] the wheel's slip stiffness R² C_κ /(I v) needs it near 12 km/h
STOPPING_BOUND = 1.15    # acceptance: within 115 % of v²/(2 μ_peak g)
LOCK_LIMIT = 0.05        # acceptance: no wheel locked (κ < −0.9) for > 50 ms above 15 km/h
SETTLED = 0.3            # [s] after brake onset, a μ-jump or the launch
SLIP_BAND = 0.02         # acceptance for the continuous slip controllers
TCS_BAND = 0.05          # acceptance for TCS
SPLIT_MU_YAW_RATE = 0.15  # [rad/s] stated bound on split μ (8.6 °/s)
FRICTIONS = (0.9, 0.6, 0.35, 0.2)

CAR = PlanarVehicle()


def _peak_friction(mu: float) -> float:
    """The tyre's peak braking friction F_x,max / F_z at the static wheel loads."""
    loads = (CAR.vehicle.static_load_front / 2, CAR.vehicle.static_load_rear / 2)
    return float(np.mean([abs(peak_slip(CAR.tire, fz, mu).force) / fz for fz in loads]))


def _pressure_braking(mu: dict, duration: float = 25.0) -> Maneuver:
    signals = {f"brake_pressure_command_{w}": (
        lambda t: 150 * BAR * np.clip((t - BRAKE_START) / 0.15, 0, 1)) for w in WHEELS}
    signals.update({f"mu_{w}": mu[w] for w in WHEELS})
    return Maneuver("pressure_braking", signals, duration, SPEED,
                    info={"brake_start": BRAKE_START})


@functools.cache
def _brake(variant: str, mu: float):
    if variant == "rule_based":
        plant = series(HydraulicBrake(), CAR)
        return simulate(plant, [RuleBasedABS(vehicle=CAR.vehicle)],
                        _pressure_braking(dict.fromkeys(WHEELS, mu)), stop=[Standstill()],
                        plant_dt=PLANT_DT)
    test = maneuver("straight_braking", speed_kph=100, mu=mu, duration=25.0)
    if variant == "locked":
        return simulate(CAR, None, test, stop=[Standstill()], plant_dt=PLANT_DT)
    target = peak_slip(CAR.tire, CAR.vehicle.static_load_front / 2, mu).braking_slip
    controller = {"pi": SlipPI, "sliding_mode": SlipSlidingMode}[variant](
        vehicle=CAR.vehicle, target=target)
    return simulate(CAR, [controller], test, stop=[Standstill()], plant_dt=PLANT_DT)


@pytest.mark.parametrize("mu", FRICTIONS)
@pytest.mark.parametrize("variant", ["rule_based", "pi", "sliding_mode"])
def test_abs_stops_near_the_friction_limit_without_locking(variant, mu):
    result = _brake(variant, mu)
    locked = _brake("locked", mu)
    assert result.stop_reason.startswith("standstill") and np.all(np.isfinite(result.states))
    distance = stopping_distance(result, signal="vx")
    ideal = ideal_stopping_distance(SPEED, _peak_friction(mu))
    assert distance <= STOPPING_BOUND * ideal
    locked_travel = np.trapezoid(locked["vx"][locked.time >= BRAKE_START],
                                 locked.time[locked.time >= BRAKE_START])
    assert distance < locked_travel  # the locked car went farther (it may not have stopped)
    for wheel in WHEELS:
        assert longest_lock(result.time, result[f"longitudinal_slip_{wheel}"],
                            result["vx"]) <= LOCK_LIMIT, wheel


def test_split_mu_abs_keeps_the_car_in_lane_and_stops_between_the_two_surfaces():
    straight = Path(np.arange(-10.0, 400.0, 0.1), np.zeros(4100), np.zeros((0, 2)), "straight")
    abs_options = {"yaw_moment_delay": True, "select_low_rear": True}
    plant = series(HydraulicBrake(), CAR)

    def run(mu, driver=True):
        controllers = {"abs": RuleBasedABS(vehicle=CAR.vehicle, **abs_options)}
        if driver:
            controllers["driver"] = PreviewDriver(straight)
        return simulate(plant, controllers, _pressure_braking(mu), stop=[Standstill()],
                        plant_dt=PLANT_DT)

    split = run({"fl": 0.9, "rl": 0.9, "fr": 0.2, "rr": 0.2})
    moving = split["vx"] > 15 * KPH
    assert np.max(np.abs(split["yaw_rate"][moving])) < SPLIT_MU_YAW_RATE
    assert np.max(np.abs(split["y_position"])) < 1.5  # still in its lane
    distances = {name: stopping_distance(r, signal="vx") for name, r in (
        ("split", split), ("high", run(dict.fromkeys(WHEELS, 0.9), False)),
        ("low", run(dict.fromkeys(WHEELS, 0.2), False)))}
    assert distances["high"] < distances["split"] < distances["low"]


@pytest.mark.parametrize("controller", [SlipPI, SlipSlidingMode])
def test_continuous_controllers_hold_the_slip_and_recover_from_a_friction_jump(controller):
    bench = SingleWheel()
    load = bench.mass * GRAVITY
    target = SlipTarget.from_tire(bench.tire, load, 0.9)
    test = maneuver("mu_jump", speed_kph=100, mu_before=0.9, mu_after=0.2, jump_time=1.5,
                    wheels=("",), duration=20.0)
    result = simulate(bench, [controller(vehicle=bench.vehicle, target=target, wheels=("",))],
                      test, stop=[Standstill()], plant_dt=PLANT_DT)
    slip, time = result["braking_slip"], result.time
    braking = result["vx"] > controller.__dataclass_fields__["min_speed"].default
    before = (time > BRAKE_START + SETTLED) & (time < 1.5)
    after = (time > 1.5 + SETTLED) & braking
    assert np.max(np.abs(slip[before] - target())) < SLIP_BAND
    assert np.max(np.abs(slip[after] - target())) < SLIP_BAND


@pytest.mark.parametrize("controller", [SlipPI, SlipSlidingMode])
def test_friction_estimate_moves_the_target_to_the_new_peak(controller):
    bench = SingleWheel()
    estimator = FrictionEstimator(bench.tire, bench.mass * GRAVITY)
    test = maneuver("mu_jump", speed_kph=100, mu_before=0.9, mu_after=0.2, jump_time=1.5,
                    wheels=("",), duration=20.0)
    result = simulate(bench, [controller(vehicle=bench.vehicle, target=0.05, wheels=("",),
                                         estimators={"": estimator})],
                      test, stop=[Standstill(below=15 * KPH)], plant_dt=PLANT_DT)
    assert estimator.estimate == pytest.approx(0.2, rel=0.1)  # judged down to 15 km/h
    after = (result.time > 1.5 + SETTLED) & (result["vx"] > 15 * KPH)
    new_peak = estimator.peak(estimator.estimate)
    assert np.max(np.abs(result["braking_slip"][after] - new_peak)) < SLIP_BAND


def test_tcs_launch_on_split_mu():
    test = maneuver("split_mu_launch", drive_torque=2000.0, mu_left=0.2, mu_right=0.9,
                    duration=4.0)
    tcs = TractionControl(vehicle=CAR.vehicle, target=0.1)
    with_tcs = simulate(CAR, [tcs], test, integrator="cvodes")
    without = simulate(CAR, None, test, integrator="cvodes")
    radius = CAR.vehicle.wheel_radius
    settled = with_tcs.time > test.info["launch_start"] + SETTLED
    for wheel in ("fl", "fr"):
        slip = np.asarray(traction_slip(with_tcs[f"wheel_speed_{wheel}"], radius,
                                        with_tcs["vx"]))
        assert np.max(np.abs(slip[settled] - tcs.target)) < TCS_BAND, wheel
    start = int(np.argmax(settled))

    def mean_acceleration(result):
        return (result["vx"][-1] - result["vx"][start]) / (result.time[-1] - result.time[start])

    samples = range(start, with_tcs.time.size, 100)
    limit = np.mean([
        abs(peak_slip(CAR.tire, with_tcs["normal_load_fl"][k], 0.2, "traction").force)
        + abs(peak_slip(CAR.tire, with_tcs["normal_load_fr"][k], 0.9, "traction").force)
        for k in samples]) / CAR.vehicle.mass
    assert mean_acceleration(with_tcs) >= 0.8 * limit
    assert mean_acceleration(with_tcs) > mean_acceleration(without)


@pytest.mark.parametrize("direction", ["braking", "traction"])
@pytest.mark.parametrize("name", sorted(default_models()))
def test_peak_slip_matches_a_dense_grid_search(name, direction):
    tire = default_models()[name]
    sign = -1.0 if direction == "braking" else 1.0
    kappa = sign * np.linspace(0.0, 1.0, 200_001)
    for mu in (0.9, 0.2):
        force = np.abs(np.asarray(tire.forces(kappa, 0.0, 4000.0, mu, 0.0, 20.0).Fx, float))
        if force[-1] >= force.max() * (1 - PLATEAU_TOLERANCE):  # saturating model
            expected = kappa[np.argmax(force >= force.max() * (1 - PLATEAU_TOLERANCE))]
        else:
            expected = kappa[np.argmax(force)]
        assert peak_slip(tire, 4000.0, mu, direction).kappa == pytest.approx(expected, abs=1e-4)


def test_a_kept_peak_is_the_search_and_is_searched_once(monkeypatch):
    from vdc.tires import peak_slip as module

    tire = default_models()["Magic Formula"]
    expected = peak_slip(tire, 3800.0, 0.55, "traction")
    searches = []
    monkeypatch.setattr(module, "peak_slip", lambda *a: searches.append(a) or expected)
    module._kept.cache_clear()
    assert module.kept_peak_slip(tire, 3800.0, 0.55, "traction") == expected
    assert module.kept_peak_slip(tire, 3800.0, 0.55, "traction") == expected
    assert len(searches) == 1  # the second is kept
    unhashable = type("Unhashable", (), {"__hash__": None, "forces": tire.forces})()
    module.kept_peak_slip(unhashable, 3800.0, 0.55)
    module.kept_peak_slip(unhashable, 3800.0, 0.55)
    assert len(searches) == 3  # searched each time


def test_bad_input_is_rejected_with_the_name():
    with pytest.raises(ParameterError, match="target"):
        SlipPI(target=1.2)
    with pytest.raises(ParameterError, match="target"):
        SlipSlidingMode(target=0.0)
    with pytest.raises(ParameterError, match="target"):
        TractionControl(target=-0.1)
    with pytest.raises(ParameterError, match="build_rate"):
        HydraulicBrake(build_rate=-100.0)
    with pytest.raises(ParameterError, match="dump_rate"):
        HydraulicBrake(dump_rate=0.0)
    with pytest.raises(ParameterError, match="build_rate"):
        RuleBasedABS(build_rate=-1.0)
    with pytest.raises(ConfigError, match="Did you mean 'magic_formula'"):
        peak_slip("magic_formul", 4000.0)
    with pytest.raises(ParameterError, match="direction"):
        peak_slip("linear", 4000.0, direction="driving")
    with pytest.raises(ParameterError, match="Fz"):
        peak_slip("linear", -1.0)
