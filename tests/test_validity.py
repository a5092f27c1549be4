"""Model validity: what a plant can follow it follows (a wheel lifting off), what it cannot it
stops on with a named error at the instant (a rollover, a roll angle beyond a linear model)."""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np
import pytest
from quoted_numbers import check_quoted

from vdc import simulate
from vdc.errors import ConfigError, ParameterError, ValidityError
from vdc.maneuvers import fishhook, step_steer
from vdc.params import VehicleParams
from vdc.plants import NonlinearBicycle, PlanarVehicle
from vdc.plants.base import Plant
from vdc.tires import LinearTire
from vdc.validity import ValidityLimit

BASE = VehicleParams()
HIGH_CG = 1.1
"""[m] The issue's high centre of gravity, on a 1.4 m track."""


def _high_cg_vehicle() -> VehicleParams:
    """The high-CG vehicle with its roll inertia moved to the new roll arm (parallel axes)."""
    about_cg = BASE.roll_inertia - BASE.sprung_mass * BASE.roll_arm**2
    arm = HIGH_CG - BASE.roll_center_height
    return dataclasses.replace(BASE, cg_height=HIGH_CG, track_front=1.4, track_rear=1.4,
                               roll_inertia=about_cg + BASE.sprung_mass * arm**2)


def test_a_roll_inertia_below_the_parallel_axis_term_is_refused():
    """The issue's vehicle kept the 550 kg m² of a 0.45 m roll arm at 1.0 m: its coupled roll
    equation has a negative effective inertia and rolled to 1.7e8 rad."""
    with pytest.raises(ParameterError, match=r"roll_inertia .* at least m_s h² = 1340 kg m²"):
        dataclasses.replace(BASE, cg_height=HIGH_CG, track_front=1.4, track_rear=1.4)


@pytest.mark.parametrize("roll", [True, False], ids=["roll", "no_roll"])
def test_the_high_cg_fishhook_stops_when_the_car_starts_to_roll_over(roll):
    vehicle = _high_cg_vehicle()
    plant, test = PlanarVehicle(vehicle=vehicle, roll=roll), fishhook(vehicle=vehicle)
    with pytest.raises(ValidityError, match="rolling over") as caught:
        simulate(plant, None, test)
    error = caught.value
    assert (error.plant, error.signal, error.value) == ("PlanarVehicle", "load_transfer_ratio",
                                                        1.0)
    free = simulate(plant, None, test, t_final=error.time + 0.05, validity_limits=False)
    left = free["normal_load_fl"] + free["normal_load_rl"]
    first = free.time[np.argmax(left <= 0.0)]  # the first step with the left side in the air
    assert error.time == pytest.approx(first, abs=1e-9)
    before = free.time <= error.time
    assert np.isfinite(free.states[before]).all()
    # one wheel lifted before the side did: zero load, no tyre force, the run goes on
    lifted = before & (free["normal_load_rl"] == 0.0) & (free["normal_load_fl"] > 0.0)
    assert lifted.any()
    assert np.all(free["tire_force_y_rl"][lifted] == 0.0)
    assert np.all(free["tire_force_x_rl"][lifted] == 0.0)
    if roll:  # the case docs/simulation.md describes
        check_quoted("high_cg_fishhook.first_wheel_lift_s", free.time[np.argmax(lifted)])
        check_quoted("high_cg_fishhook.rolling_over_s", error.time)


def test_a_roll_angle_beyond_the_linear_roll_model_is_named():
    plant = PlanarVehicle(roll=True, roll_angle_limit=0.02)
    with pytest.raises(ValidityError, match=r"roll_angle = 0\.02.*\|roll_angle\| < 0\.02.*"
                                            r"linear roll model") as caught:
        simulate(plant, None, step_steer(60.0, speed_kph=80.0))
    assert caught.value.time > 0.5  # the step starts at 0.5 s


def test_the_single_track_model_cannot_stop():
    with pytest.raises(ValidityError, match=r"vx = -?0\.0.*vx > 0.*wheel spin"):
        simulate(NonlinearBicycle(), None, {"longitudinal_force": -6000.0}, t_final=10.0,
                 x0={"vx": 10.0})


def test_the_check_can_be_left_out_to_look_at_what_happens_past_the_limit():
    plant = PlanarVehicle(roll=True, roll_angle_limit=0.02)
    run = simulate(plant, None, step_steer(60.0, speed_kph=80.0), validity_limits=False)
    assert np.abs(run["roll_angle"]).max() > 0.02


@dataclass(frozen=True, kw_only=True)
class WrongLimit(Plant):
    state_names = ("position",)
    input_names = ("force",)
    output_names = ("position",)
    signal_units = {"position": "m", "force": "m/s"}

    def equations(self, x, u):
        return {"position": u.force}, {"position": x.position}

    def validity_limits(self):
        return (ValidityLimit("positon", upper=1.0),)


def test_a_limit_on_no_output_is_named_with_a_suggestion():
    with pytest.raises(ConfigError, match="'positon', which is no output. Did you mean "
                                          "'position'"):
        simulate(WrongLimit(), None, None, t_final=0.1)


def test_the_limit_text_says_the_interval():
    assert ValidityLimit("a", -1.0, 1.0).describe() == "|a| < 1"
    assert ValidityLimit("a", upper=2.0).describe() == "a < 2"
    assert ValidityLimit("a", lower=0.0).describe() == "a > 0"
    assert ValidityLimit("a", 0.5, 2.0).describe() == "0.5 < a < 2"


def test_a_small_slip_tyre_model_stops_the_run_where_it_ends():
    """The unsaturated linear tyre holds for |α| < 0.1 rad (the lecture's 4–8°): a 180° step
    steer at 80 km/h drives it past that; on the friction circle it runs on."""
    test = step_steer(180.0, speed_kph=80.0)
    with pytest.raises(ValidityError, match=r"slip_angle_f[lr] = 0\.1.*\|slip_angle_f[lr]\| < "
                                            r"0\.1: LinearTire holds for small slip only"):
        simulate(PlanarVehicle(tire=LinearTire(), cornering_stiffness="tires"), None, test)
    with pytest.raises(ValidityError, match="slip_angle_front"):
        simulate(NonlinearBicycle(tire=LinearTire(), cornering_stiffness="tires"), None,
                 test)
    run = simulate(PlanarVehicle(tire=LinearTire(saturate=True), cornering_stiffness="tires"),
                   None, test)
    assert np.abs(run["slip_angle_fl"]).max() > 0.1
    assert LinearTire().slip_range() == (0.1, 0.1)
    assert LinearTire(saturate=True).slip_range() is None


@pytest.mark.parametrize("compiled", [False, True])
def test_the_period_function_says_whether_a_period_is_sound(compiled):
    """ok = 1 only when every value is finite and inside every limit: a period with one slip
    beyond the linear tyre's range, or one non-finite state, is 0 (so that the loop examines
    it), a period well inside is 1."""
    plant = PlanarVehicle(tire=LinearTire(), cornering_stiffness="tires")
    function = plant.period_function(1e-3, 4, compiled=compiled, checked=True)
    inputs = np.repeat(plant.input_vector()[:, None], 4, axis=1)
    straight = plant.initial_state(20.0)
    assert function(straight, inputs)[-1].item() == 1.0
    spinning = plant.state_vector({"vx": 20.0, "wheel_speed_fl": 2 * 20.0 / 0.31})
    assert function(spinning, inputs)[-1].item() == 0.0  # κ_fl ≈ 1, beyond 0.1
    broken = straight.copy()
    broken[plant.state_names.index("vy")] = np.nan
    assert function(broken, inputs)[-1].item() == 0.0
