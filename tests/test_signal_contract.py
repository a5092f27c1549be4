"""One signal contract from linear model to plant to result: the same names and units, the
controllers' published signals, the operating points, and the result files."""

from __future__ import annotations

import math
import re
from pathlib import Path

import numpy as np
import pytest

import linear_models as lm
from controllers import ESC, LinearFilter, StateFeedback, lqr
from vdc import simulate
from vdc.errors import ConfigError, ParameterError, SimulationError, SolverError
from vdc.maneuvers import Maneuver
from vdc.maneuvers.fmvss126 import sine_with_dwell_run
from vdc.params import FullCarParams, HalfCarParams, QuarterCarParams, VehicleParams
from vdc.plants import (
    EngineTorque,
    FullCar,
    HalfCar,
    HydraulicBrake,
    LongitudinalVehicle,
    NonlinearBicycle,
    PlanarVehicle,
    QuarterCar,
    SingleWheel,
    SuspensionActuator,
    series,
)
from vdc.plants.base import Plant
from vdc.plants.trim import cornering_trim
from vdc.signals import QUANTITIES, axis_label, display_unit, signal_unit
from vdc.simulation.results import SimResult
from vdc.tires import LinearTire

ROOT = Path(__file__).resolve().parents[1]
VEHICLE = VehicleParams()
SWD_SPEED = 80 / 3.6


def _pairs():
    """(linear model, the nonlinear plant it linearises) for every builder with a plant."""
    half = HalfCarParams(vehicle=VEHICLE, front=FullCarParams().front, rear=FullCarParams().rear)
    return [
        (lm.bicycle(VEHICLE, 20.0), NonlinearBicycle()),
        (lm.bicycle(VEHICLE, 20.0), PlanarVehicle()),
        (lm.bicycle(VEHICLE, 20.0, rear_steer=True), PlanarVehicle(rear_steer=True)),
        (lm.yaw_roll(VEHICLE, 20.0), PlanarVehicle(roll=True)),
        (lm.quarter_car(QuarterCarParams()), QuarterCar()),
        (lm.half_car_pitch(half), HalfCar(params=half)),
        (lm.full_car(FullCarParams()), FullCar()),
    ]


@pytest.mark.parametrize("model, plant", _pairs(), ids=lambda v: getattr(v, "name", "") or
                         type(v).__name__)
def test_linear_model_states_are_named_like_the_plant_signals(model, plant):
    plant_signals = {*plant.state_names, *plant.output_names}
    assert set(model.state_labels) <= plant_signals
    assert set(model.input_labels) - {"roll_moment"} <= set(plant.input_names)


ALL_PLANTS = [PlanarVehicle(roll=True, rear_steer=True), NonlinearBicycle(),
              LongitudinalVehicle(), SingleWheel(), QuarterCar(), FullCar(), HydraulicBrake(),
              EngineTorque(), SuspensionActuator(), series(HydraulicBrake(), PlanarVehicle())]


@pytest.mark.parametrize("plant", ALL_PLANTS, ids=lambda p: type(p).__name__)
def test_every_plant_signal_has_a_unit(plant):
    units = plant.units
    assert set(units) == {*plant.state_names, *plant.input_names, *plant.output_names}
    assert all(units.values())


def test_every_linear_model_signal_has_a_unit():
    for model, _ in _pairs():
        for name in (*model.state_labels, *model.input_labels, *model.output_labels):
            assert signal_unit(name), (model.name, name)


def test_unit_rules_and_display_units():
    assert signal_unit("brake_pressure_command_fl") == "Pa"
    assert signal_unit("yaw_rate_error_integral") == "rad"
    assert signal_unit("braking_slip_reference_rr") == "-"
    assert signal_unit("made_up_signal") is None and signal_unit("made_up_fl") is None
    assert display_unit("brake_pressure_fl") == ("bar", 1e-5)
    assert display_unit("vx") == ("km/h", 3.6) and display_unit("vy") == ("m/s", 1.0)
    assert display_unit("yaw_rate") == ("deg/s", pytest.approx(180 / math.pi))
    assert display_unit("wheel_speed_fl") == ("rad/s", 1.0)
    assert axis_label("yaw_rate") == "yaw rate [deg/s]"
    assert axis_label("braking_slip_fl") == "braking slip fl [-]"
    assert axis_label("made_up_signal") == "made up signal"


def test_the_conventions_table_in_the_docs_is_the_signal_table():
    text = (ROOT / "docs" / "conventions.md").read_text(encoding="utf-8")
    text = text[text.index("### The signal table"):]
    text = text[:text.index("\n## ")]
    rows = re.findall(r"^\| `(\w+)` \| (.+?) \| (.+?) \| (.+?) \|$", text, flags=re.MULTILINE)
    table = {name: (symbol, unit, meaning) for name, symbol, unit, meaning in rows}
    assert set(table) == set(QUANTITIES)
    for name, quantity in QUANTITIES.items():
        assert table[name] == (quantity.symbol, quantity.unit, quantity.meaning), name


class Capacitor(Plant):
    """A plant of one's own whose signals the table does not know."""

    state_names = ("charge",)
    input_names = ("current",)
    output_names = ("charge",)


class DeclaredCapacitor(Capacitor):
    signal_units = {"charge": "C", "current": "A"}


def test_a_plant_of_ones_own_must_declare_the_units_the_table_lacks():
    with pytest.raises(ConfigError, match=r"\['charge', 'current'\] have no unit"):
        _ = Capacitor().units
    assert DeclaredCapacitor().units == {"charge": "C", "current": "A"}


# ----------------------------------------------------------------- controllers, by name
def test_a_python_control_lqr_on_the_bicycle_closes_around_the_planar_vehicle():
    """No renaming: the bicycle's states vy and yaw_rate are the plant's outputs."""
    car = PlanarVehicle()
    design = lqr(lm.bicycle(car.bicycle_parameters(), SWD_SPEED), {"yaw_rate": 1.0},
                 {"yaw_moment": 1e-8})
    metrics, run = sine_with_dwell_run(car, car.vehicle, 270.0, {"lqr": StateFeedback(design)})
    assert metrics.stable and metrics.responsive()  # FMVSS 126 at the largest amplitude
    assert metrics.ratio_at_1_00 <= 0.35 and metrics.lateral_displacement >= 1.83


def test_a_reference_filter_feeds_the_state_feedback_by_name():
    car = PlanarVehicle()
    bicycle = car.bicycle_parameters()
    reference = lm.reference_yaw_rate(bicycle, SWD_SPEED)
    model = lm.augment_with_reference(lm.bicycle(bicycle, SWD_SPEED), reference)
    design = lqr(model, {"yaw_rate_error_integral": 30.0, "vy": 1.0}, {"yaw_moment": 1e-8})
    metrics, run = sine_with_dwell_run(car, car.vehicle, 270.0, {
        "reference": LinearFilter(reference), "lqr": StateFeedback(design)})
    assert metrics.stable and metrics.responsive()
    assert run.published_names == ("yaw_rate_reference",)
    assert run.units["yaw_rate_reference"] == "rad/s"
    # the filter is G / (τ s + 1) from δ, held over each 10 ms sample: with a = e^(−dt/τ),
    # r[k+1] = a r[k] + G (1 − a) δ[k], δ[k] the steer at the sample (held over its plant steps)
    steps = round(0.01 / 1e-3)
    published, steer = run["yaw_rate_reference"][::steps], run["steer_front"][::steps]
    a = math.exp(-0.01 / reference.time_constant)
    expected = np.zeros_like(published)
    for k in range(len(published) - 1):
        expected[k + 1] = a * expected[k] + reference.gain * (1 - a) * steer[k]
    np.testing.assert_allclose(published, expected, rtol=1e-9, atol=1e-12)
    assert np.max(np.abs(published)) > 0.3  # it did follow the 270° steer


def test_esc_publishes_its_reference_and_activation():
    car = PlanarVehicle()
    plant = series(HydraulicBrake(), car)
    metrics, run = sine_with_dwell_run(plant, car.vehicle, 270.0,
                                       {"esc": ESC(car.bicycle_parameters())})
    assert {"yaw_rate_reference", "esc_active", "side_slip_limit",
            "yaw_moment_command"} <= set(run.published_names)
    before = run.time < run.info["beginning_of_steer"]
    assert np.all(run["esc_active"][before] == 0.0) and run["esc_active"].max() == 1.0
    assert np.all(run["yaw_moment_command"][run["esc_active"] == 0.0] == 0.0)
    assert "esc_active" in run.to_pandas().columns
    assert metrics.stable


class Publisher:
    """A controller that publishes one signal (what the wiring checks are tested with)."""

    dt = 0.01
    output_names = ("yaw_moment",)

    def __init__(self, name="yaw_rate_reference", value=0.0, units=None, extra=None):
        self.published_names = (name,)
        self.signal_units = units or {}
        self.value, self.extra = value, extra

    def reset(self):
        pass

    def step(self, t, y, r):
        return {"yaw_moment": 0.0, self.published_names[0]: self.value, **(self.extra or {})}


@pytest.mark.parametrize("controller, error, match", [
    (Publisher("vx"), ConfigError, r"publishes 'vx', which is already a signal of Nonlinear"),
    (Publisher("steer_front"), ConfigError, "already a signal"),
    (Publisher("made_up"), ConfigError, r"publishes 'made_up' without a unit"),
    (Publisher(value=math.nan), SimulationError, r"published yaw_rate_reference = nan"),
    (Publisher(extra={"yaw_rate_referenc": 1.0}), ConfigError,
     r"or published_names \('yaw_rate_reference',\)\. Did you mean 'yaw_rate_reference'"),
])
def test_published_signals_are_checked(controller, error, match):
    test = Maneuver("coast", {"steer_front": 0.01}, 0.05, 20.0)
    with pytest.raises(error, match=match):
        simulate(NonlinearBicycle(), {"c": controller}, test)


def test_a_published_signal_with_its_own_unit_is_logged_and_held():
    test = Maneuver("coast", {}, 0.05, 20.0)
    run = simulate(NonlinearBicycle(), {"c": Publisher("flux", 2.5, {"flux": "Wb"})}, test,
                   plant_dt=1e-3)
    assert run.units["flux"] == "Wb" and np.all(run["flux"] == 2.5)


# ----------------------------------------------------------------- operating points
def test_linearize_at_a_speed_rolls_the_wheels_and_matches_the_bicycle():
    car = PlanarVehicle()
    model = car.linearize(speed=25.0)
    bicycle = lm.bicycle(car.bicycle_parameters(), 25.0)
    vy = model.state_labels.index("vy")
    assert model.A[vy, vy] == pytest.approx(bicycle.A[0, 0], rel=0.01)
    by_name = car.linearize({"vx": 25.0})  # the wheels roll at vx / R, not locked
    assert by_name.A[vy, vy] == pytest.approx(model.A[vy, vy], rel=1e-12)
    with pytest.raises(ParameterError, match="speed must be a finite speed"):
        car.linearize(speed=math.inf)


def test_to_iosys_and_linearize_refuse_zero_friction_by_name():
    car = PlanarVehicle()
    system = car.to_iosys()
    x = car.initial_state(20.0)
    with pytest.raises(SimulationError, match=r"'mu_fl = 0'.*parameter such as mu must be > 0"):
        system.dynamics(0.0, x, np.zeros(len(car.input_names)))
    with pytest.raises(SimulationError, match=r"outputs .* are not finite"):
        system.output(0.0, x, np.zeros(len(car.input_names)))
    assert np.isfinite(system.dynamics(0.0, x, car.input_vector())).all()
    with pytest.raises(SimulationError, match="linearisation is not finite"):
        car.linearize(speed=20.0, u0=np.zeros(len(car.input_names)))


def test_cornering_trim_is_a_steady_turn_with_the_linear_understeer():
    """Linear tyres, small a_y: δ = L/R + (m_f/C_f − m_r/C_r) v²/R (Gillespie eq. 6-11)."""
    tire = LinearTire(cornering_stiffness=60_000.0)
    plant = NonlinearBicycle(tire=tire, cornering_stiffness="tires")
    speed, radius = 10.0, 200.0
    point = cornering_trim(plant, speed, radius)
    x, u = plant.state_vector(point.state), plant.input_vector(point.input)
    assert np.max(np.abs(plant.derivative(0.0, x, u)[3:])) < 1e-8  # v̇x, v̇y, ṙ
    assert point.state["yaw_rate"] == speed / radius
    assert plant.outputs_by_name(x, u)["lateral_acceleration"] == pytest.approx(
        speed**2 / radius, rel=1e-6)
    v = plant.vehicle
    wheelbase = v.lf + v.lr
    front_mass, rear_mass = v.mass * v.lr / wheelbase, v.mass * v.lf / wheelbase
    gradient = front_mass / (2 * 60_000.0) - rear_mass / (2 * 60_000.0)
    expected = wheelbase / radius + gradient * speed**2 / radius
    assert point.input["steer_front"] == pytest.approx(expected, rel=2e-3)


def test_cornering_trim_of_the_planar_vehicle_and_its_errors():
    car = PlanarVehicle(roll=True)
    point = cornering_trim(car, 20.0, 100.0)
    x, u = car.state_vector(point.state), car.input_vector(point.input)
    assert np.max(np.abs(car.derivative(0.0, x, u)[3:])) < 1e-6
    assert point.state["roll_angle"] > 0  # a left turn rolls the car to the right
    assert point.input["drive_torque_rl"] == point.input["drive_torque_rr"] > 0
    model = point.linearize(car)
    assert np.all(np.linalg.eigvals(model.A[3:, 3:]).real < 0)  # a stable turn
    with pytest.raises(SolverError, match="beyond the friction limit"):
        cornering_trim(car, 30.0, 50.0)  # 18 m/s²
    with pytest.raises(ParameterError, match="radius"):
        cornering_trim(car, 20.0, 0.0)
    with pytest.raises(ConfigError, match="no vehicle to trim"):
        cornering_trim(QuarterCar(), 20.0, 100.0)


# ----------------------------------------------------------------- results
def _short_run() -> SimResult:
    car = PlanarVehicle()
    plant = series(HydraulicBrake(), car)
    test = Maneuver("swd", {"steer_front": lambda t: 0.05 * np.sin(4 * t)}, 0.3, 20.0,
                    info={"amplitude_deg": 90.0, "cones": np.zeros((2, 2))})
    return simulate(plant, {"esc": ESC(car.bicycle_parameters())}, test)


def test_every_result_signal_has_a_unit_in_the_result_and_the_data_frame():
    run = _short_run()
    assert set(run.units) == set(run.signal_names)
    assert run.units["brake_pressure_fl"] == "Pa" and run.units["esc_active"] == "-"
    frame = run.to_pandas()
    assert frame.attrs["units"]["yaw_rate"] == "rad/s" and frame.attrs["units"]["time"] == "s"
    assert set(frame.columns) == set(run.signal_names)


@pytest.mark.parametrize("suffix", [".npz", ".parquet"])
def test_a_result_saved_and_loaded_is_the_same(tmp_path, suffix):
    if suffix == ".parquet":
        pytest.importorskip("pyarrow")
    run = _short_run()
    loaded = SimResult.load(run.save(tmp_path / f"run{suffix}"))
    for name in run.signal_names:
        np.testing.assert_array_equal(loaded[name], run[name])
    assert loaded.units == run.units and loaded.published_names == run.published_names
    assert loaded.state_names == run.state_names and loaded.stop_reason == run.stop_reason
    assert loaded.info["cones"] == [[0.0, 0.0], [0.0, 0.0]]
    np.testing.assert_array_equal(loaded.time, run.time)


def test_result_files_refuse_what_they_cannot_read(tmp_path):
    run = _short_run()
    with pytest.raises(ConfigError, match=r"a result file is .npz, .parquet, .csv, .mat; got"):
        run.save(tmp_path / "run.txt")
    with pytest.raises(ConfigError, match="no result file"):
        SimResult.load(tmp_path / "missing.npz")
    pd = pytest.importorskip("pandas")
    pytest.importorskip("pyarrow")
    pd.DataFrame({"a": [1.0]}).to_parquet(tmp_path / "other.parquet")
    with pytest.raises(ConfigError, match="no vdc result"):
        SimResult.load(tmp_path / "other.parquet")
    with pytest.raises(ConfigError, match=r"signal 'vx' has shape \(2,\); time has \(3,\)"):
        SimResult.from_signals([0.0, 1.0, 2.0], {"vx": [1.0, 2.0]})
    with pytest.raises(ConfigError, match="'made_up' has no unit"):
        SimResult.from_signals([0.0, 1.0], {"made_up": [1.0, 2.0]})
