"""Plant physics against closed forms: actuators, series, ride nonlinearities, resistances."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from vdc import simulate
from vdc.conventions import GRAVITY
from vdc.errors import ConfigError, ParameterError
from vdc.params import FullCarParams, QuarterCarParams
from vdc.plants import (
    EngineTorque,
    FullCar,
    HydraulicBrake,
    LongitudinalVehicle,
    PlanarVehicle,
    QuarterCar,
    Series,
    SingleWheel,
    SuspensionActuator,
    SuspensionNonlinearity,
    series,
)
from vdc.plants.actuators import BAR

RATE_TOLERANCE = 1e-9  # relative: the rate limits are exact clips


def _run(plant, schedule, t_final, x0=None):
    return simulate(plant, None, schedule, t_final=t_final, x0=x0, plant_dt=1e-3)


def test_brake_pressure_builds_and_dumps_at_the_valve_rates():
    brake = HydraulicBrake(wheels=("",), time_constant=0.005)
    build = _run(brake, {"brake_pressure_command": 100 * BAR}, 0.2)
    rise = np.diff(build["brake_pressure"]) / 1e-3
    assert rise.max() <= brake.build_rate * (1 + RATE_TOLERANCE)
    assert build["brake_pressure"][-1] == pytest.approx(100 * BAR, rel=1e-3)
    assert build["brake_torque"][-1] == pytest.approx(brake.torque_gain * 100 * BAR, rel=1e-3)
    dump = _run(brake, {"brake_pressure_command": 0.0}, 0.2, x0=[100 * BAR])
    fall = np.diff(dump["brake_pressure"]) / 1e-3
    assert fall.min() >= -brake.dump_rate * (1 + RATE_TOLERANCE)
    clipped = _run(brake, {"brake_pressure_command": 1e9}, 0.5)
    assert clipped["brake_pressure"][-1] == pytest.approx(brake.max_pressure, rel=1e-3)


def test_engine_torque_is_rate_limited_and_split():
    engine = EngineTorque(split_front=1.0, rate_limit=5000.0, time_constant=0.01)
    run = _run(engine, {"drive_torque_command": 2000.0}, 0.6)
    assert np.max(np.diff(run["engine_torque"]) / 1e-3) <= 5000.0 * (1 + RATE_TOLERANCE)
    assert run["engine_torque"][-1] == pytest.approx(2000.0, rel=1e-3)
    assert run["drive_torque_fl"][-1] == pytest.approx(1000.0, rel=1e-3)
    assert np.all(run["drive_torque_rl"] == 0.0)
    with pytest.raises(ParameterError, match="split_front"):
        EngineTorque(split_front=1.5)


def test_suspension_actuator_bandwidth_and_force_limit():
    actuator = SuspensionActuator(corners=("",), bandwidth=5.0, max_force=1000.0)
    run = _run(actuator, {"actuator_force_command": 500.0}, 0.5)
    time_constant = 1 / (2 * np.pi * 5.0)
    index = int(round(time_constant / 1e-3))
    assert run["actuator_force"][index] == pytest.approx(500.0 * (1 - np.exp(-1)), rel=0.02)
    saturated = _run(actuator, {"actuator_force_command": 5000.0}, 0.5)
    assert saturated["actuator_force"].max() == pytest.approx(1000.0)
    with pytest.raises(ParameterError, match="bandwidth"):
        SuspensionActuator(bandwidth=0.0)


def test_series_passes_signals_by_name():
    plant = series(HydraulicBrake(time_constant=0.005), PlanarVehicle())
    assert "brake_pressure_command_fl" in plant.input_names
    assert "brake_torque_fl" not in plant.input_names
    run = _run(plant, {f"brake_pressure_command_{w}": 60 * BAR for w in ("fl", "fr", "rl", "rr")},
               1.0, x0=plant.initial_state(20.0))
    assert run["vx"][-1] < 20.0 - 3.0  # the brakes act on the vehicle
    assert run["brake_torque_fl"][-1] == pytest.approx(HydraulicBrake().torque_gain * 60 * BAR,
                                                       rel=1e-3)
    with pytest.raises(ConfigError, match="nothing to connect"):
        Series(EngineTorque(), QuarterCar())
    with pytest.raises(ConfigError, match="at least two"):
        series(PlanarVehicle())


def test_quarter_car_damper_is_asymmetric_and_stops_engage():
    nonlinear = QuarterCar(nonlinearity=SuspensionNonlinearity(rebound_ratio=2.0,
                                                               bump_stop_clearance=0.05))
    p = nonlinear.params
    index = {n: i for i, n in enumerate(nonlinear.state_names)}
    u = nonlinear.input_vector()

    def body_acceleration(**state):
        x = np.zeros(4)
        for name, value in state.items():
            x[index[name]] = value
        return nonlinear.derivative(0.0, x, u)[index["body_velocity"]]

    rebound = body_acceleration(body_velocity=0.1)     # extending: body moving up
    compression = body_acceleration(body_velocity=-0.1)
    assert rebound == pytest.approx(-2.0 * p.damping * 0.1 / p.sprung_mass)
    assert compression == pytest.approx(p.damping * 0.1 / p.sprung_mass)
    free = body_acceleration(body_displacement=-0.04)  # inside the clearance
    stopped = body_acceleration(body_displacement=-0.06)  # 1 cm into the bump stop
    assert free == pytest.approx(p.spring_stiffness * 0.04 / p.sprung_mass)
    extra = nonlinear.nonlinearity.bump_stop_stiffness * 0.01 / p.sprung_mass
    assert stopped == pytest.approx(p.spring_stiffness * 0.06 / p.sprung_mass + extra)


def test_tyre_lifts_off_instead_of_pulling_the_wheel_down():
    plant = QuarterCar()
    x = plant.initial_state()
    x[plant.state_names.index("wheel_displacement")] = 0.5  # far above the road
    outputs = plant.outputs_by_name(x, plant.input_vector())
    static = plant.static_tire_loads[0]
    assert static == pytest.approx((plant.params.sprung_mass + plant.params.unsprung_mass)
                                   * GRAVITY)
    assert outputs["dynamic_tire_force"] == pytest.approx(-static)  # total tyre load zero


def test_full_car_static_loads_carry_the_car():
    plant = FullCar()
    p = plant.params
    total = (p.vehicle.sprung_mass + 2 * p.front.unsprung_mass + 2 * p.rear.unsprung_mass)
    assert plant.static_tire_loads.sum() == pytest.approx(total * GRAVITY)
    front_share = plant.static_tire_loads[:2].sum() - 2 * p.front.unsprung_mass * GRAVITY
    assert front_share == pytest.approx(p.vehicle.sprung_mass * GRAVITY * p.vehicle.lr
                                        / p.vehicle.wheelbase)


def test_coast_down_grade_and_wind():
    car = dataclasses.replace(LongitudinalVehicle().vehicle, rolling_resistance=0.0)
    plant = LongitudinalVehicle(vehicle=car)
    speed = 30.0
    x = plant.initial_state(speed)
    acceleration = plant.outputs_by_name(x, plant.input_vector())["longitudinal_acceleration"]
    assert acceleration == pytest.approx(-car.aero_drag_factor * speed**2 / car.mass, rel=1e-9)
    tailwind = plant.input_vector({"wind_speed": speed})
    assert plant.outputs_by_name(x, tailwind)["aero_drag"] == pytest.approx(0.0, abs=1e-9)
    grade = plant.input_vector({"grade": 0.05, "wind_speed": speed})
    assert plant.outputs_by_name(x, grade)["longitudinal_acceleration"] == pytest.approx(
        -GRAVITY * np.sin(0.05), rel=1e-9)


def test_single_wheel_rolls_steadily_when_the_drive_torque_meets_rolling_resistance():
    car = dataclasses.replace(SingleWheel().vehicle, drag_coefficient=0.0)
    plant = SingleWheel(vehicle=car)
    load = plant.mass * GRAVITY
    torque = car.rolling_resistance * load * car.wheel_radius * np.tanh(20.0 / car.wheel_radius)
    x_dot = plant.derivative(0.0, plant.initial_state(20.0),
                             plant.input_vector({"drive_torque": torque}))
    np.testing.assert_allclose(x_dot, 0.0, atol=1e-9)


def test_a_left_turn_loads_the_right_wheels_and_rolls_the_body_left_side_up():
    plant = PlanarVehicle(roll=True)
    run = _run(plant, {"steer_front": 0.03}, 3.0, x0=plant.initial_state(20.0))
    assert run["load_transfer_ratio"][-1] > 0.1
    assert run["normal_load_fr"][-1] > run["normal_load_fl"][-1]
    assert run["roll_angle"][-1] > 0
    car = plant.vehicle
    gradient = car.sprung_mass * car.roll_arm / (
        car.roll_stiffness_front + car.roll_stiffness_rear
        - car.sprung_mass * GRAVITY * car.roll_arm)
    assert run["roll_angle"][-1] == pytest.approx(gradient * run["lateral_acceleration"][-1],
                                                  rel=0.02)


def test_plants_reject_bad_parameters():
    with pytest.raises(ParameterError, match="load_transfer_time_constant"):
        PlanarVehicle(load_transfer_time_constant=0.0)
    with pytest.raises(TypeError, match="tire"):
        PlanarVehicle(tire="magic formula")
    with pytest.raises(ParameterError, match="corner_mass"):
        SingleWheel(corner_mass=-1.0)
    with pytest.raises(ParameterError, match="tire_damping"):
        QuarterCar(params=QuarterCarParams(tire_damping=10.0))
    with pytest.raises(TypeError, match="params"):
        FullCar(params=QuarterCarParams())
    with pytest.raises(ParameterError, match="rebound_ratio"):
        SuspensionNonlinearity(rebound_ratio=0.0)
    assert isinstance(FullCar().params, FullCarParams)
