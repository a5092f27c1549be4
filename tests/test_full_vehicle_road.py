"""The road under the 14-DOF car's wheels (FullVehicle(road=...)): each contact point reads its
track where it is, so a slowing or turning car meets the road it drives over."""

from __future__ import annotations

import numpy as np
import pytest

import vdc
from vdc.conventions import WHEELS
from vdc.errors import ParameterError
from vdc.maneuvers.roads import RoadProfile, iso8608_profile
from vdc.params.presets import preset
from vdc.plants import FullVehicle

CAR = preset("passenger_full_car")
LEFT = iso8608_profile("C", length=60.0, seed=1)
RIGHT = iso8608_profile("C", length=60.0, seed=2)
ON_ROAD = FullVehicle(params=CAR, road=(LEFT, RIGHT))
ON_INPUTS = FullVehicle(params=CAR)


def _ahead_of_cg(wheel: str) -> float:
    """x of a wheel ahead of the car's centre of gravity [m] (lf front, −lr rear)."""
    return CAR.vehicle.lf if wheel.startswith("f") else -CAR.vehicle.lr


def _random_level_state(rng, x_position: float) -> np.ndarray:
    """A state with heading 0 and pitch 0 (so each contact point's ground x is X + x_w, the
    swing arms and the roll moving it across only) and the rest random."""
    x = ON_ROAD.initial_state(rng.uniform(0.0, 30.0))
    names = ON_ROAD.state_names
    for name in ("y_position", "heave", "roll_angle", "vy", "yaw_rate", "heave_velocity",
                 "roll_rate", "pitch_rate", *(f"suspension_{k}_{w}" for k in
                                              ("travel", "velocity") for w in WHEELS)):
        x[names.index(name)] = rng.uniform(-0.03, 0.03)
    x[names.index("x_position")] = x_position
    return x


@pytest.mark.parametrize("x_position", [-5.0, 0.0, 1.234, 30.0, 58.7, 65.0])
def test_each_wheel_reads_its_track_at_its_distance_and_the_equations_are_the_inputs_plants(
        x_position):
    """The road heights are np.interp of the tracks at s_w = X + x_w − lf (0 off the profile),
    and the derivatives equal those of the plant fed these heights as inputs, to 1e-12."""
    rng = np.random.default_rng(int(100 * x_position) % 97)
    x = _random_level_state(rng, x_position)
    u = ON_ROAD.input_vector({"steer_front": 0.02, "brake_torque_fl": 300.0})
    outputs = ON_ROAD.outputs_by_name(x, u)
    heights = {}
    for wheel in WHEELS:
        track = LEFT if wheel.endswith("l") else RIGHT
        distance = x_position + _ahead_of_cg(wheel) - CAR.vehicle.lf
        heights[f"road_displacement_{wheel}"] = float(
            np.interp(distance, track.distance, track.height, left=0.0, right=0.0))
        assert outputs[f"road_displacement_{wheel}"] == pytest.approx(
            heights[f"road_displacement_{wheel}"], abs=1e-12)
    fed = ON_INPUTS.input_vector({"steer_front": 0.02, "brake_torque_fl": 300.0, **heights})
    np.testing.assert_allclose(ON_ROAD.derivative(0.0, x, u), ON_INPUTS.derivative(0.0, x, fed),
                               rtol=1e-12, atol=1e-9)


def test_the_road_is_not_an_input_but_an_output():
    assert not any(n.startswith("road_displacement") for n in ON_ROAD.input_names)
    assert all(f"road_displacement_{w}" in ON_ROAD.output_names for w in WHEELS)
    assert all(f"road_displacement_{w}" in ON_INPUTS.input_names for w in WHEELS)


def test_the_compiled_run_carries_each_road_own_heights():
    """Compiled C equals the CasADi VM for two roads (the tracks are constant arrays that the
    compiled library reads from its table: one library, each plant its own road)."""
    other = FullVehicle(params=CAR, road=(iso8608_profile("C", length=60.0, seed=3), RIGHT))
    runs = {}
    for key, plant in (("seed 1", ON_ROAD), ("seed 3", other)):
        x0 = plant.initial_state(15.0)
        for compiled in (False, True):
            runs[key, compiled] = vdc.simulate(plant, t_final=1.0, x0=x0, plant_dt=0.001,
                                               compiled=compiled)
    for key in ("seed 1", "seed 3"):
        for name in ("heave", "roll_angle", "road_displacement_fl", "normal_load_rl"):
            np.testing.assert_allclose(runs[key, True][name], runs[key, False][name],
                                       rtol=1e-9, atol=1e-12)
    assert not np.allclose(runs["seed 1", True]["road_displacement_fl"],
                           runs["seed 3", True]["road_displacement_fl"])


def test_a_scenario_gives_its_14_dof_car_the_profile_and_no_schedules():
    """``[road.profile]`` reaches the 14-DOF car as its road (the ABS pair's test in
    test_full_vehicle.py follows the rough stop along it); a ride plant still takes it as
    schedules at its one speed."""
    from vdc.scenarios import builtin
    from vdc.scenarios.assembly import road_profiles

    scenario = builtin("abs_full_vehicle_class_c")
    assembled = scenario.assemble()
    assert not any(name.startswith("road_displacement") for name in assembled.maneuver.signals)
    left, right = road_profiles(scenario.spec)
    plant_left, plant_right = assembled.vehicle_plant.road
    np.testing.assert_array_equal(plant_left.height, left.height)
    np.testing.assert_array_equal(plant_right.height, right.height)
    ride = builtin("ride_class_c").assemble()
    assert all(f"road_displacement_{w}" in ride.maneuver.signals for w in WHEELS)


@pytest.mark.parametrize(("road", "error", "message"), [
    (LEFT, ParameterError, "the \\(left, right\\) RoadProfile tracks"),
    ((LEFT, "flat"), ParameterError, "road \\(right\\) must be a RoadProfile"),
    ((LEFT, RoadProfile(np.array([0.0, 1.0, 1.0]), np.zeros(3))), ParameterError,
     "increase strictly"),
    ((LEFT, RoadProfile(np.array([0.0, 1.0]), np.zeros(3))), ParameterError, "one length"),
    ((LEFT, RoadProfile(np.array([0.0, np.nan]), np.zeros(2))), ParameterError, "non-finite"),
])
def test_a_bad_road_is_refused(road, error, message):
    with pytest.raises(error, match=message):
        FullVehicle(params=CAR, road=road)
