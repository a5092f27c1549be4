"""Every runtime controller follows the protocol: dt, output_names, reset, step on mappings,
and returns exactly its commands and the signals it publishes."""

from __future__ import annotations

import math

import numpy as np
import pytest

from controllers import RuleBasedABS, SlipPI, SlipSlidingMode, TractionControl
from controllers.predictive.nmpc import NonlinearMPC
from controllers.yaw.esc import ESC
from vdc.maneuvers.driver import PreviewDriver, SpeedDriver
from vdc.maneuvers.paths import double_lane_change_path
from vdc.plants import HydraulicBrake, NonlinearBicycle, PlanarVehicle, series
from vdc.signals import signal_unit
from vdc.simulation import Controller

PLANT = PlanarVehicle()
HYDRAULIC = series(HydraulicBrake(), PLANT)
BICYCLE = NonlinearBicycle()
CONTROLLERS = [
    (RuleBasedABS(), HYDRAULIC), (SlipPI(), PLANT), (SlipSlidingMode(), PLANT),
    (TractionControl(), PLANT), (PreviewDriver(double_lane_change_path()), PLANT),
    (SpeedDriver(), PLANT),
    *((ESC(PLANT.vehicle, upper=upper, allocation=allocation), HYDRAULIC)
      for upper, allocation in (("lqr", "qp"), ("mpc", "single_wheel"), ("sliding_mode", "qp"))),
    (NonlinearMPC(BICYCLE, 0.05, 10, ("steer_front",), {"y_position": 1.0},
                  input_bounds={"steer_front": (-0.1, 0.1)}), BICYCLE),
]


@pytest.mark.parametrize("controller, plant", CONTROLLERS,
                         ids=[type(c).__name__ for c, _ in CONTROLLERS])
def test_controller_protocol_at_the_nominal_point(controller, plant):
    assert isinstance(controller, Controller)
    assert controller.dt > 0 and controller.output_names
    assert set(controller.output_names) <= set(plant.input_names)
    x = plant.initial_state(20.0)
    y = plant.outputs_by_name(x, plant.input_vector())
    r = {name: 1000.0 for name in plant.input_names} | {"speed_reference": 20.0}
    before_y, before_r = dict(y), dict(r)
    controller.reset()
    first = controller.step(0.0, y, r)
    second = controller.step(controller.dt, y, r)
    published = tuple(getattr(controller, "published_names", ()))
    assert not set(published) & {*plant.input_names, *plant.output_names}
    assert all(signal_unit(name) for name in published)
    for command in (first, second):
        assert set(command) == {*controller.output_names, *published}
        assert all(math.isfinite(v) for v in command.values())
    assert y == before_y and r == before_r  # inputs not mutated
    controller.reset()
    assert controller.step(0.0, y, r) == pytest.approx(first)  # reset restores the start


def test_slip_controllers_never_brake_more_than_the_driver():
    y = PLANT.outputs_by_name(PLANT.initial_state(25.0), PLANT.input_vector())
    y = dict(y) | {"wheel_speed_fl": 0.0}  # a locked wheel asks for release
    for controller in (SlipPI(), SlipSlidingMode()):
        controller.reset()
        for _ in range(5):
            command = controller.step(0.0, y, {f"brake_torque_{w}": 800.0
                                                for w in ("fl", "fr", "rl", "rr")})
        assert all(0.0 <= v <= 800.0 for v in command.values())
        assert command["brake_torque_fl"] < 800.0
    hydraulic = dict(HYDRAULIC.outputs_by_name(HYDRAULIC.initial_state(25.0),
                                               HYDRAULIC.input_vector()))
    assert np.isfinite(list(RuleBasedABS().step(0.0, hydraulic, {}).values())).all()
