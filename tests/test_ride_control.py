"""Ride control on the quarter car: the road-velocity model, the H2 design and its prediction,
skyhook / groundhook damping, all judged on the nonlinear plant over an ISO 8608 road."""

from __future__ import annotations

import math

import control
import numpy as np
import pytest
import scipy.linalg
from quoted_numbers import check_quoted

import linear_models as lm
from controllers.optimal.lqr import lqr
from controllers.ride.h2_suspension import h2_suspension
from controllers.ride.hook_damping import HookDamping, groundhook, skyhook
from linear_models.road_noise import (
    iso8608_velocity_intensity,
    quarter_car_road_velocity,
    road_velocity_form,
    stationary_rms,
    wk_weighting,
)
from vdc import simulate
from vdc.errors import ChoiceError, ConfigError, ParameterError
from vdc.maneuvers.roads import iso8608_profile, wheel_road_inputs
from vdc.metrics.ride import iso2631_wk_response, rms, weighted_rms_acceleration
from vdc.params import FullCarParams, HalfCarParams, QuarterCarParams
from vdc.plants import FullCar, QuarterCar

PARAMS = QuarterCarParams()
SPEED = 20.0  # [m/s]
DURATION = 60.0  # [s]: 1200 m of road, the body mode resolved to 0.017 Hz
SETTLED = 5.0  # [s]: the start-up transient left out of the RMS values
STATIC_LOAD = (PARAMS.sprung_mass + PARAMS.unsprung_mass) * 9.81  # [N]


def _response(model, output: str, input_name: str, frequency: float) -> complex:
    """Frequency response of one channel at ``frequency`` [Hz], from the matrices."""
    out, inp = list(model.output_labels).index(output), list(model.input_labels).index(input_name)
    a, b, c, d = (np.asarray(m, float) for m in (model.A, model.B, model.C, model.D))
    s = 2j * math.pi * frequency
    return complex(c[out] @ np.linalg.solve(s * np.eye(a.shape[0]) - a, b[:, inp]) + d[out, inp])


# ---------------------------------------------------------------------- the linear pieces
RIDE_MODELS = {
    "quarter": lambda: lm.quarter_car(PARAMS),
    "half_pitch": lambda: lm.half_car_pitch(HalfCarParams()),
    "half_roll": lambda: lm.half_car_roll(FullCarParams()),
    "full": lambda: lm.full_car(FullCarParams()),
}


@pytest.mark.parametrize("name", sorted(RIDE_MODELS))
def test_road_velocity_form_is_the_model_driven_by_the_road_derivative(name):
    displacement = RIDE_MODELS[name]()
    velocity = road_velocity_form(displacement)
    for output in velocity.output_labels:
        for road in (n for n in displacement.input_labels if n.startswith("road_displacement")):
            speed_input = road.replace("road_displacement", "road_velocity")
            for frequency in (0.3, 1.1, 4.0, 11.0, 40.0):
                s = 2j * math.pi * frequency
                assert _response(velocity, output, speed_input, frequency) * s == pytest.approx(
                    _response(displacement, output, road, frequency), rel=1e-7, abs=1e-9), output
        for other in (n for n in displacement.input_labels if not n.startswith("road_")):
            assert _response(velocity, output, other, 2.0) == pytest.approx(
                _response(displacement, output, other, 2.0), rel=1e-7, abs=1e-12), output
    assert not any(n in velocity.output_labels for n in ("heave", "body_displacement"))


def test_quarter_car_road_velocity_matrices_by_hand():
    m_s, m_u = PARAMS.sprung_mass, PARAMS.unsprung_mass
    k_s, c_s, k_t = PARAMS.spring_stiffness, PARAMS.damping, PARAMS.tire_stiffness
    # x = (d, e, ż_s, ż_u): ḋ = ż_s − ż_u, ė = ż_u − ż_r, m_s z̈_s = −k_s d − c_s (ż_s − ż_u) + u
    a = [[0, 0, 1, -1], [0, 0, 0, 1], [-k_s / m_s, 0, -c_s / m_s, c_s / m_s],
         [k_s / m_u, -k_t / m_u, c_s / m_u, -c_s / m_u]]
    b = [[0, 0], [-1, 0], [0, 1 / m_s], [0, -1 / m_u]]
    model = quarter_car_road_velocity(PARAMS)
    assert np.asarray(model.A) == pytest.approx(np.array(a), abs=1e-9)
    assert np.asarray(model.B) == pytest.approx(np.array(b), abs=1e-12)
    assert tuple(model.state_labels) == ("suspension_travel", "tire_deflection",
                                         "body_velocity", "wheel_velocity")


def test_road_velocity_intensity_is_the_iso_closed_form():
    # class C: G_d(n0) = 256e-6 m³ (16·4² × 10⁻⁶), n0 = 0.1 cycle/m; W = 2 π² G_d n0² v
    assert iso8608_velocity_intensity("C", 20.0) == pytest.approx(
        2 * math.pi**2 * 256e-6 * 0.1**2 * 20.0, rel=1e-12)
    assert iso8608_velocity_intensity("D", 20.0) == pytest.approx(
        4 * iso8608_velocity_intensity("C", 20.0), rel=1e-12)


def test_stationary_rms_of_a_first_order_lag_is_the_closed_form():
    a, intensity = 3.0, 0.7  # x' = −a x + w: σ² = W / (2a)
    model = control.ss([[-a]], [[1.0]], [[1.0], [2.0]], [[0.0], [0.0]], inputs=["w"],
                       outputs=["x", "two_x"])
    result = stationary_rms(model, {"w": intensity})
    assert result["x"] == pytest.approx(math.sqrt(intensity / (2 * a)), rel=1e-12)
    assert result["two_x"] == pytest.approx(2 * result["x"], rel=1e-12)


def test_wk_weighting_has_the_iso_2631_magnitude():
    model = wk_weighting(quarter_car_road_velocity(PARAMS))
    for frequency in (0.2, 0.5, 1.0, 2.0, 5.0, 8.0, 16.0, 40.0, 80.0):
        weighted = _response(model, "body_acceleration_wk", "actuator_force", frequency)
        raw = _response(model, "body_acceleration", "actuator_force", frequency)
        assert abs(weighted / raw) == pytest.approx(iso2631_wk_response(frequency), rel=1e-9)


def test_lqr_output_weights_are_the_cross_term_riccati_solution():
    model = quarter_car_road_velocity(PARAMS)
    weights = {"body_acceleration": 1.0, "suspension_travel": 1e3, "tire_deflection": 2e4}
    design = lqr(model, output_weights=weights, input_weights={"actuator_force": 1e-7})
    # by hand: z = C_z x + D_z u over the three outputs, W = diag(weights)
    m_s, k_s, c_s = PARAMS.sprung_mass, PARAMS.spring_stiffness, PARAMS.damping
    c_z = np.array([[-k_s / m_s, 0, -c_s / m_s, c_s / m_s], [1, 0, 0, 0], [0, 1, 0, 0]])
    d_z = np.array([[1 / m_s], [0], [0]])
    w = np.diag([1.0, 1e3, 2e4])
    q, n, r = c_z.T @ w @ c_z, c_z.T @ w @ d_z, d_z.T @ w @ d_z + 1e-7
    a, b = np.asarray(model.A), np.asarray(model.B)[:, [1]]
    s = scipy.linalg.solve_continuous_are(a, b, q, r, s=n)
    assert design.gain == pytest.approx(np.linalg.solve(r, b.T @ s + n.T), rel=1e-9)
    assert design.riccati_residual() < 1e-12
    assert np.all(design.closed_loop_poles.real < 0)


def test_h2_cost_by_lyapunov_is_the_riccati_cost():
    """E[zᵀWz + r u²] under white road velocity of intensity V is V B_wᵀ S B_w (LQ = H2)."""
    h2 = h2_suspension(PARAMS, force_weight=1e-7)
    intensity = iso8608_velocity_intensity("C", SPEED)
    predicted = h2.predicted_rms("C", SPEED)
    weights = {"body_acceleration": 1.0, "suspension_travel": 1 / 0.03**2,
               "tire_deflection": 1 / 0.008**2}
    cost = sum(w * predicted[name]**2 for name, w in weights.items())
    cost += 1e-7 * predicted["actuator_force"]**2
    b_w = np.asarray(h2.model.B)[:, 0]
    assert cost == pytest.approx(intensity * b_w @ h2.design.riccati @ b_w, rel=1e-9)


def test_wk_design_is_optimal_for_the_wk_cost_and_holds_on_the_plant():
    raw, weighted = h2_suspension(PARAMS), h2_suspension(PARAMS, comfort="wk")

    def wk_cost(design) -> float:  # E[q_a a_wk² + q_d d² + q_e e² + r u²], by Lyapunov
        rms_values = design.predicted_rms("C", SPEED)
        return (rms_values["body_acceleration_wk"] ** 2
                + rms_values["suspension_travel"] ** 2 / 0.03**2
                + rms_values["tire_deflection"] ** 2 / 0.008**2
                + 1e-8 * rms_values["actuator_force"] ** 2)

    assert wk_cost(weighted) < wk_cost(raw)
    road = iso8608_profile("C", length=SPEED * 40.0 + 100.0, seed=3)
    inputs = wheel_road_inputs(road, SPEED, 0.0, corners=("",))
    run = simulate(QuarterCar(params=PARAMS), weighted.controllers(dt=0.0005), inputs, 40.0,
                   plant_dt=0.0005)
    assert weighted_rms_acceleration(run.time, run["body_acceleration"]) == pytest.approx(
        weighted.predicted_rms("C", SPEED)["body_acceleration_wk"], rel=0.05)
    assert set(run.published_names) >= {"wk_filter_1", "wk_filter_8"}


def test_every_ride_lqr_design_is_stable():
    for params in (PARAMS, QuarterCarParams(sprung_mass=500.0, damping=600.0),
                   QuarterCarParams(unsprung_mass=70.0, tire_stiffness=300_000.0)):
        for weights in (None, {"body_acceleration": 1.0, "suspension_travel": 1.0,
                               "tire_deflection": 1e6},
                        {"body_acceleration": 10.0, "suspension_travel": 1e2}):
            design = h2_suspension(params, weights=weights).design
            assert np.all(design.closed_loop_poles.real < 0)
    for params in (HalfCarParams(), FullCarParams()):
        assert np.all(h2_suspension(params).design.closed_loop_poles.real < 0)


def test_full_car_design_leaves_only_the_road_warp_at_zero():
    h2 = h2_suspension(FullCarParams())
    assert np.all(h2.design.closed_loop_poles.real < 0)
    assert len(h2.design.closed_loop_poles) == 14
    assert h2.design.riccati_residual() < 1e-10
    loop = h2.closed_loop()
    poles = np.linalg.eigvals(np.asarray(loop.A))
    assert np.sum(np.abs(poles) < 1e-8) == 1 and np.all(poles[np.abs(poles) >= 1e-8].real < 0)
    # the mode at zero is the warp w ᵀ(d + e), w = (+, −, −, +) over fl, fr, rl, rr
    names = list(loop.state_labels)
    warp = np.zeros(len(names))
    for corner, sign in zip(("fl", "fr", "rl", "rr"), (1, -1, -1, 1), strict=True):
        warp[names.index(f"suspension_travel_{corner}")] = sign
        warp[names.index(f"tire_deflection_{corner}")] = sign
    assert np.abs(warp @ np.asarray(loop.A)).max() < 1e-9 * np.abs(loop.A).max()


# ---------------------------------------------------------------------- on the nonlinear plant
@pytest.fixture(scope="module")
def road_runs():
    """Passive and controlled quarter cars over one class C road at 20 m/s (seed 3)."""
    road = iso8608_profile("C", length=SPEED * DURATION + 100.0, seed=3)
    inputs = wheel_road_inputs(road, SPEED, 0.0, corners=("",))
    plant = QuarterCar(params=PARAMS)
    h2 = h2_suspension(PARAMS)
    controllers = {
        "passive": None,
        "h2": {"h2": h2.controller(max_force=3000.0)},
        "skyhook": {"sky": skyhook(passive_damping=PARAMS.damping)},
        "skyhook_semi_active": {"sky": skyhook(mode="continuous", damper_range=(300.0, 4000.0),
                                               passive_damping=PARAMS.damping,
                                               damper_bandwidth=30.0)},
        "groundhook": {"ground": groundhook(passive_damping=PARAMS.damping)},
        "skyhook_on_off": {"sky": skyhook(mode="on_off", damper_range=(300.0, 4000.0),
                                          passive_damping=PARAMS.damping,
                                          damper_bandwidth=30.0)},
    }
    runs = {name: simulate(plant, c, inputs, DURATION) for name, c in controllers.items()}
    runs["h2_wk"] = simulate(plant, h2_suspension(PARAMS, comfort="wk").controllers(
        dt=0.0005, max_force=3000.0), inputs, DURATION, plant_dt=0.0005)
    return runs, h2


def _ride(run) -> dict[str, float]:
    settled = run.time >= SETTLED
    return {"wk": weighted_rms_acceleration(run.time, run["body_acceleration"]),
            "body_acceleration": rms(run["body_acceleration"][settled]),
            "suspension_travel": rms(run["suspension_travel"][settled]),
            "dynamic_tire_force": rms(run["dynamic_tire_force"][settled]),
            "actuator_force": rms(run["actuator_force"][settled])}


def test_h2_active_suspension_meets_the_comfort_requirement(road_runs):
    """ISO 8608 C at 20 m/s: W_k RMS −30 % or better, 3σ travel inside the 80 mm stroke,
    RMS dynamic tyre load at most a third of the static load."""
    runs, _ = road_runs
    passive, active = _ride(runs["passive"]), _ride(runs["h2"])
    assert active["wk"] <= 0.70 * passive["wk"]
    assert 3 * active["suspension_travel"] <= QuarterCar().nonlinearity.bump_stop_clearance
    assert active["dynamic_tire_force"] / STATIC_LOAD <= 1 / 3


def test_h2_prediction_matches_the_nonlinear_plant(road_runs):
    runs, h2 = road_runs
    run = runs["h2"]
    clearance = QuarterCar().nonlinearity.bump_stop_clearance
    assert np.abs(run["suspension_travel"]).max() < clearance  # no bump stop
    assert np.abs(run["actuator_force"]).max() < 3000.0  # no saturation
    assert run["dynamic_tire_force"].min() > -STATIC_LOAD  # no lift-off
    predicted, measured = h2.predicted_rms("C", SPEED), _ride(run)
    predicted["wk"] = predicted["body_acceleration_wk"]
    for name, value in measured.items():
        assert value == pytest.approx(predicted[name], rel=0.05), name


QUOTED_RIDE_TABLE = {
    "passive": ("ride_table.passive_wk", "ride_table.passive_travel_mm",
                "ride_table.passive_tire_load"),
    "h2": ("ride_table.h2_wk", "ride_table.h2_travel_mm", "ride_table.h2_tire_load"),
    "skyhook": ("ride_table.skyhook_active_wk", "ride_table.skyhook_active_travel_mm",
                "ride_table.skyhook_active_tire_load"),
    "skyhook_semi_active": ("ride_table.skyhook_semi_active_wk",
                            "ride_table.skyhook_semi_active_travel_mm",
                            "ride_table.skyhook_semi_active_tire_load"),
    "groundhook": ("ride_table.groundhook_wk", "ride_table.groundhook_travel_mm",
                   "ride_table.groundhook_tire_load"),
    "skyhook_on_off": ("ride_table.skyhook_on_off_wk", "ride_table.skyhook_on_off_travel_mm",
                       "ride_table.skyhook_on_off_tire_load"),
    "h2_wk": ("ride_table.h2_wk_comfort_wk", "ride_table.h2_wk_comfort_travel_mm",
              "ride_table.h2_wk_comfort_tire_load"),
}
"""Run → the keys under which docs/active_suspension.md quotes its W_k RMS [m/s²], RMS travel
[mm] and RMS dynamic tyre force over the static load."""


def _hook_law_prediction(sky: float, ground: float, relative: float) -> float:
    """Stationary W_k RMS [m/s²] on the class C road of the linear quarter car with the active
    hook law F = −c_sky ż_s + c_gnd ż_u − c_rel v in place of its damper: u = k y closed around
    ``quarter_car_road_velocity`` by hand (its passive damper c_s cancelled by + c_s v)."""
    model = quarter_car_road_velocity(PARAMS)
    outputs, inputs = list(model.output_labels), list(model.input_labels)
    a, b, c, d = (np.asarray(matrix) for matrix in (model.A, model.B, model.C, model.D))
    k = np.zeros(len(outputs))
    k[outputs.index("body_velocity")] = -sky
    k[outputs.index("wheel_velocity")] = ground
    k[outputs.index("suspension_velocity")] = PARAMS.damping - relative
    force, road = inputs.index("actuator_force"), [inputs.index("road_velocity")]
    gain = np.atleast_2d(k / (1.0 - k @ d[:, force]))  # u = k (C x + D_r w) / (1 − k D_u)
    closed = control.ss(a + np.outer(b[:, force], gain @ c), b[:, road] + np.outer(
        b[:, force], gain @ d[:, road]), c + np.outer(d[:, force], gain @ c),
        d[:, road] + np.outer(d[:, force], gain @ d[:, road]),
        inputs=["road_velocity"], outputs=outputs, states=list(model.state_labels))
    intensity = {"road_velocity": iso8608_velocity_intensity("C", SPEED)}
    return stationary_rms(wk_weighting(closed), intensity)["body_acceleration_wk"]


def test_the_quarter_car_table_of_the_docs_quotes_these_runs(road_runs):
    runs, h2 = road_runs
    for name, (wk, travel, tire_load) in QUOTED_RIDE_TABLE.items():
        ride = _ride(runs[name])
        check_quoted(wk, ride["wk"])
        check_quoted(travel, 1000.0 * ride["suspension_travel"])
        check_quoted(tire_load, ride["dynamic_tire_force"] / STATIC_LOAD)
    check_quoted("ride_table.h2_predicted_wk", h2.predicted_rms("C", SPEED)["body_acceleration_wk"])
    check_quoted("ride_table.h2_wk_comfort_predicted_wk", h2_suspension(
        PARAMS, comfort="wk").predicted_rms("C", SPEED)["body_acceleration_wk"])
    check_quoted("ride_table.passive_predicted_wk", _hook_law_prediction(0.0, 0.0, PARAMS.damping))
    check_quoted("ride_table.skyhook_active_predicted_wk", _hook_law_prediction(2500.0, 0.0, 300.0))
    check_quoted("ride_table.groundhook_predicted_wk", _hook_law_prediction(0.0, 500.0, 2000.0))
    poles = np.linalg.eigvals(np.asarray(h2.closed_loop().A))
    fast, slow = max(poles, key=lambda p: abs(p.imag)), min(poles, key=lambda p: abs(p.imag))
    check_quoted("ride_table.h2_fast_pole_real", fast.real)
    check_quoted("ride_table.h2_fast_pole_imag", abs(fast.imag))
    check_quoted("ride_table.h2_slow_pole_real", slow.real)
    check_quoted("ride_table.h2_slow_pole_imag", abs(slow.imag))


def test_skyhook_improves_comfort_and_groundhook_road_holding(road_runs):
    runs, _ = road_runs
    passive = _ride(runs["passive"])
    assert _ride(runs["skyhook"])["wk"] <= 0.85 * passive["wk"]
    assert _ride(runs["skyhook_semi_active"])["wk"] <= 0.85 * passive["wk"]
    assert _ride(runs["groundhook"])["dynamic_tire_force"] < passive["dynamic_tire_force"]


def test_semi_active_damper_only_dissipates_within_its_range(road_runs):
    runs, _ = road_runs
    run = runs["skyhook_semi_active"]
    coefficient, rate = run["damper_coefficient"], run["suspension_velocity"]
    assert coefficient.min() >= 300.0 - 1e-9 and coefficient.max() <= 4000.0 + 1e-9
    # the damper's force is the plant's passive one plus the command: −c_s v + u
    damper_force = -PARAMS.damping * rate + run["actuator_force"]
    assert np.all(damper_force * rate <= 1e-9)


QUOTED_FULL_CAR = {
    "heave_acceleration": ("full_car.passive_heave", "full_car.h2_heave"),
    "roll_acceleration": ("full_car.passive_roll", "full_car.h2_roll"),
    "pitch_acceleration": ("full_car.passive_pitch", "full_car.h2_pitch"),
}
"""Signal → the keys under which docs/active_suspension.md quotes its RMS, passive and H2."""


def test_full_car_lqr_lowers_heave_roll_and_pitch_on_independent_tracks():
    params, duration = FullCarParams(), 30.0
    left = iso8608_profile("C", length=SPEED * duration + 100.0, seed=11)
    right = iso8608_profile("C", length=SPEED * duration + 100.0, seed=12)
    inputs = wheel_road_inputs(left, SPEED, params.vehicle.wheelbase, right=right)
    plant = FullCar(params=params)
    passive = simulate(plant, None, inputs, duration)
    active = simulate(plant, {"lqr": h2_suspension(params).controller(max_force=3000.0)},
                      inputs, duration)
    settled = passive.time >= 3.0
    for signal in ("heave_acceleration", "roll_acceleration", "pitch_acceleration"):
        assert rms(active[signal][settled]) < 0.8 * rms(passive[signal][settled]), signal
        passive_key, active_key = QUOTED_FULL_CAR[signal]
        check_quoted(passive_key, rms(passive[signal][settled]))
        check_quoted(active_key, rms(active[signal][settled]))


# ---------------------------------------------------------------------- the hook laws
def _hook_sample(controller, body, wheel):
    return controller.step(0.0, {"body_velocity": body, "wheel_velocity": wheel,
                                 "suspension_velocity": body - wheel}, {})


def test_hook_laws_by_hand():
    sky = skyhook(2000.0, relative_damping=400.0, passive_damping=1500.0)
    # u = −c_sky ż_s − c_rel v + c_s v
    assert _hook_sample(sky, 0.3, -0.1)["actuator_force"] == pytest.approx(
        -2000 * 0.3 - 400 * 0.4 + 1500 * 0.4)
    ground = groundhook(800.0, relative_damping=1000.0, passive_damping=1500.0)
    assert _hook_sample(ground, 0.3, -0.1)["actuator_force"] == pytest.approx(
        800 * -0.1 - 1000 * 0.4 + 1500 * 0.4)
    on_off = skyhook(2000.0, mode="on_off", damper_range=(300.0, 3000.0),
                     passive_damping=1500.0)
    # ż_s v > 0: the hook force dissipates, the damper goes hard; else soft
    assert on_off.step(0.0, {"body_velocity": 0.2, "wheel_velocity": 0.0,
                             "suspension_velocity": 0.2}, {})["damper_coefficient"] == 3000.0
    assert on_off.step(0.0, {"body_velocity": 0.2, "wheel_velocity": 0.5,
                             "suspension_velocity": -0.3}, {})["damper_coefficient"] == 300.0


def test_damper_valve_lags_by_its_bandwidth():
    dt, bandwidth = 0.002, 15.0
    damper = skyhook(2000.0, mode="on_off", damper_range=(300.0, 3000.0),
                     passive_damping=300.0, damper_bandwidth=bandwidth, dt=dt)
    for k in range(1, 20):
        value = damper.step(0.0, {"body_velocity": 0.2, "wheel_velocity": 0.0,
                                  "suspension_velocity": 0.2}, {})["damper_coefficient"]
        expected = 3000.0 - 2700.0 * math.exp(-2 * math.pi * bandwidth * dt * k)
        assert value == pytest.approx(expected, rel=1e-12)


@pytest.mark.parametrize("mode", ["active", "continuous", "on_off"])
def test_hook_damping_fused_and_numeric_agree(mode):
    road = iso8608_profile("D", length=200.0, seed=5)
    inputs = wheel_road_inputs(road, SPEED, 0.0, corners=("",))
    plant = QuarterCar(params=PARAMS)
    make = lambda: {"hook": HookDamping(sky_damping=2000.0, ground_damping=300.0, mode=mode,  # noqa: E731
                                        passive_damping=PARAMS.damping, damper_bandwidth=25.0,
                                        dt=0.002)}
    fused = simulate(plant, make(), inputs, 3.0, fused=True)
    numeric = simulate(plant, make(), inputs, 3.0, fused=False)
    for name in ("body_acceleration", "actuator_force", "damper_coefficient"):
        assert np.max(np.abs(fused[name] - numeric[name])) <= 1e-9 * (
            1 + np.max(np.abs(numeric[name])))


# ---------------------------------------------------------------------- bad input
def test_bad_ride_inputs_are_named():
    with pytest.raises(ParameterError, match="damper_range must satisfy 0 <= c_min <= c_max"):
        skyhook(mode="continuous", damper_range=(-100.0, 3000.0))
    with pytest.raises(ParameterError, match="damper_range must satisfy"):
        skyhook(mode="continuous", damper_range=(3000.0, 300.0))
    with pytest.raises(ParameterError, match="damper_range must be two numbers"):
        skyhook(damper_range=5.0)
    with pytest.raises(ChoiceError, match="Did you mean 'on_off'"):
        skyhook(mode="onoff")
    with pytest.raises(ChoiceError, match="road_class must be one of"):
        iso8608_velocity_intensity("Z", 20.0)
    with pytest.raises(ConfigError, match="Did you mean 'suspension_travel'"):
        h2_suspension(weights={"body_acceleration": 1.0, "suspension_trave": 1e3})
    with pytest.raises(ParameterError, match="positive definite"):
        h2_suspension(weights={"suspension_travel": 1e3}, force_weight=0.0)  # nothing on u
    with pytest.raises(ParameterError, match="mostly 'suspension_travel'.*cancel"):
        h2_suspension(weights={"body_acceleration": 1.0, "tire_deflection": 1e6},
                      force_weight=0.0)  # the travel drifts
    with pytest.raises(ParameterError, match="finite and >= 0"):
        h2_suspension(weights={"body_acceleration": -1.0})
    with pytest.raises(ConfigError, match="Did you mean 'road_velocity'"):
        stationary_rms(quarter_car_road_velocity(PARAMS), {"road_velocit": 1.0})
    with pytest.raises(ParameterError, match="not asymptotically stable"):
        stationary_rms(control.ss([[0.0]], [[1.0]], [[1.0]], [[0.0]]), {"u[0]": 1.0})
    with pytest.raises(ConfigError, match="Did you mean 'body_acceleration'"):
        wk_weighting(quarter_car_road_velocity(PARAMS), "body_acceleratio")
    with pytest.raises(ConfigError, match="needs a ride model with road_displacement"):
        road_velocity_form(lm.bicycle(__import__("vdc.params").params.VehicleParams(), 20.0))
    with pytest.raises(ConfigError, match="predicted_rms is for the quarter car"):
        h2_suspension(FullCarParams()).predicted_rms("C", SPEED)
    with pytest.raises(TypeError, match="params must be a QuarterCarParams"):
        h2_suspension("quarter")
    with pytest.raises(ConfigError, match="comfort='wk' weights the quarter car"):
        h2_suspension(FullCarParams(), comfort="wk")
    with pytest.raises(ConfigError, match="use controllers()"):
        h2_suspension(comfort="wk").controller()
    with pytest.raises(ChoiceError, match="Did you mean 'wk'"):
        h2_suspension(comfort="wkk")
