"""Nonlinear plants linearised with exact Jacobians equal the hand-written linear models."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
from linear_checks import frequency_response

import linear_models as lm
from vdc.params import HalfCarParams, preset
from vdc.plants import FullCar, HalfCar, PlanarVehicle, QuarterCar
from vdc.tires import LinearTire

BICYCLE_TOLERANCE = 1e-6  # relative; the 4-wheel model's track enters as (t/L)² ≈ 1e-7
RIDE_TOLERANCE = 1e-10    # relative; the same equations, assembled twice
SPEEDS = (10.0, 20.0, 35.0)


def _narrow_linear_planar(roll: bool = False, track: float = 1e-3) -> PlanarVehicle:
    """Linear tyres with the axle stiffnesses halved per wheel, no trail, no resistances."""
    car = dataclasses.replace(preset("midsize_sedan"), rolling_resistance=0.0,
                              drag_coefficient=0.0, track_front=track, track_rear=track)
    return PlanarVehicle(
        vehicle=car, roll=roll,
        tire=LinearTire(cornering_stiffness=car.cornering_stiffness_front / 2, pneumatic_trail=0.0),
        tire_rear=LinearTire(cornering_stiffness=car.cornering_stiffness_rear / 2,
                             pneumatic_trail=0.0),
    )


def _block(model, states, inputs):
    rows = [model.state_labels.index(s) for s in states]
    columns = [model.input_labels.index(u) for u in inputs]
    return model.A[np.ix_(rows, rows)], model.B[np.ix_(rows, columns)]


@pytest.mark.parametrize("speed", SPEEDS)
def test_planar_vehicle_linearises_to_the_bicycle_model(speed):
    plant = _narrow_linear_planar()
    linear = plant.linearize(plant.initial_state(speed), {})
    bicycle = lm.bicycle(plant.vehicle, speed)
    a, b = _block(linear, ("vy", "yaw_rate"), ("steer_front", "yaw_moment"))
    np.testing.assert_allclose(a, bicycle.A, rtol=BICYCLE_TOLERANCE)
    np.testing.assert_allclose(b, bicycle.B, rtol=BICYCLE_TOLERANCE, atol=1e-12)
    # The whole linearised plant (wheels, pose, load-transfer lags included) has the
    # bicycle's steer-to-yaw-rate response.
    frequencies = np.array([0.01, 0.3, 1.0, 3.0])
    np.testing.assert_allclose(
        frequency_response(linear, "yaw_rate", "steer_front", frequencies),
        frequency_response(bicycle, "yaw_rate", "steer_front", frequencies),
        rtol=BICYCLE_TOLERANCE,
    )


def test_planar_vehicle_with_its_real_track_has_the_bicycle_steady_state():
    plant = _narrow_linear_planar(track=1.55)
    speed = 20.0
    linear = plant.linearize(plant.initial_state(speed), {})
    bicycle = lm.bicycle(plant.vehicle, speed)
    slow = np.array([1e-5])  # [Hz]: the free speed state makes A singular at exactly 0
    np.testing.assert_allclose(
        frequency_response(linear, "yaw_rate", "steer_front", slow),
        frequency_response(bicycle, "yaw_rate", "steer_front", slow), rtol=1e-6,
    )


def test_planar_vehicle_with_roll_linearises_to_the_yaw_roll_model():
    plant = _narrow_linear_planar(roll=True)
    speed = 25.0
    linear = plant.linearize(plant.initial_state(speed), {})
    reference = lm.yaw_roll(plant.vehicle, speed)
    frequencies = np.array([0.05, 0.5, 2.0])
    for output in ("yaw_rate", "roll_angle"):
        np.testing.assert_allclose(
            frequency_response(linear, output, "steer_front", frequencies),
            frequency_response(reference, output, "steer_front", frequencies),
            rtol=BICYCLE_TOLERANCE,
        )
    np.testing.assert_allclose(
        frequency_response(linear, "roll_angle", "roll_moment_front", frequencies),
        frequency_response(reference, "roll_angle", "roll_moment", frequencies),
        rtol=BICYCLE_TOLERANCE,
    )


@pytest.mark.parametrize(
    "plant, reference",
    [
        (QuarterCar(params=preset("passenger_quarter_car")),
         lm.quarter_car(preset("passenger_quarter_car"))),
        (HalfCar(params=HalfCarParams()), lm.half_car_pitch(HalfCarParams())),
        (FullCar(params=preset("passenger_full_car")), lm.full_car(preset("passenger_full_car"))),
    ],
    ids=["quarter", "half", "full"],
)
def test_ride_plants_linearise_to_the_linear_builders(plant, reference):
    linear = plant.linearize(plant.initial_state(), {})
    for attribute in ("state_labels", "input_labels", "output_labels"):
        assert getattr(linear, attribute) == getattr(reference, attribute)
    for matrix in "ABCD":
        expected = getattr(reference, matrix)
        scale = RIDE_TOLERANCE * np.abs(expected).max()
        np.testing.assert_allclose(getattr(linear, matrix), expected, rtol=RIDE_TOLERANCE,
                                   atol=scale)
