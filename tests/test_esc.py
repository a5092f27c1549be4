"""ESC parts (reference, activation, allocation) and the FMVSS 126 sine-with-dwell requirement."""

from __future__ import annotations

import math

import numpy as np
import pytest
from quoted_numbers import check_quoted

from controllers.yaw.brake_allocation import QPAllocation, SingleWheelAllocation, yaw_moment_arms
from controllers.yaw.esc import ESC
from controllers.yaw.esc_reference import ActivationLogic, YawRateReference
from controllers.yaw.yaw_moment import LQRYawMoment, tracking_weights
from vdc import simulate
from vdc.conventions import GRAVITY, WHEELS
from vdc.cornering import yaw_rate_gain
from vdc.errors import ConfigError, ParameterError
from vdc.maneuvers import maneuver
from vdc.maneuvers.fmvss126 import SeriesResult, sine_with_dwell_run, sine_with_dwell_series
from vdc.metrics import FMVSS126_RATIO_LIMITS
from vdc.params import VehicleParams
from vdc.plants import HydraulicBrake, PlanarVehicle, series

VEHICLE = VehicleParams()
LATERAL_DISPLACEMENT_MIN = 1.83
"""[m] FMVSS 126 S5.2.3: lateral displacement at BOS + 1.07 s for amplitudes ≥ 5 A."""
ALLOCATION_TOLERANCE = 1e-4
"""Relative yaw-moment error of the QP allocation when the wheels can deliver it."""


# -- reference and activation ------------------------------------------------------------
def test_reference_settles_on_the_bicycle_gain_and_the_friction_bound():
    reference = YawRateReference(VEHICLE, mu=1.0, dt=0.01)
    for _ in range(300):
        value = reference.update(20.0, 0.01)
    assert value == pytest.approx(yaw_rate_gain(VEHICLE, 20.0) * 0.01, rel=1e-9)
    for _ in range(300):
        value = reference.update(20.0, 0.2)
    assert value == pytest.approx(0.85 * GRAVITY / 20.0)  # k μ g / v_x, k = 0.85 (slide 108)
    wider = YawRateReference(VEHICLE, mu=0.5, bound_factor=1.0, dt=0.01)
    for _ in range(300):
        value = wider.update(20.0, 0.2)
    assert value == pytest.approx(0.5 * GRAVITY / 20.0)
    for bad in (0.0, 1.2):
        with pytest.raises(ParameterError, match="bound_factor"):
            YawRateReference(VEHICLE, bound_factor=bad)
    assert reference.side_slip_limit == pytest.approx(math.atan(0.02 * GRAVITY))
    with pytest.raises(ParameterError, match="finite vx and steer_front"):
        reference.update(20.0, math.nan)


def test_activation_dead_band_speed_and_hysteresis():
    logic = ActivationLogic(dead_band=0.05, exit_band=0.02, min_speed=5.0, exit_time=0.1)
    calm = {"vx": 20.0, "yaw_rate_error": 0.04, "side_slip": 0.0}
    assert not logic.update(calm, 0.2, 0.01)  # inside the dead band
    assert logic.update({**calm, "yaw_rate_error": -0.06}, 0.2, 0.01)
    assert logic.update(calm, 0.2, 0.01)  # 0.04 is above the exit band: stays on
    settled = {**calm, "yaw_rate_error": 0.01}
    states = [logic.update(settled, 0.2, 0.01) for _ in range(12)]
    assert states[:9] == [True] * 9 and states[-1] is False  # leaves after 0.1 s
    assert logic.update({**calm, "side_slip": 0.3}, 0.2, 0.01)  # side-slip limit
    assert not logic.update({**calm, "vx": 4.0, "yaw_rate_error": 1.0}, 0.2, 0.01)
    with pytest.raises(ParameterError, match="exit_band .* must not exceed dead_band"):
        ActivationLogic(dead_band=0.02, exit_band=0.05)


# -- allocation ---------------------------------------------------------------------------
def signals(yaw_rate: float, steer: float = 0.05, lateral: float = 2000.0) -> dict:
    loads = {f"normal_load_{w}": 3700.0 for w in WHEELS}
    forces = {f"tire_force_y_{w}": lateral for w in WHEELS}
    return {"yaw_rate": yaw_rate, "steer_front": steer, **loads, **forces}


def test_braking_a_left_wheel_yaws_the_car_left():
    arms = yaw_moment_arms(VEHICLE, 0.0)
    assert arms[WHEELS.index("fl")] == pytest.approx(VEHICLE.track_front / 2)
    assert arms[WHEELS.index("rr")] == pytest.approx(-VEHICLE.track_rear / 2)
    steered = yaw_moment_arms(VEHICLE, 0.1)
    assert steered[0] == pytest.approx(VEHICLE.track_front / 2 * math.cos(0.1)
                                       - VEHICLE.lf * math.sin(0.1))


@pytest.mark.parametrize(("yaw_rate", "moment", "wheel"), [
    (0.5, -1000.0, "fr"),   # left turn, oversteer: outer front
    (0.5, 1000.0, "rl"),    # left turn, understeer: inner rear
    (-0.5, 1000.0, "fl"),   # right turn, oversteer: outer front
    (-0.5, -1000.0, "rr"),  # right turn, understeer: inner rear
])
def test_single_wheel_rule(yaw_rate, moment, wheel):
    allocation = SingleWheelAllocation(VEHICLE)
    torques = allocation.torques(moment, signals(yaw_rate))
    assert [w for w, t in torques.items() if t > 0] == [wheel]
    arm = abs(yaw_moment_arms(VEHICLE, 0.05)[WHEELS.index(wheel)])
    assert torques[wheel] == pytest.approx(abs(moment) / arm * VEHICLE.wheel_radius)


@pytest.mark.parametrize("moment", [-2500.0, -800.0, 600.0, 2000.0])
def test_qp_allocation_delivers_the_moment_within_the_limits(moment):
    allocation = QPAllocation(VEHICLE, max_torque=1500.0)
    state = signals(0.3)
    forces = allocation.forces(moment, state)
    arms = yaw_moment_arms(VEHICLE, state["steer_front"])
    assert float(arms @ forces) == pytest.approx(moment, rel=ALLOCATION_TOLERANCE)
    circle = np.sqrt(3700.0**2 - 2000.0**2)
    assert np.all(forces >= -1e-6)
    assert np.all(forces <= min(circle, 1500.0 / VEHICLE.wheel_radius) * (1 + 1e-6))
    assert allocation.statuses == ["solved"]


def test_qp_allocation_saturates_at_the_friction_circle():
    allocation = QPAllocation(VEHICLE, max_torque=10_000.0)
    state = signals(0.3, steer=0.0, lateral=3500.0)  # little grip left beside F_y
    forces = allocation.forces(-20_000.0, state)
    spare = math.sqrt(3700.0**2 - 3500.0**2)
    right = [WHEELS.index("fr"), WHEELS.index("rr")]
    np.testing.assert_allclose(forces[right], spare, rtol=1e-4)
    np.testing.assert_allclose(np.delete(forces, right), 0.0, atol=1e-3)


def test_esc_names_and_choices():
    with pytest.raises(ConfigError, match="Did you mean 'sliding_mode'"):
        ESC(VEHICLE, upper="sliding_mod")
    with pytest.raises(ConfigError, match="Did you mean 'single_wheel'"):
        ESC(VEHICLE, allocation="single-wheel")
    with pytest.raises(TypeError, match="brake"):
        ESC(VEHICLE, brake=PlanarVehicle())
    with pytest.raises(ConfigError, match="four wheels"):
        ESC(VEHICLE, brake=HydraulicBrake(wheels=("fl", "fr")))
    with pytest.raises(ConfigError, match="Did you mean 'yaw_rate_error'"):
        LQRYawMoment(VEHICLE, state_weights={"yaw_rate_eror": 1.0})
    with pytest.raises(ParameterError, match="Q must be positive semi-definite"):
        LQRYawMoment(VEHICLE, state_weights={"vy": -1.0})
    with pytest.raises(ParameterError, match="assumed_mu"):
        ESC(VEHICLE, assumed_mu=0.0)
    with pytest.raises(ConfigError, match="upper must be one of .* or have reset"):
        ESC(VEHICLE, upper=object())
    with pytest.raises(ConfigError, match="allocation must be one of .* or have reset"):
        ESC(VEHICLE, allocation=object())


def test_esc_takes_any_law_and_allocation_of_the_protocols():
    class ConstantLaw:
        def reset(self): ...
        def start(self): ...
        def moment(self, signals):
            return 500.0

    class FrontLeftOnly:
        def reset(self): ...
        def torques(self, yaw_moment, signals):
            return {"fl": 100.0, "fr": 0.0, "rl": 0.0, "rr": 0.0}

    esc = ESC(VEHICLE, upper=ConstantLaw(), allocation=FrontLeftOnly())
    assert isinstance(esc.law, ConstantLaw) and isinstance(esc.allocator, FrontLeftOnly)


def test_tracking_weight_on_the_error_is_on_r_minus_reference():
    q = tracking_weights({"yaw_rate_error": 2.0})
    error = np.array([0.0, 0.3, 0.1, 0.0])  # r = 0.3, r_d = 0.1
    assert error @ q @ error == pytest.approx(2.0 * 0.2**2)


# -- closed loop: FMVSS 126 --------------------------------------------------------------
PLANT = PlanarVehicle()
HYDRAULIC = series(HydraulicBrake(), PLANT)


@pytest.fixture(scope="module")
def uncontrolled() -> SeriesResult:
    """A from the slowly increasing steer (0.3 g), then the series 1.5 A … 270° without ESC."""
    return sine_with_dwell_series(HYDRAULIC, PLANT.vehicle)


@pytest.mark.slow
def test_without_esc_the_car_fails_the_sine_with_dwell(uncontrolled):
    assert len(uncontrolled.amplitudes) == 25  # 1.5 A … 13 A, then 270°
    assert uncontrolled.amplitudes[-1] == pytest.approx(270.0)
    assert not uncontrolled.stable
    failing = [a for a, r in zip(uncontrolled.amplitudes, uncontrolled.results, strict=True)
               if not r.stable]
    assert min(failing) < 5 * uncontrolled.base_amplitude  # it spins well inside the series
    worst = uncontrolled.worst()
    check_quoted("esc_series.no_esc_ratio_at_1_00", worst["ratio_at_1_00"])
    check_quoted("esc_series.no_esc_ratio_at_1_75", worst["ratio_at_1_75"])
    check_quoted("esc_series.no_esc_lateral_displacement", worst["lateral_displacement"])


@pytest.mark.slow
@pytest.mark.parametrize(("upper", "allocation"), [("sliding_mode", "single_wheel")])
def test_esc_passes_fmvss126_over_the_whole_series(uncontrolled, upper, allocation):
    """The LQR ESC with single-wheel braking and the MPC ESC with the QP allocation run the
    same series as the built-in scenarios esc_lqr_sine_with_dwell and esc_mpc_sine_with_dwell,
    whose requirements (every ratio within its limit, the displacement from 5 A on) the
    regression test holds (test_scenarios.py); the sliding-mode law is judged here."""
    escs = []

    def make_controllers():
        escs.append(ESC(PLANT.bicycle_parameters(), upper=upper, allocation=allocation))
        return {"esc": escs[-1]}

    result = sine_with_dwell_series(HYDRAULIC, PLANT.vehicle, make_controllers,
                                    base=uncontrolled.base_amplitude)
    for amplitude, run in zip(result.amplitudes, result.results, strict=True):
        assert run.ratio_at_1_00 <= FMVSS126_RATIO_LIMITS[1.00], (amplitude, run)
        assert run.ratio_at_1_75 <= FMVSS126_RATIO_LIMITS[1.75], (amplitude, run)
        if amplitude >= 5 * result.base_amplitude - 1e-9:
            assert run.lateral_displacement >= LATERAL_DISPLACEMENT_MIN, (amplitude, run)
    assert result.passed
    worst = result.worst()
    check_quoted("esc_series.sliding_mode_ratio_at_1_00", worst["ratio_at_1_00"])
    check_quoted("esc_series.sliding_mode_ratio_at_1_75", worst["ratio_at_1_75"])
    check_quoted("esc_series.sliding_mode_lateral_displacement", worst["lateral_displacement"])
    for esc in escs:  # every QP of the MPC and of the allocation solved
        statuses = set(getattr(esc.allocator, "statuses", [])) | set(
            getattr(esc.law, "statuses", []))
        assert statuses <= {"solved"}


@pytest.mark.parametrize("amplitude", [150.0, 270.0])
def test_every_qp_of_the_mpc_esc_and_its_allocation_solves(amplitude):
    esc = ESC(PLANT.bicycle_parameters(), upper="mpc", allocation="qp")
    metrics, run = sine_with_dwell_run(HYDRAULIC, PLANT.vehicle, amplitude, {"esc": esc})
    assert metrics.stable and run["esc_active"].max() == 1.0  # it intervened
    statuses = set(esc.allocator.statuses) | set(esc.law.statuses)
    assert statuses == {"solved"}


def test_esc_brakes_through_the_hydraulics_in_the_largest_run():
    esc = ESC(PLANT.bicycle_parameters())
    metrics, run = sine_with_dwell_run(HYDRAULIC, PLANT.vehicle, 270.0, {"esc": esc})
    assert metrics.stable
    assert max(np.max(run[f"brake_pressure_{w}"]) for w in WHEELS) > 10e5  # > 10 bar
    command = np.stack([run[f"brake_pressure_command_{w}"] for w in WHEELS])
    assert np.all(command >= 0)


def test_right_first_series_mirrors_left_first(uncontrolled):
    amplitudes = uncontrolled.amplitudes[-2:]
    make = lambda: {"esc": ESC(PLANT.bicycle_parameters())}  # noqa: E731
    left = sine_with_dwell_series(HYDRAULIC, PLANT.vehicle, make,
                                  base=uncontrolled.base_amplitude, amplitudes=amplitudes)
    right = sine_with_dwell_series(HYDRAULIC, PLANT.vehicle, make, direction=-1,
                                   base=uncontrolled.base_amplitude, amplitudes=amplitudes)
    for a, b in zip(left.results, right.results, strict=True):
        assert b.ratio_at_1_00 == pytest.approx(a.ratio_at_1_00, abs=1e-6)
        assert b.lateral_displacement == pytest.approx(a.lateral_displacement, rel=1e-6)
    with pytest.raises(ValueError, match="direction must be"):
        sine_with_dwell_series(HYDRAULIC, PLANT.vehicle, direction=0, base=20.0)


@pytest.mark.parametrize("upper", ["lqr", "mpc", "sliding_mode"])
def test_esc_stays_out_of_a_gentle_manoeuvre(upper):
    test = maneuver("step_steer", amplitude_deg=20.0, vehicle=PLANT.vehicle, speed_kph=80.0)
    esc = ESC(PLANT.bicycle_parameters(), upper=upper)
    run = simulate(HYDRAULIC, {"esc": esc}, test)
    assert max(np.max(run[f"brake_pressure_command_{w}"]) for w in WHEELS) == 0.0


def test_esc_needs_the_road_friction_it_is_told():
    """On μ = 0.5 the μ = 1 reference asks for more yaw rate than the road gives; told μ, the
    bounded reference keeps the car stable."""
    make = lambda mu: (lambda: {"esc": ESC(PLANT.bicycle_parameters(), assumed_mu=mu)})  # noqa: E731
    wet = dict(base=20.6, amplitudes=(60.0, 270.0), mu=0.5)
    assumed_dry = sine_with_dwell_series(HYDRAULIC, PLANT.vehicle, make(1.0), **wet)
    told = sine_with_dwell_series(HYDRAULIC, PLANT.vehicle, make(0.5), **wet)
    assert not assumed_dry.stable
    assert told.stable
    check_quoted("esc_wet.assumed_dry_ratio_at_1_75_at_60_deg",
                 assumed_dry.results[0].ratio_at_1_75)
    with pytest.raises(ParameterError, match="mu"):
        sine_with_dwell_series(HYDRAULIC, PLANT.vehicle, base=20.6, amplitudes=(60.0,), mu=-1)


def test_esc_weights_reach_a_named_law_and_are_refused_elsewhere():
    from controllers.yaw.esc import ESC
    from vdc.errors import ConfigError, ParameterError
    from vdc.plants import PlanarVehicle

    vehicle = PlanarVehicle().bicycle_parameters()
    esc = ESC(vehicle, state_weights={"vy": 2.0}, moment_weight=2e-8)
    assert esc.law.state_weights == {"vy": 2.0, "yaw_rate_error_integral": 30.0}
    assert esc.law.moment_weight == 2e-8
    with pytest.raises(ConfigError, match="upper 'sliding_mode' has none"):
        ESC(vehicle, upper="sliding_mode", state_weights={"vy": 2.0})
    with pytest.raises(ParameterError, match="moment_weight"):
        ESC(vehicle, moment_weight=-1.0)


def test_brake_effort_is_the_integral_of_the_pressures():
    from vdc.maneuvers.fmvss126 import brake_effort
    from vdc.simulation.results import SimResult

    time = np.arange(0.0, 2.0, 0.001)
    pressures = {f"brake_pressure_{w}": np.full(time.size, 10e5 * (i + 1))
                 for i, w in enumerate(("fl", "fr", "rl", "rr"))}
    run = SimResult.from_signals(time, {**pressures, "brake_pressure_command_fl": time * 1e9})
    assert brake_effort(run) == pytest.approx((10 + 20 + 30 + 40) * 2.0)  # bar s, commands out
    assert brake_effort(SimResult.from_signals(time, {"vx": time})) == 0.0
