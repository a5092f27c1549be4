"""Road friction reaches the inputs each plant declares as its road, whatever their names, and a
friction that a plant cannot take is refused: never a rule on names, never a value ignored."""

from __future__ import annotations

import dataclasses
import gc

import numpy as np
import pytest

from vdc import simulate
from vdc.errors import ConfigError
from vdc.maneuvers import Maneuver, maneuver
from vdc.plants import (
    HydraulicBrake,
    LongitudinalVehicle,
    NonlinearBicycle,
    PlanarVehicle,
    QuarterCar,
    SingleWheel,
    series,
)
from vdc.simulation import wire
from vdc.simulation.object_cache import ObjectCache


def _road(plant, test) -> dict[str, object]:
    """Plant input → the schedule the wiring gives it, for the road friction inputs (the test's
    other schedules left out: they name the planar car's brakes)."""
    wiring = wire(plant, None, dataclasses.replace(test, signals={}), None, None, 1e-3, "rk4",
                  False, True)
    schedules = {name: schedule for _, name, schedule in wiring.open_loop}
    return {name: schedules[name] for name in plant.road_friction_inputs}


@pytest.mark.parametrize(("plant", "inputs"), [
    (PlanarVehicle(), ("mu_fl", "mu_fr", "mu_rl", "mu_rr")),
    (NonlinearBicycle(), ("mu",)),
    (SingleWheel(), ("mu",)),
    (LongitudinalVehicle(), ("mu_front", "mu_rear")),
    (series(HydraulicBrake(), PlanarVehicle()), ("mu_fl", "mu_fr", "mu_rl", "mu_rr")),
], ids=lambda value: type(value).__name__ if not isinstance(value, tuple) else "")
def test_one_friction_reaches_every_road_input_the_plant_declares(plant, inputs):
    assert tuple(plant.road_friction_inputs) == inputs
    assert _road(plant, maneuver("straight_braking", mu=0.35)) == dict.fromkeys(inputs, 0.35)


def test_a_split_road_reaches_each_wheel_and_its_axle_model_when_the_axle_agrees():
    split = maneuver("split_mu_braking", mu_left=0.9, mu_right=0.2)
    assert _road(PlanarVehicle(), split) == {"mu_fl": 0.9, "mu_fr": 0.2, "mu_rl": 0.9,
                                             "mu_rr": 0.2}
    front_to_back = dataclasses.replace(split, road_friction={"fl": 0.8, "fr": 0.8, "rl": 0.3,
                                                              "rr": 0.3})
    assert _road(LongitudinalVehicle(), front_to_back) == {"mu_front": 0.8, "mu_rear": 0.3}


def test_a_jumping_friction_is_one_schedule_on_every_input():
    test = maneuver("mu_jump", mu_before=0.9, mu_after=0.2, jump_time=1.0)
    road = _road(PlanarVehicle(), test)
    assert len({id(schedule) for schedule in road.values()}) == 1
    np.testing.assert_array_equal(road["mu_rl"](np.array([0.5, 1.5])), [0.9, 0.2])


def test_the_bicycle_brakes_on_the_braking_tests_road():
    """The braking test's μ reaches the bicycle's one road input through a whole run."""
    car = NonlinearBicycle()
    test = dataclasses.replace(maneuver("straight_braking", mu=0.3, speed_kph=60.0,
                                        duration=1.0),
                               signals={"longitudinal_force": -0.9 * 9.81 * car.vehicle.mass})
    run = simulate(car, None, test, plant_dt=1e-3)
    assert np.all(run["mu"] == 0.3)


@pytest.mark.parametrize(("plant", "road", "message"), [
    (QuarterCar(), 0.5, "QuarterCar has no road friction input"),
    (NonlinearBicycle(), {"fl": 0.9, "rl": 0.9, "fr": 0.2, "rr": 0.2},
     "one road under the wheels"),
    (LongitudinalVehicle(), {"fl": 0.9, "rl": 0.9, "fr": 0.2, "rr": 0.2},
     "input 'mu_front' is one road"),
    (PlanarVehicle(), {"fl": 0.9, "fr": 0.9, "rl": 0.9}, r"no value for the wheels \['rr'\]"),
    (PlanarVehicle(), {"fl": 0.9, "fr": 0.9, "rl": 0.9, "rr": 0.9, "left": 0.2},
     r"given for \['left'\]"),
])
def test_a_friction_the_plant_cannot_take_is_refused(plant, road, message):
    test = Maneuver("road", {}, 0.1, 10.0, road_friction=road)
    with pytest.raises(ConfigError, match=message):
        simulate(plant, None, test)


def test_a_friction_given_twice_is_refused():
    test = Maneuver("road", {"mu_fl": 0.4}, 0.1, 10.0, road_friction=0.5)
    with pytest.raises(ConfigError, match=r"gives \['mu_fl'\] both as road friction"):
        simulate(PlanarVehicle(), None, test)


def test_a_plant_may_declare_only_parameter_inputs_as_its_road():
    class SteeredRoad(NonlinearBicycle):
        def declared_road_friction(self):
            return {"steer_front": ("fl",)}

    with pytest.raises(ConfigError, match="with the role 'parameter'"):
        SteeredRoad().road_friction_inputs  # noqa: B018 - the check is the property's


def test_the_engine_keeps_entries_while_the_object_lives():
    cache = ObjectCache()

    class Owner:
        pass

    owner = Owner()
    cache.of(owner)["kept"] = 1
    assert cache.of(owner) == {"kept": 1} and len(cache) == 1
    del owner
    gc.collect()
    assert len(cache) == 0  # dropped with its object: a new object at that id starts empty
    unreferenceable = 3.5  # a float takes no weak reference: nothing is kept for it
    cache.of(unreferenceable)["kept"] = 1
    assert cache.of(unreferenceable) == {} and len(cache) == 0
