"""The sampled-data loop: timing, wiring by name, results, stop conditions and bad input."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import matplotlib
import numpy as np
import pytest

from vdc import simulate
from vdc.compiled import compiler
from vdc.errors import ConfigError, ParameterError, SimulationError
from vdc.plants import (
    EngineTorque,
    FullCar,
    HalfCar,
    HydraulicBrake,
    LongitudinalVehicle,
    PlanarVehicle,
    QuarterCar,
    SingleWheel,
    SuspensionActuator,
    series,
)
from vdc.plants.base import Plant
from vdc.simulation import Standstill

matplotlib.use("Agg")

ALL_PLANTS = [
    SingleWheel(), LongitudinalVehicle(), PlanarVehicle(), PlanarVehicle(roll=True,
                                                                         rear_steer=True),
    QuarterCar(), HalfCar(params=__import__("vdc.params", fromlist=["HalfCarParams"])
                          .HalfCarParams()), FullCar(),
    HydraulicBrake(), EngineTorque(), SuspensionActuator(),
    series(HydraulicBrake(), EngineTorque(), PlanarVehicle()),
]


@dataclass
class Recorder:
    """A controller that counts its calls and commands a constant."""

    dt: float
    signal: str
    value: float
    output_names: tuple[str, ...] = field(init=False)
    calls: list = field(default_factory=list)

    def __post_init__(self):
        self.output_names = (self.signal,)

    def reset(self):
        self.calls.clear()

    def step(self, t, y, r):
        self.calls.append((t, dict(y), dict(r)))
        return {self.signal: self.value}


@pytest.mark.parametrize("plant", ALL_PLANTS, ids=lambda p: type(p).__name__)
def test_every_plant_follows_the_protocol(plant):
    names = (*plant.state_names, *plant.input_names, *plant.output_names)
    assert all(isinstance(n, str) and n for n in names)
    for group in (plant.state_names, plant.input_names, plant.output_names):
        assert len(set(group)) == len(group)
    x0, u0 = plant.initial_state(15.0), plant.input_vector()
    before = (x0.copy(), u0.copy())
    x_dot, y = plant.derivative(0.0, x0, u0), plant.output(0.0, x0, u0)
    assert x_dot.shape == (len(plant.state_names),) and np.all(np.isfinite(x_dot))
    assert y.shape == (len(plant.output_names),) and np.all(np.isfinite(y))
    np.testing.assert_array_equal(x0, before[0])
    np.testing.assert_array_equal(u0, before[1])
    linear = plant.linearize(x0, u0)
    assert linear.A.shape == (len(plant.state_names),) * 2 and np.all(np.isfinite(linear.A))
    system = plant.to_iosys()
    np.testing.assert_allclose(system._rhs(0.0, x0, u0), x_dot)
    assert plant.dt == 0.0


def test_controllers_run_at_their_own_rates_and_hold_their_outputs():
    plant = SingleWheel()
    fast, slow = Recorder(0.002, "brake_torque", 300.0), Recorder(0.010, "drive_torque", 50.0)
    result = simulate(plant, {"fast": fast, "slow": slow}, None, t_final=0.1,
                      x0=plant.initial_state(20.0))
    assert len(fast.calls) == 50 and len(slow.calls) == 10
    np.testing.assert_allclose([c[0] for c in slow.calls], np.arange(10) * 0.01, atol=1e-12)
    assert np.all(result["brake_torque"] == 300.0) and np.all(result["drive_torque"] == 50.0)
    assert set(fast.calls[0][1]) == set(plant.output_names)


def test_a_controller_overrides_the_schedule_and_reads_it_as_its_demand():
    plant = SingleWheel()
    controller = Recorder(0.01, "brake_torque", 100.0)
    result = simulate(plant, [controller], {"brake_torque": 900.0, "mu": 0.5}, t_final=0.05,
                      x0=plant.initial_state(20.0))
    assert np.all(result["brake_torque"] == 100.0)
    assert np.all(result["mu"] == 0.5)
    assert controller.calls[0][2]["brake_torque"] == 900.0


def test_schedules_are_sampled_at_the_middle_of_each_step():
    plant = SingleWheel()
    result = simulate(plant, None, {"drive_torque": lambda t: 1000.0 * t}, t_final=0.01,
                      x0=plant.initial_state(10.0), plant_dt=1e-3)
    steps = result.time[:-1]  # the last row is the state at t_final, under the last input
    np.testing.assert_allclose(result["drive_torque"][:-1], 1000.0 * (steps + 5e-4))
    assert result.time[-1] == 0.01 and result["drive_torque"][-1] == result["drive_torque"][-2]


def test_result_signals_pandas_and_plot(tmp_path):
    plant = PlanarVehicle()
    result = simulate(plant, None, {"steer_front": 0.01}, t_final=0.2,
                      x0=plant.initial_state(20.0))
    assert result.time.shape == (201,) and result.time[-1] == pytest.approx(0.2)
    frame = result.to_pandas()
    assert frame.index.name == "time" and "yaw_rate" in frame and "steer_front" in frame
    np.testing.assert_array_equal(frame["yaw_rate"].to_numpy(), result["yaw_rate"])
    assert result.final_state["vx"] == pytest.approx(result["vx"][-1])
    figure = result.plot(["yaw_rate", "lateral_acceleration"], path=tmp_path / "run.png")
    assert len(figure.axes) == 2 and (tmp_path / "run.png").stat().st_size > 10_000
    with pytest.raises(ConfigError, match="Did you mean 'yaw_rate'"):
        result["yawrate"]


def test_standstill_ends_the_run_at_the_first_slow_sample():
    plant = SingleWheel()
    result = simulate(plant, None, {"brake_torque": 1500.0}, t_final=10.0,
                      x0=plant.initial_state(10.0), stop=[Standstill(below=1.0)])
    assert result.stop_reason.startswith("standstill")
    assert result["vx"][-1] < 1.0 <= result["vx"][-2]


def test_cvodes_agrees_with_rk4_on_a_smooth_run():
    plant = PlanarVehicle()
    schedule = {"steer_front": lambda t: 0.02 * np.sin(2 * np.pi * t)}
    explicit = simulate(plant, None, schedule, t_final=1.0, x0=plant.initial_state(20.0))
    stiff = simulate(plant, None, schedule, t_final=1.0, x0=plant.initial_state(20.0),
                     integrator="cvodes")
    scale = np.max(np.abs(explicit["yaw_rate"]))  # CVODES runs at reltol 1e-7
    np.testing.assert_allclose(stiff["yaw_rate"], explicit["yaw_rate"], rtol=0, atol=1e-4 * scale)


@pytest.mark.skipif(compiler() is None, reason="needs a C compiler; the fallback is tested below")
def test_compiled_plant_gives_the_virtual_machine_result(tmp_path, monkeypatch):
    monkeypatch.setenv("VDC_CACHE_DIR", str(tmp_path))
    plant = PlanarVehicle()
    schedule = {"steer_front": 0.02}
    virtual = simulate(plant, None, schedule, t_final=0.3, x0=plant.initial_state(20.0),
                       compiled=False)
    native = simulate(PlanarVehicle(), None, schedule, t_final=0.3,
                      x0=plant.initial_state(20.0), compiled=True)
    np.testing.assert_allclose(native.states, virtual.states, rtol=1e-12, atol=1e-12)
    assert list(tmp_path.glob("*.so")), "the library is cached"


def test_without_a_compiler_the_virtual_machine_is_used(monkeypatch, caplog):
    monkeypatch.setenv("CC", "")
    monkeypatch.setattr("shutil.which", lambda name: None)
    plant = SingleWheel()
    function = plant.period_function(1e-3, 5, compiled=True)
    assert "no C compiler" in caplog.text
    x_next, outputs, measured = function(plant.initial_state(10.0),
                                         np.tile(plant.input_vector()[:, None], 5))
    assert x_next.shape == (2, 5) and outputs.shape == (len(plant.output_names), 5)
    assert np.all(np.isfinite(x_next)) and np.all(np.isfinite(measured))


@dataclass(frozen=True, kw_only=True)
class Exploding(Plant):
    """ẋ = x²: reaches infinity at t = 1/x0."""

    state_names = ("blow_up",)
    input_names = ("unused",)
    output_names = ("blow_up",)
    signal_units = {"blow_up": "-", "unused": "-"}

    def equations(self, x, u):
        return {"blow_up": x.blow_up**2}, {"blow_up": x.blow_up}

    def initial_state(self, speed=0.0):
        return np.array([1.0])


def test_a_non_finite_state_names_the_state_and_the_time():
    with pytest.raises(SimulationError, match=r"'blow_up' became non-finite at t = 1\.0"):
        simulate(Exploding(), None, None, t_final=2.0, plant_dt=1e-3)


@pytest.mark.parametrize(
    "kwargs, error, message",
    [
        ({"inputs": {"steer_frnt": 0.1}}, ConfigError, "Did you mean 'steer_front'"),
        ({"controllers": [Recorder(0.01, "brake_torque", 1.0)]}, ConfigError,
         "no input of PlanarVehicle"),
        ({"controllers": [Recorder(0.01, "steer_front", 1.0), Recorder(0.02, "steer_front", 2.0)]},
         ConfigError, "driven by"),
        ({"controllers": [Recorder(0.0015, "steer_front", 1.0)]}, ConfigError,
         "whole multiple of plant_dt"),
        ({"t_final": -1.0}, ParameterError, "t_final"),
        ({"t_final": math.nan}, ParameterError, "t_final"),
        ({"x0": np.zeros(3)}, ConfigError, "x0 must have"),
        ({"x0": {"vx": math.nan}}, ParameterError, r"x0\['vx'\] must be a finite speed"),
        ({"x0": {"speed": 3.0}}, ConfigError, "x0: unknown signal 'speed'"),
        ({"integrator": "euler"}, ConfigError, "integrator"),
        ({"controllers": [object()]}, TypeError, "step"),
    ],
)
def test_bad_input_is_rejected_before_running(kwargs, error, message):
    arguments = {"t_final": 0.1, **kwargs}
    with pytest.raises(error, match=message):
        simulate(PlanarVehicle(), **arguments)


# -- the loop's boundary: what controllers return and what schedules give ------------------
class _Returns:
    """A controller that returns ``value`` as its whole command."""

    dt = 0.01
    output_names = ("yaw_moment",)

    def __init__(self, value):
        self.value = value

    def reset(self):
        pass

    def step(self, t, y, r):
        return self.value


@pytest.mark.parametrize(("command", "message"), [
    (np.array([1.0]), r"controller 'bad' returned a ndarray .* mapping of its output names"),
    (None, r"controller 'bad' returned a NoneType"),
    ({"yaw_moment": "10"}, r"controller 'bad' commanded yaw_moment = '10' .* expected a number"),
    ({"yaw_moment": None}, r"commanded yaw_moment = None"),
    ({"yaw_moment": np.array([1.0, 2.0])}, r"commanded yaw_moment = array"),
])
def test_a_controller_output_that_is_no_mapping_of_numbers_is_named(command, message):
    with pytest.raises(ConfigError, match=message):
        simulate(PlanarVehicle(), {"bad": _Returns(command)}, t_final=0.05)


def test_a_zero_dimensional_array_is_a_number():
    run = simulate(PlanarVehicle(), {"ok": _Returns({"yaw_moment": np.array(5.0)})},
                   t_final=0.05)
    assert run["yaw_moment"][-1] == 5.0


@pytest.mark.parametrize(("schedule", "error", "message"), [
    (lambda t: np.ones(3), ConfigError, r"schedule 'steer_front' must give a number per time"),
    (lambda t: "x", ConfigError, r"schedule 'steer_front' must give"),
    ("left", ConfigError, r"schedule 'steer_front' must give"),
])
def test_a_schedule_of_the_wrong_shape_or_type_is_named(schedule, error, message):
    with pytest.raises(error, match=message):
        simulate(PlanarVehicle(), None, {"steer_front": schedule}, t_final=0.05)


@pytest.mark.parametrize("mu", [-0.5, 0.0])
def test_a_friction_schedule_must_stay_positive(mu):
    with pytest.raises(SimulationError, match=rf"schedule 'mu_fl' is a parameter .* > 0; got "
                                              rf"{mu}"):
        simulate(PlanarVehicle(), None, {"mu_fl": lambda t: np.where(t < 0.02, 1.0, mu)},
                 t_final=0.05)


def test_a_partial_initial_state_rolls_the_wheels_at_the_given_speed():
    car = PlanarVehicle()
    run = simulate(car, None, t_final=0.01, x0={"vx": 20.0})
    radius = car.vehicle.wheel_radius
    assert run.states[0, list(car.state_names).index("wheel_speed_fl")] == 20.0 / radius
    assert abs(run["longitudinal_slip_fl"][0]) < 1e-12
    with pytest.raises(ParameterError, match=r"x0\['vx'\] must be a finite speed"):
        simulate(car, None, t_final=0.01, x0={"vx": "fast"})


COAST_DOWN_AGREEMENT = 1e-6
"""[m/s] RK4 at 1 ms against LSODA at tight tolerances on a 2 s coast-down (the gap is ~1e-11:
the coast-down is smooth, so only the end instant can make it larger)."""


def test_a_run_ends_where_it_was_asked_and_its_final_state_is_there():
    """The last row is t_final, and the final state equals an independent integration (LSODA)
    of the plant's own derivative to that instant."""
    from scipy.integrate import solve_ivp

    plant = LongitudinalVehicle()
    inputs = plant.input_vector()
    exact = solve_ivp(lambda t, x: np.asarray(plant.derivative(t, x, inputs)).ravel(),
                      (0.0, 2.0), plant.initial_state(30.0), method="LSODA", rtol=1e-11,
                      atol=1e-12).y[:, -1]
    for fused in (False, True):
        run = simulate(plant, None, {}, t_final=2.0, x0={"vx": 30.0}, fused=fused)
        assert run.time[-1] == 2.0 and run.stop_reason == "time"
        final = np.array([run.final_state[name] for name in plant.state_names])
        radius = plant.vehicle.wheel_radius
        scale = np.array([1.0 if name == "vx" else radius if "wheel" in name else 0.0
                          for name in plant.state_names])
        assert np.max(np.abs((final - exact) * scale)) < COAST_DOWN_AGREEMENT
        np.testing.assert_allclose(run.states[-1], final)
        np.testing.assert_allclose(run.outputs[-1], np.asarray(plant.output(
            2.0, final, run.inputs[-1])).ravel())


@pytest.mark.parametrize(("t_final", "plant_dt", "nearest"), [
    (1.0, 0.3, r"take 0.9 s or 1.2 s"), (0.0004, 1e-3, r"take 0.001 s$")])
def test_an_end_time_off_the_plant_step_is_refused_with_the_nearest_ones(t_final, plant_dt,
                                                                        nearest):
    with pytest.raises(ConfigError, match=rf"t_final = {t_final} s is not a whole multiple of "
                                          rf"plant_dt = {plant_dt} s.*{nearest}"):
        simulate(SingleWheel(), None, {}, t_final=t_final, plant_dt=plant_dt)


def test_a_run_too_long_to_log_is_refused_before_it_allocates():
    with pytest.raises(ParameterError, match=r"t_final = 1e\+09 s is 1e\+12 plant steps"):
        simulate(SingleWheel(), None, {}, t_final=1e9)
