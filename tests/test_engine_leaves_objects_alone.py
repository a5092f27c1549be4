"""The engine keeps what it builds beside a plant or a controller, never inside it: a plant and
controllers watched for any attribute the engine's code sets, or any ``__dict__`` it opens,
through numeric, fused, batched and gradient runs."""

from __future__ import annotations

import sys
from pathlib import Path

import linear_models as lm
from controllers.optimal.lqr import lqr
from controllers.optimal.state_feedback import StateFeedback
from controllers.slip.slip_control import SlipPI
from vdc import simulate, simulate_batch
from vdc.maneuvers import maneuver
from vdc.plants import PlanarVehicle
from vdc.simulation.gradient import loop_gradient

ENGINE = str(Path(__file__).resolve().parents[1] / "vdc" / "simulation")
"""Where the engine's code lives: a frame from there touching a watched object is recorded."""
TOUCHED: list[str] = []


def _from_the_engine() -> bool:
    return sys._getframe(2).f_code.co_filename.startswith(ENGINE)


class Watched:
    """Records an attribute set, or the ``__dict__`` opened, by a frame of the engine."""

    def __getattribute__(self, name):
        if name == "__dict__" and _from_the_engine():
            TOUCHED.append(f"{type(self).__name__}.__dict__ opened")
        return super().__getattribute__(name)

    def __setattr__(self, name, value):
        if _from_the_engine():
            TOUCHED.append(f"{type(self).__name__}.{name} set")
        super().__setattr__(name, value)


class WatchedPlanar(Watched, PlanarVehicle):
    pass


class WatchedSlipPI(Watched, SlipPI):
    pass


class WatchedFeedback(Watched, StateFeedback):
    pass


def _feedback(plant, **options) -> WatchedFeedback:
    model = lm.bicycle(plant.bicycle_parameters(), 80 / 3.6, form="side_slip")
    design = lqr(model, {"yaw_rate": 1.0, "side_slip": 1.0}, {"yaw_moment": 1e-7})
    return WatchedFeedback(design, dt=0.01, **options)


def test_the_watch_sees_an_engine_frame_write_into_an_object():
    TOUCHED.clear()
    target = WatchedSlipPI()
    code = compile("target.__dict__['cache'] = 1\ntarget.kept = 2\n",
                   f"{ENGINE}/an_engine_module.py", "exec")
    exec(code, {"target": target})  # noqa: S102 - a frame inside the engine's folder
    assert TOUCHED == ["WatchedSlipPI.__dict__ opened", "WatchedSlipPI.kept set"]


def test_no_run_writes_into_the_plant_or_its_controllers():
    TOUCHED.clear()
    plant = WatchedPlanar()
    braking = maneuver("straight_braking", speed_kph=60.0, duration=0.5)
    steer = maneuver("step_steer", amplitude_deg=20.0, vehicle=plant.vehicle)
    abs_control = WatchedSlipPI(plant.vehicle)
    for fused in (False, True):
        simulate(plant, {"abs": abs_control}, braking, fused=fused)
        simulate(plant, {"lqr": _feedback(plant)}, steer, t_final=0.3, fused=fused)
    simulate_batch(plant, {"abs": abs_control}, [braking, braking], backend="threads",
                   workers=2)
    feedback = _feedback(plant, gains_given=True)
    loop_gradient(plant, {"lqr": feedback}, steer, feedback.gain_names(), signal="yaw_rate",
                  t_final=0.2)
    assert TOUCHED == []
