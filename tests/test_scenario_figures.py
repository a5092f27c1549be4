"""Figures of a scenario: units on the axes, requirement limits drawn on their signals; the
signal unit table; every registry entry a scenario can name resolves to a real class."""

from __future__ import annotations

import copy
import math

import numpy as np
import pytest

from vdc.maneuvers.registry import MANEUVER_TYPES
from vdc.maneuvers.roads import RoadProfile
from vdc.params import QuarterCarParams, VehicleParams
from vdc.plants import PlanarVehicle
from vdc.scenarios import Scenario
from vdc.scenarios.assembly import ScenarioRoad
from vdc.scenarios.builtin_suite import BUILTIN_TABLES
from vdc.scenarios.figures import scenario_figures
from vdc.scenarios.registry import ACTUATORS, CONTROLLERS, PLANTS, resolve
from vdc.scenarios.spec import parse_spec
from vdc.signals import axis_label, signal_unit


def test_signal_units_come_from_the_base_name_and_are_never_guessed():
    assert axis_label("yaw_rate") == "yaw rate [deg/s]"
    assert axis_label("yaw_rate", display=False) == "yaw rate [rad/s]"
    assert axis_label("brake_torque_fl") == "brake torque fl [N m]"
    assert signal_unit("suspension_travel_rear") == "m"
    assert signal_unit("lateral_acceleration") == "m/s²"
    assert signal_unit("made_up_signal") is None
    assert axis_label("made_up_signal") == "made up signal"
    assert signal_unit("made_up_fl") is None


@pytest.fixture(scope="module")
def step_steer_result():
    table = copy.deepcopy(BUILTIN_TABLES["step_steer"])
    table["metrics"]["peak_yaw_rate"] = {"compute": "max_abs", "signal": "yaw_rate",
                                         "at_most": 0.25}
    table["metrics"]["steady_lateral_acceleration"]["at_least"] = 3.0
    return Scenario(parse_spec(table, "test")).run()


def test_run_figures_label_units_and_draw_the_requirement_limits(step_steer_result):
    figure = scenario_figures(step_steer_result)["step_steer_run.png"]
    axes = {axis.get_ylabel(): axis for axis in figure.axes}
    assert set(axes) == {"steer front [deg]", "yaw rate [deg/s]",
                         "lateral acceleration [m/s²]"}
    yaw_lines = sorted(tuple(line.get_ydata()) for line in axes["yaw rate [deg/s]"].lines[1:])
    limit = math.degrees(0.25)  # |yaw rate| ≤ 0.25 rad/s either side, drawn in deg/s
    assert yaw_lines == [pytest.approx((-limit, -limit)), pytest.approx((limit, limit))]
    acceleration = axes["lateral acceleration [m/s²]"].lines[1:]
    assert [tuple(line.get_ydata()) for line in acceleration] == [(3.0, 3.0)]
    assert "steady_lateral_acceleration >= 3" in acceleration[0].get_label()
    assert figure.axes[-1].get_xlabel() == "time [s]"


def test_every_registry_entry_resolves():
    for plant in PLANTS.values():
        assert isinstance(resolve(plant.plant), type) and isinstance(resolve(plant.parameters),
                                                                      type)
    for path in ACTUATORS.values():
        assert isinstance(resolve(path), type)
    flat = RoadProfile(np.array([0.0, 100.0]), np.zeros(2))
    wiring = {"vehicle": VehicleParams(), "params": QuarterCarParams(),
              "road": ScenarioRoad(flat, 10.0), "plant": PlanarVehicle()}
    for controller in CONTROLLERS.values():
        target = resolve(controller.cls)
        if not isinstance(target, type):  # a design function: what it designs is a controller
            designed = target(**{name: wiring[name] for name in controller.wired})
            # or a chain of them (sensors, estimators, the controller)
            targets = [type(c) for c in designed.values()] if isinstance(designed, dict) else [
                type(designed)]
        else:
            targets = [target]
        for each in targets:
            assert callable(getattr(each, "step", None)), controller.cls
    for kind in MANEUVER_TYPES.values():
        assert callable(kind.function())
