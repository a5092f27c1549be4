"""Properties of the linear models over random parameter sets (hypothesis)."""

from __future__ import annotations

import dataclasses

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st
from linear_checks import frequency_response

import linear_models as lm
from vdc import cornering
from vdc.params import FullCarParams, QuarterCarParams, SuspensionCorner, VehicleParams

EXAMPLES = 60
DC_GAIN_TOLERANCE = 1e-9  # relative; random sets are less well conditioned than the presets
FASTEST = 120.0
"""[m/s] the fastest a car of these tests is driven: an oversteering set whose critical speed
lies beyond it (a nearly neutral car, lf = lr and equal stiffness to round-off, has one of
10⁸ m/s) is driven at the drawn ``speed`` instead, still below its critical speed."""

vehicles = st.builds(
    VehicleParams,
    mass=st.floats(800.0, 3000.0),
    sprung_mass=st.just(700.0),
    yaw_inertia=st.floats(800.0, 6000.0),
    lf=st.floats(0.8, 1.8),
    lr=st.floats(0.8, 1.8),
    cornering_stiffness_front=st.floats(30_000.0, 250_000.0),
    cornering_stiffness_rear=st.floats(30_000.0, 250_000.0),
)
corners = st.builds(
    SuspensionCorner,
    unsprung_mass=st.floats(15.0, 80.0),
    spring_stiffness=st.floats(8_000.0, 80_000.0),
    damping=st.floats(300.0, 8_000.0),
    tire_stiffness=st.floats(100_000.0, 400_000.0),
)


@settings(max_examples=EXAMPLES, deadline=None)
@given(vehicle=vehicles, speed_fraction=st.floats(0.05, 0.95), speed=st.floats(1.0, 60.0))
@example(vehicle=VehicleParams(mass=800.0, sprung_mass=700.0, yaw_inertia=800.0,
                               lf=0.8000000000000002, lr=0.8, cornering_stiffness_front=42994.0,
                               cornering_stiffness_rear=42994.0),
         speed_fraction=0.5, speed=1.0)  # neutral to round-off: critical speed 4.9e8 m/s
def test_bicycle_dc_gain_is_the_closed_form_for_any_stable_vehicle(vehicle, speed_fraction,
                                                                   speed):
    critical = cornering.critical_speed(vehicle)
    vx = speed_fraction * critical if critical < FASTEST else speed
    model = lm.bicycle(vehicle, vx)
    dc = frequency_response(model, "yaw_rate", "steer_front", np.array([0.0]))[0].real
    assert np.isclose(dc, cornering.yaw_rate_gain(vehicle, vx), rtol=DC_GAIN_TOLERANCE, atol=0)
    assert np.max(np.linalg.eigvals(model.A).real) < 0


@settings(max_examples=EXAMPLES, deadline=None)
@given(front=corners, rear=corners)
def test_passive_ride_models_are_asymptotically_stable(front, rear):
    params = FullCarParams(front=front, rear=rear)
    for model in (lm.full_car(params), lm.half_car_roll(params, actuator="anti_roll_bar")):
        assert np.max(np.linalg.eigvals(model.A).real) < 0
    quarter = QuarterCarParams(**{
        **dataclasses.asdict(front), "sprung_mass": 300.0,
    })
    assert np.max(np.linalg.eigvals(lm.quarter_car(quarter).A).real) < 0


@settings(max_examples=EXAMPLES, deadline=None)
@given(front=corners, rear=corners)
def test_a_level_road_raise_moves_the_full_car_rigidly(front, rear):
    model = lm.full_car(FullCarParams(front=front, rear=rear))
    zero = np.array([0.0])
    for corner in ("fl", "rr"):
        travel = sum(
            frequency_response(model, f"suspension_travel_{corner}", f"road_displacement_{w}",
                               zero)[0].real
            for w in ("fl", "fr", "rl", "rr")
        )
        assert abs(travel) < 1e-9
