"""Torque vectoring: the split against an independent moment sum, its limits, the ISO 4138
understeer gradient moved to a target, and the FMVSS 126 series without braking."""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest
from quoted_numbers import check_quoted

from controllers.chassis import TorqueVectoring
from vdc import simulate
from vdc.conventions import GRAVITY
from vdc.errors import ConfigError, ParameterError
from vdc.maneuvers.fmvss126 import sine_with_dwell_series, sine_with_dwell_test
from vdc.metrics import FMVSS126_DISPLACEMENT_LIMIT, FMVSS126_RATIO_LIMITS
from vdc.plants import PlanarVehicle
from vdc.scenarios import collect, run_suite
from vdc.scenarios.builtin_suite import (
    TARGET_UNDERSTEER_DEG_PER_G,
    UNDERSTEER_TOLERANCE_DEG_PER_G,
)

CAR = PlanarVehicle()
DESIGN = CAR.bicycle_parameters()
BASE_AMPLITUDE = 20.633115149354108
"""[deg] the sedan's FMVSS 126 base amplitude A (scenario esc_lqr_sine_with_dwell)."""
ROOMY = {"normal_load_fl": 5000.0, "normal_load_fr": 5000.0, "normal_load_rl": 5000.0,
         "normal_load_rr": 5000.0, "tire_force_y_fl": 0.0, "tire_force_y_fr": 0.0,
         "tire_force_y_rl": 0.0, "tire_force_y_rr": 0.0, "wheel_speed_fl": 10.0,
         "wheel_speed_fr": 10.0, "wheel_speed_rl": 10.0, "wheel_speed_rr": 10.0}
"""Wheels with friction and power to spare: only the motor torque limits."""


def _split(control: TorqueVectoring, request: float, demand: float, steer: float, wheels):
    """The split's commands for a requested moment (the LQR bypassed) and its moment."""
    control.law.symbolic_moment = lambda memory, signals: (list(memory), request)
    y = {"vx": 20.0, "vy": 0.0, "yaw_rate": 0.0, "side_slip": 0.0, **wheels}
    given = {"steer_front": steer, "drive_torque_fl": demand / 2, "drive_torque_fr": demand / 2,
             "drive_torque_rl": demand / 2, "drive_torque_rr": demand / 2}
    _, values = control.sample(control.memory_start.tolist(), y, given)
    return values


def _moment(control: TorqueVectoring, values, steer: float) -> float:
    """Σ (x F_y − y F_x) of the driven wheels' forces T/R along their headings."""
    total = 0.0
    for wheel, name in zip(control.wheels, control.output_names, strict=True):
        x = DESIGN.lf if wheel.startswith("f") else -DESIGN.lr
        track = DESIGN.track_front if wheel.startswith("f") else DESIGN.track_rear
        y = track / 2 if wheel.endswith("l") else -track / 2
        heading = steer if wheel.startswith("f") else 0.0
        force = values[name] / DESIGN.wheel_radius
        total += x * force * math.sin(heading) - y * force * math.cos(heading)
    return total


@pytest.mark.parametrize("axle, steer", [("rear", 0.0), ("front", 0.0), ("front", 0.05)])
@pytest.mark.parametrize("request_nm", [1500.0, -2500.0])
def test_the_split_gives_the_requested_moment_and_keeps_the_drivers_total(axle, steer,
                                                                            request_nm):
    control = TorqueVectoring(vehicle=DESIGN, axle=axle)
    values = _split(control, request_nm, 600.0, steer, ROOMY)
    assert _moment(control, values, steer) == pytest.approx(request_nm, rel=1e-12)
    assert values["tv_yaw_moment"] == pytest.approx(request_nm, rel=1e-12)
    assert sum(values[name] for name in control.output_names) == pytest.approx(600.0)


def test_a_saturated_wheel_cuts_the_moment_not_the_limits():
    control = TorqueVectoring(vehicle=DESIGN, axle="rear", max_motor_torque=1000.0)
    values = _split(control, 8000.0, 600.0, 0.0, ROOMY)  # asks for T_r − T_l ≈ 6.4 kN m
    assert values["drive_torque_rr"] == pytest.approx(1000.0)
    assert values["drive_torque_rl"] == pytest.approx(-400.0)  # the total still 600
    assert 0 < values["tv_yaw_moment"] < 8000.0
    assert values["tv_yaw_moment"] == pytest.approx(_moment(control, values, 0.0))


def test_the_wheel_limits_are_the_motor_power_and_the_friction_circle():
    control = TorqueVectoring(vehicle=DESIGN, axle="rear", max_motor_torque=2000.0,
                              max_motor_power=80e3, assumed_mu=1.0)
    fast = {**ROOMY, "wheel_speed_rl": 100.0, "wheel_speed_rr": 100.0}
    assert control.wheel_limits(fast) == pytest.approx([800.0, 800.0])  # 80 kW at 100 rad/s
    cornering = {**ROOMY, "normal_load_rl": 2000.0, "tire_force_y_rl": 1600.0}
    left, right = control.wheel_limits(cornering)
    assert left == pytest.approx(DESIGN.wheel_radius * math.sqrt(2000.0**2 - 1600.0**2))
    assert right == pytest.approx(DESIGN.wheel_radius * 5000.0)
    lifted = {**ROOMY, "normal_load_rl": -5.0}
    assert control.wheel_limits(lifted)[0] == 0.0


def test_the_constant_radius_understeer_gradient_moves_to_the_target():
    results = run_suite(collect(["constant_radius_torque_vectoring", "constant_radius"]))
    moved = results["constant_radius_torque_vectoring"].values["understeer_gradient_deg_per_g"]
    own = results["constant_radius"].values["understeer_gradient_deg_per_g"]
    assert abs(moved - TARGET_UNDERSTEER_DEG_PER_G) <= UNDERSTEER_TOLERANCE_DEG_PER_G
    assert own - moved > 0.5  # it did move: the car alone has 1.67 deg/g
    check_quoted("tv.constant_radius_gradient_deg_per_g", moved)


def _series(axle: str):
    return sine_with_dwell_series(CAR, CAR.vehicle, lambda: {"tv": TorqueVectoring(
        vehicle=DESIGN, axle=axle)}, base=BASE_AMPLITUDE)


def test_front_axle_vectoring_alone_passes_the_fmvss126_series():
    result = _series("front")
    for amplitude, run in zip(result.amplitudes, result.results, strict=True):
        assert run.ratio_at_1_00 <= FMVSS126_RATIO_LIMITS[1.00], amplitude
        assert run.ratio_at_1_75 <= FMVSS126_RATIO_LIMITS[1.75], amplitude
        if result.responsive_required(amplitude):
            assert run.lateral_displacement >= FMVSS126_DISPLACEMENT_LIMIT, amplitude
    assert result.passed and result.amplitudes[-1] == pytest.approx(270.0)
    check_quoted("tv.series_ratio_at_1_00", result.worst()["ratio_at_1_00"])


def test_rear_axle_vectoring_holds_the_series_only_to_its_middle():
    """On the rear axle the split costs the rear tyres the lateral force that holds the car:
    the largest amplitude it passes is reported."""
    result = _series("rear")
    passing = [a for a, run in zip(result.amplitudes, result.results, strict=True)
               if run.stable]
    largest = max(a for a in passing if all(b in passing for b in result.amplitudes
                                             if b <= a))
    assert not result.passed
    assert 4 * BASE_AMPLITUDE < largest < 270.0
    check_quoted("tv.rear_axle_largest_amplitude_deg", largest)


def test_fused_and_numeric_runs_agree():
    test = sine_with_dwell_test(CAR.vehicle, 180.0, 80.0, None)
    fused = simulate(CAR, {"tv": TorqueVectoring(vehicle=DESIGN)}, test, fused=True)
    numeric = simulate(CAR, {"tv": TorqueVectoring(vehicle=DESIGN)}, test, fused=False)
    for name in ("drive_torque_fl", "drive_torque_fr", "yaw_rate", "tv_yaw_moment",
                 "tv_yaw_rate_reference", "tv_yaw_moment_request"):
        scale = 1 + np.abs(numeric[name]).max()
        assert np.abs(fused[name] - numeric[name]).max() <= 1e-9 * scale, name


def test_the_target_gradient_is_read_in_deg_per_g():
    control = TorqueVectoring(vehicle=DESIGN, understeer_gradient_deg_per_g=1.0)
    assert control.target_gradient == pytest.approx(math.radians(1.0) / GRAVITY)


def test_bad_settings_are_refused_with_what_was_expected():
    with pytest.raises(ConfigError, match="axle must be one of"):
        TorqueVectoring(vehicle=DESIGN, axle="middle")
    with pytest.raises(ConfigError, match="understeering"):
        TorqueVectoring(vehicle=dataclasses.replace(
            DESIGN, cornering_stiffness_rear=0.5 * DESIGN.cornering_stiffness_front))
    with pytest.raises(ParameterError, match="understeer_gradient_deg_per_g"):
        TorqueVectoring(vehicle=DESIGN, understeer_gradient_deg_per_g=-1.0)
    with pytest.raises(ParameterError, match="max_motor_power"):
        TorqueVectoring(vehicle=DESIGN, max_motor_power=0.0)
    with pytest.raises(ConfigError, match="drive_torque_rl"):
        simulate(CAR, {"tv": TorqueVectoring(vehicle=DESIGN, axle="rear"),
                       "other": TorqueVectoring(vehicle=DESIGN, axle="rear")},
                 sine_with_dwell_test(CAR.vehicle, 90.0, 80.0, None), t_final=0.1)


def test_the_drivers_publish_what_a_vectoring_splits_when_asked():
    from vdc.maneuvers.driver import PreviewDriver, SpeedDriver
    from vdc.maneuvers.paths import circle

    publishing = SpeedDriver(publish_drive=True)
    assert not any(name.startswith("drive_torque_") for name in publishing.output_names)
    assert publishing.published_names == ("drive_torque_demand",)
    plain = SpeedDriver()
    y, r = {"vx": 10.0}, {"speed_reference": 12.0}
    sample = publishing.step(0.0, y, r)
    assert sample["drive_torque_demand"] == pytest.approx(sum(
        value for name, value in plain.step(0.0, y, r).items()
        if name.startswith("drive_torque_")))
    braking = publishing.step(0.0, {"vx": 14.0}, r)
    assert braking["drive_torque_demand"] == 0.0 and braking["brake_torque_fl"] > 0
    assert SpeedDriver().published_names == ()
    driver = PreviewDriver(circle(100.0), vehicle=CAR.vehicle, publish_steer=True)
    y = {"x_position": 0.0, "y_position": 0.0, "yaw_angle": 0.0, "side_slip": 0.0,
         "vx": 15.0, "yaw_rate": 0.1}
    sample = driver.step(0.0, y, {})
    assert driver.published_names == ("driver_steer",)
    assert sample["driver_steer"] == sample["steer_front"] != 0.0


def test_a_steer_or_demand_signal_the_run_does_not_give_is_refused_not_read_as_zero():
    test = sine_with_dwell_test(CAR.vehicle, 90.0, 80.0, None)
    with pytest.raises(ConfigError, match="'driver_steer' from the driver"):
        simulate(CAR, {"tv": TorqueVectoring(vehicle=DESIGN, steer_signal="driver_steer")},
                 test, t_final=0.1)
    with pytest.raises(ConfigError, match="'drive_torque_demand' from the driver"):
        simulate(CAR, {"tv": TorqueVectoring(vehicle=DESIGN,
                                             demand_signal="drive_torque_demand")},
                 test, t_final=0.1)

