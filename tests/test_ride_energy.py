"""Passive ride plants lose energy without road input: at any state, for any positive
parameters, dE/dt = −Σ c_i(v_i) v_i² ≤ 0 (the dampers' dissipation), E the kinetic energy plus
the springs' (progressive: ½ k d² + ¼ k p d⁴), bars', bump stops' and tyres' potentials
(hypothesis)."""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from vdc.params import FullCarParams, QuarterCarParams, SuspensionCorner, VehicleParams
from vdc.plants import FullCar, QuarterCar
from vdc.plants.ride import SuspensionNonlinearity

EXAMPLES = 25
nonlinearities = st.builds(SuspensionNonlinearity, rebound_ratio=st.floats(0.5, 3.0),
                           spring_progression=st.floats(0.0, 2_000.0),
                           bump_stop_clearance=st.floats(0.02, 0.1),
                           bump_stop_stiffness=st.floats(0.0, 500_000.0))
corners = st.builds(SuspensionCorner, unsprung_mass=st.floats(15.0, 80.0),
                    spring_stiffness=st.floats(8_000.0, 80_000.0),
                    damping=st.floats(300.0, 8_000.0),
                    tire_stiffness=st.floats(100_000.0, 400_000.0))


def _stop_potential_rate(travel, rate, nonlinearity):
    """d/dt of the bump stops' potential ½ k_b (|d| − clearance)₊²."""
    beyond = np.maximum(np.abs(travel) - nonlinearity.bump_stop_clearance, 0.0)
    return nonlinearity.bump_stop_stiffness * beyond * np.sign(travel) * rate


def _tire_potential_rate(deflection, rate, stiffness, static):
    """d/dt of the tyre's potential, whose force min(k_t e, F_static) pushes the wheel up
    until it lifts off."""
    return np.minimum(stiffness * deflection, static) * rate


def _spring_potential_rate(travel, rate, stiffness, nonlinearity):
    """d/dt of the progressive spring's potential ½ k d² + ¼ k p d⁴."""
    return stiffness * (travel + nonlinearity.spring_progression * travel**3) * rate


def _dissipation(rate, damping, nonlinearity):
    return -np.where(rate > 0, nonlinearity.rebound_ratio * damping, damping) * rate**2


@settings(max_examples=EXAMPLES, deadline=None)
@given(sprung=st.floats(150.0, 700.0), corner=corners, nonlinearity=nonlinearities,
       seed=st.integers(0, 2**31 - 1))
def test_quarter_car_dissipates_exactly_its_damper_power(sprung, corner, nonlinearity, seed):
    params = QuarterCarParams(sprung_mass=sprung, unsprung_mass=corner.unsprung_mass,
                              spring_stiffness=corner.spring_stiffness, damping=corner.damping,
                              tire_stiffness=corner.tire_stiffness)
    plant = QuarterCar(params=params, nonlinearity=nonlinearity)
    rng = np.random.default_rng(seed)
    z_s, z_u = rng.uniform(-0.15, 0.15, 2)
    v_s, v_u = rng.uniform(-1.5, 1.5, 2)
    x = plant.state_vector({"body_displacement": z_s, "wheel_displacement": z_u,
                            "body_velocity": v_s, "wheel_velocity": v_u})
    a_s, a_u = plant.derivative(0.0, x, plant.input_vector())[[2, 3]]
    travel, rate = z_s - z_u, v_s - v_u
    static = plant.static_tire_loads[0]
    power = (sprung * v_s * a_s + params.unsprung_mass * v_u * a_u
             + _spring_potential_rate(travel, rate, params.spring_stiffness, nonlinearity)
             + _stop_potential_rate(travel, rate, nonlinearity)
             + _tire_potential_rate(z_u, v_u, params.tire_stiffness, static))
    expected = _dissipation(rate, params.damping, nonlinearity)
    assert power <= 1e-9 * (1 + abs(expected))
    assert abs(power - expected) <= 1e-8 * (1 + abs(expected))


@settings(max_examples=EXAMPLES, deadline=None)
@given(front=corners, rear=corners, nonlinearity=nonlinearities,
       bars=st.tuples(st.floats(0.0, 40_000.0), st.floats(0.0, 20_000.0)),
       seed=st.integers(0, 2**31 - 1))
def test_full_car_dissipates_exactly_its_damper_power(front, rear, nonlinearity, bars, seed):
    vehicle = VehicleParams()
    params = FullCarParams(vehicle=vehicle, front=front, rear=rear,
                           anti_roll_bar_front=bars[0], anti_roll_bar_rear=bars[1])
    plant = FullCar(params=params, nonlinearity=nonlinearity)
    rng = np.random.default_rng(seed)
    p, p_dot = rng.uniform(-0.05, 0.05, 3), rng.uniform(-0.5, 0.5, 3)
    z_u, z_u_dot = rng.uniform(-0.1, 0.1, 4), rng.uniform(-1.0, 1.0, 4)
    names = ("heave", "roll_angle", "pitch_angle")
    rates = ("heave_velocity", "roll_rate", "pitch_rate")
    wheels = ("fl", "fr", "rl", "rr")
    values = {**dict(zip(names, p, strict=True)), **dict(zip(rates, p_dot, strict=True)),
              **{f"wheel_displacement_{w}": z for w, z in zip(wheels, z_u, strict=True)},
              **{f"wheel_velocity_{w}": v for w, v in zip(wheels, z_u_dot, strict=True)}}
    x = plant.state_vector(values)
    derivative = dict(zip(plant.state_names, plant.derivative(0.0, x, plant.input_vector()),
                          strict=True))
    # corner heights z_s = Gᵀ p (ISO signs: roll lifts the left, pitch dips the nose)
    tf, tr, lf, lr = vehicle.track_front, vehicle.track_rear, vehicle.lf, vehicle.lr
    geometry = np.array([[1, 1, 1, 1], [tf / 2, -tf / 2, tr / 2, -tr / 2], [-lf, -lf, lr, lr]])
    travel, rate = geometry.T @ p - z_u, geometry.T @ p_dot - z_u_dot
    inertia = np.array([vehicle.sprung_mass, vehicle.roll_inertia, vehicle.pitch_inertia])
    per_corner = [front, front, rear, rear]
    kinetic = (np.sum(inertia * p_dot * np.array([derivative[r] for r in rates]))
               + sum(c.unsprung_mass * v * derivative[f"wheel_velocity_{w}"]
                     for c, v, w in zip(per_corner, z_u_dot, wheels, strict=True)))
    springs = sum(_spring_potential_rate(d, v, c.spring_stiffness, nonlinearity)
                  for c, d, v in zip(per_corner, travel, rate, strict=True))
    for (left, right), bar, track in (((0, 1), bars[0], tf), ((2, 3), bars[1], tr)):
        twist = travel[left] - travel[right]
        springs += bar / track**2 * twist * (rate[left] - rate[right])
    stops = np.sum(_stop_potential_rate(travel, rate, nonlinearity))
    tires = sum(_tire_potential_rate(z, v, c.tire_stiffness, static) for z, v, c, static in zip(
        z_u, z_u_dot, per_corner, plant.static_tire_loads, strict=True))
    power = kinetic + springs + stops + tires
    expected = sum(_dissipation(v, c.damping, nonlinearity) for v, c in zip(
        rate, per_corner, strict=True))
    assert power <= 1e-9 * (1 + abs(expected))
    assert abs(power - expected) <= 1e-8 * (1 + abs(expected))
