"""One truth per vehicle: a preset's cornering stiffness reaches the nonlinear plants.

The linear bicycle of a vehicle and the plant built from it are one car: the plant fits its
tyres to the vehicle's axle cornering stiffness (vdc.tires.axle_tires), so presets that
differ in handling handle differently on the plant too.
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np
import pytest

import linear_models as lm
from vdc.cornering import understeer_gradient
from vdc.errors import ParameterError
from vdc.params import VehicleParams, preset
from vdc.plants import NonlinearBicycle, PlanarVehicle
from vdc.plants.trim import cornering_trim
from vdc.tires import (
    CorneringScaled,
    LateralCoefficients,
    LinearTire,
    MagicFormula,
    load_tir,
    vehicle_on_tires,
)

VEHICLE_PRESETS = ("midsize_sedan", "oversteer_sedan", "high_cg_suv")
SPEEDS = (20.0, 30.0)  # [m/s]
BICYCLE_AGREEMENT = 0.01
"""Relative (Frobenius) gap allowed between the plant's lateral dynamics and the bicycle's.
The four-wheel plant adds what the bicycle leaves out: the rolling resistance and the drive
force that balances it at a rolling trim (combined slip and F_x sin δ), about 0.3 % here."""
WHEEL_AND_LOAD_STATES = ("wheel_speed", "load_transfer")
"""The fast states of the planar plant: wheel spins (~300-700 rad/s) and the load-transfer
lags (50 rad/s), residualised to compare with the bicycle, which has neither."""


def _lateral_dynamics(plant, speed: float) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) of (v_y, r) from (δ_f, M_z) at a straight rolling trim, the fast states
    residualised (quasi-steady: ẋ_fast = 0)."""
    model = cornering_trim(plant, speed).linearize(plant)
    states = list(model.state_labels)
    slow = [states.index(name) for name in ("vy", "yaw_rate")]
    fast = [i for i, name in enumerate(states) if name.startswith(WHEEL_AND_LOAD_STATES)]
    inputs = [model.input_labels.index(name) for name in ("steer_front", "yaw_moment")]
    a, b = np.asarray(model.A), np.asarray(model.B)
    if not fast:
        return a[np.ix_(slow, slow)], b[np.ix_(slow, inputs)]
    gain = a[np.ix_(slow, fast)] @ np.linalg.inv(a[np.ix_(fast, fast)])
    return (a[np.ix_(slow, slow)] - gain @ a[np.ix_(fast, slow)],
            b[np.ix_(slow, inputs)] - gain @ b[np.ix_(fast, inputs)])


def _relative_gap(found: np.ndarray, expected: np.ndarray) -> float:
    return float(np.linalg.norm(found - expected) / np.linalg.norm(expected))


@pytest.mark.parametrize("plant_type", [PlanarVehicle, NonlinearBicycle])
@pytest.mark.parametrize("name", VEHICLE_PRESETS)
def test_every_preset_linearises_to_its_own_bicycle(name, plant_type):
    vehicle = preset(name)
    plant = plant_type(vehicle=vehicle)
    front, rear = plant.axle_tires  # the tyres as the plant runs them have the preset's C
    assert 2 * front.slip_stiffness(vehicle.static_load_front / 2)[1] == pytest.approx(
        vehicle.cornering_stiffness_front, rel=1e-12)
    assert 2 * rear.slip_stiffness(vehicle.static_load_rear / 2)[1] == pytest.approx(
        vehicle.cornering_stiffness_rear, rel=1e-12)
    assert plant.bicycle_parameters() == vehicle
    for speed in SPEEDS:
        a, b = _lateral_dynamics(plant, speed)
        bicycle = lm.bicycle(vehicle, speed)  # the preset itself, not the plant's reading of it
        assert _relative_gap(a, bicycle.A) < BICYCLE_AGREEMENT, (name, speed)
        assert _relative_gap(b, bicycle.B) < BICYCLE_AGREEMENT, (name, speed)


def _plant_understeer_gradient(plant, speed: float = 20.0) -> float:
    """K [rad/(m/s²)] of the plant from two steady turns: δ = L / R + K a_y."""
    wheelbase = plant.vehicle.wheelbase
    points = []
    for lateral_acceleration in (1.0, 2.0):
        radius = speed**2 / lateral_acceleration
        trim = cornering_trim(plant, speed, radius)
        points.append((lateral_acceleration, trim.input["steer_front"] - wheelbase / radius))
    (a1, d1), (a2, d2) = points
    return (d2 - d1) / (a2 - a1)


def test_the_oversteering_preset_oversteers_on_the_plant_and_has_a_critical_speed():
    plant = PlanarVehicle(vehicle=preset("oversteer_sedan"))
    gradient = _plant_understeer_gradient(plant)
    assert gradient < 0.0
    # the closed form of the bicycle with the preset's stiffness, (m/L)(l_r/C_f - l_f/C_r)
    assert gradient == pytest.approx(understeer_gradient(preset("oversteer_sedan")), rel=0.05)
    critical = math.sqrt(plant.vehicle.wheelbase / -gradient)  # δ = (L + K v²) / R = 0
    for speed, stable in ((0.9 * critical, True), (1.1 * critical, False)):
        model = cornering_trim(plant, speed).linearize(plant)
        growing = np.max(np.linalg.eigvals(np.asarray(model.A)).real)
        assert bool(growing < 1e-6) is stable, speed  # pose states: exact zeros
    # and the understeering sedan understeers on the same plant
    assert _plant_understeer_gradient(PlanarVehicle(vehicle=preset("midsize_sedan"))) > 0.0


def test_presets_that_differ_in_handling_run_differently():
    """A 2° step steer at 25 m/s: the weak rear axle turns the car far more."""
    from vdc import simulate

    yaw = {}
    for name in ("midsize_sedan", "oversteer_sedan"):
        run = simulate(PlanarVehicle(vehicle=preset(name)), None,
                       {"steer_front": math.radians(2.0)}, t_final=1.0, x0={"vx": 25.0})
        yaw[name] = run["yaw_rate"][-1]
    assert yaw["oversteer_sedan"] > 1.5 * yaw["midsize_sedan"] > 0.0


def test_a_scaled_tyre_keeps_its_grip_and_scales_only_its_cornering_stiffness():
    tyre = MagicFormula()
    scaled = CorneringScaled(tyre, 0.5)
    load = 4000.0
    alpha = np.radians(np.linspace(-89.0, 89.0, 357))
    assert scaled.slip_stiffness(load)[1] == pytest.approx(0.5 * tyre.slip_stiffness(load)[1])
    assert scaled.slip_stiffness(load)[0] == tyre.slip_stiffness(load)[0]
    peak = np.max(np.abs(tyre.forces(0.0, alpha, load).Fy))
    assert np.max(np.abs(scaled.forces(0.0, alpha, load).Fy)) == pytest.approx(peak, rel=1e-3)
    kappa = np.linspace(-1.0, 1.0, 41)
    np.testing.assert_array_equal(scaled.forces(kappa, 0.0, load).Fx,
                                  tyre.forces(kappa, 0.0, load).Fx)


def test_a_tyre_of_the_vehicles_stiffness_runs_as_given():
    tire = load_tir("MagicFormula61_Parameters")
    car = vehicle_on_tires(preset("midsize_sedan"), tire)
    assert PlanarVehicle(vehicle=car, tire=tire).axle_tires == (tire, tire)
    own = PlanarVehicle(vehicle=preset("midsize_sedan"), tire=tire, cornering_stiffness="tires")
    assert own.axle_tires == (tire, tire) and own.vehicle == car
    # the linear plant tyre of the narrow planar tests: C/2 per wheel is the vehicle's already
    linear = LinearTire(cornering_stiffness=car.cornering_stiffness_front / 2)
    assert PlanarVehicle(vehicle=car, tire=linear,
                         tire_rear=LinearTire(cornering_stiffness=car.cornering_stiffness_rear
                                              / 2)).axle_tires[0] is linear


def test_a_vehicle_and_tyres_of_different_cars_are_refused_with_both_values():
    car = dataclasses.replace(VehicleParams(), cornering_stiffness_rear=20_000.0)
    with pytest.raises(ParameterError, match=r"cornering_stiffness_rear = 20000 N/rad is 0\.18"
                                             r"\d* x what its MagicFormula tyres give.*"
                                             r"vehicle_on_tires"):
        PlanarVehicle(vehicle=car)
    stiff_rear = MagicFormula(lateral=LateralCoefficients(a3=1.5 * LateralCoefficients().a3))
    with pytest.raises(ParameterError, match=r"the tyres given give a rear axle cornering "
                                             r"stiffness of 164\d+ N/rad .* the vehicle says "
                                             r"109340 N/rad: say which is the car's"):
        PlanarVehicle(tire_rear=stiff_rear)
    own = PlanarVehicle(tire_rear=stiff_rear, cornering_stiffness="tires")
    assert own.vehicle.cornering_stiffness_rear == pytest.approx(164_010, rel=1e-3)
    fitted = PlanarVehicle(tire_rear=stiff_rear, cornering_stiffness="vehicle")
    assert fitted.bicycle_parameters().cornering_stiffness_rear == pytest.approx(109_340.0)
    with pytest.raises(ParameterError, match=r"cornering_stiffness must be one of "
                                             r"\('auto', 'vehicle', 'tires'\).*got 'tyre'"):
        NonlinearBicycle(cornering_stiffness="tyre")
