"""The Magic Formula of .tir files against an independent implementation (MFeval 4.3.1 outputs
for the Pacejka-book tyre), numpy against CasADi, vdc's axes, mirroring, friction, limits, the
radii, bad input, and a CasADi NMPC with a .tir tyre."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import casadi as ca
import numpy as np
import pandas as pd
import pytest

import linear_models as lm
from controllers.predictive.nmpc import NonlinearMPC
from vdc import simulate
from vdc.errors import ParameterError
from vdc.maneuvers import Maneuver
from vdc.params import preset
from vdc.plants import NonlinearBicycle, PlanarVehicle
from vdc.tires import MagicFormula, MagicFormulaTire, builtin_tir_files, load_tir
from vdc.tires.base import mounted
from vdc.tires.mf_coefficients import MFCoefficients

DATA = Path(__file__).parent / "data"
REFERENCE = DATA / "magic_formula"
PACEJKA = builtin_tir_files()["PacejkaBook_Defaults"]
RELATIVE, ABSOLUTE = 1e-6, 1e-3
"""Acceptance: agreement with the reference within 1e-6 relative or 1e-3 N (N m) absolute."""
BACKEND_TOLERANCE = 1e-12
"""numpy and CasADi evaluate the same expression: only rounding differs (relative to 1 + |y|)."""
CHANNELS = ("Fx", "Fy", "Mz", "Mx", "My")


@pytest.fixture(scope="module")
def pacejka():
    return load_tir(PACEJKA)


@pytest.mark.parametrize("table", ["grid", "puresweeps"])
def test_forces_and_moments_match_mfeval_on_the_whole_reference(pacejka, table):
    reference = pd.read_csv(REFERENCE / f"mfeval_ref_MFeval_PacejkaBook_Defaults_{table}.csv",
                            comment="#")
    result = pacejka.evaluate(reference["in_kappa"].to_numpy(), reference["in_alpha"].to_numpy(),
                              reference["in_Fz"].to_numpy(), reference["in_gamma"].to_numpy(),
                              reference["in_Vx"].to_numpy())
    for name, column in (*((n, n) for n in (*CHANNELS, "t", "Mzr", "mux", "muy", "Kxk", "Kya",
                                             "Re", "omega", "Cx", "Cy", "sigmax", "sigmay")),
                         ("contact_length", "2a"), ("contact_width", "2b")):
        expected = reference[column].to_numpy()
        error = np.abs(np.broadcast_to(result[name], expected.shape) - expected)
        bad = (error > ABSOLUTE) & (error > RELATIVE * np.abs(expected))
        assert not bad.any(), f"{name}: {bad.sum()} points off, worst {error.max():.3e}"


def test_the_reference_covers_camber_combined_slip_and_every_load():
    grid = pd.read_csv(REFERENCE / "mfeval_ref_MFeval_PacejkaBook_Defaults_grid.csv",
                       comment="#")
    assert set(grid["in_gamma"]) == {0.0, 0.03, -0.03}
    assert set(grid["in_Fz"]) == {2000.0, 4000.0, 6000.0, 8000.0}
    combined = (grid["in_kappa"] != 0) & (grid["in_alpha"] != 0)
    assert combined.sum() > 1000
    assert np.abs(grid["Fx"]).max() > 7000 and np.abs(grid["Mz"]).max() > 200


def _random_inputs(count: int, seed: int = 3):
    rng = np.random.default_rng(seed)
    return (rng.uniform(-1.2, 1.2, count), rng.uniform(-0.6, 0.6, count),
            rng.uniform(-500.0, 12000.0, count), rng.uniform(-0.1, 0.1, count),
            rng.uniform(-2.0, 40.0, count), rng.uniform(1.5e5, 3.5e5, count))


@pytest.mark.parametrize("name", ["MagicFormula52_Parameters", "MagicFormula61_Parameters",
                                  "MagicFormula62_Parameters"])
def test_numpy_and_casadi_agree_on_every_output(name):
    tire = load_tir(name)
    inputs = _random_inputs(300)
    if tire.coefficients.nominal_pressure is None:
        inputs = inputs[:5] + (None,)
    numeric = tire.evaluate(*inputs)
    symbols = [ca.SX.sym(s) for s in ("kappa", "alpha", "Fz", "gamma", "vx", "p")]
    used = symbols[:5] + ([symbols[5]] if inputs[5] is not None else [])
    expression = tire.evaluate(*used, *([None] if inputs[5] is None else []))
    names = sorted(expression)
    function = ca.Function("tir", used, [expression[n] for n in names]).map(300)
    symbolic = function(*[np.reshape(x, (1, -1)) for x in inputs if x is not None])
    for output, value in zip(names, symbolic, strict=True):
        reference = np.broadcast_to(numeric[output], (300,))
        error = np.abs(np.asarray(value).ravel() - reference) / (1.0 + np.abs(reference))
        assert error.max() < BACKEND_TOLERANCE, f"{name} {output}: {error.max():.2e}"


def test_forces_are_in_vdc_axes_the_slip_angle_sign_flipped(pacejka):
    kappa, alpha = np.meshgrid(np.linspace(-0.5, 0.5, 7), np.radians(np.linspace(-12, 12, 9)))
    iso = pacejka.evaluate(kappa, -alpha, 5000.0, 0.02)
    # on the file's own surface (μ = reference_friction) forces is the file's formula
    vdc_axes = pacejka.forces(kappa, alpha, 5000.0, pacejka.reference_friction, 0.02)
    np.testing.assert_allclose(vdc_axes.Fx, iso["Fx"], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(vdc_axes.Fy, iso["Fy"], rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(vdc_axes.Mz, iso["Mz"], rtol=1e-12, atol=1e-9)
    # vdc's convention: positive α, positive F_y and an aligning (negative) M_z
    small = pacejka.forces(0.0, 0.02, 4000.0)
    assert small.Fy > 0 and small.Mz < 0


def test_the_other_side_of_the_car_mirrors_the_lateral_channel():
    fitted = load_tir("MagicFormula61_Parameters")  # fitted as a right tyre
    assert fitted.coefficients.tyre_side == "right" and not fitted.mirrored
    left = load_tir("MagicFormula61_Parameters", side="left")
    assert left.mirrored
    kappa, alpha = np.meshgrid(np.linspace(-0.3, 0.3, 5), np.radians(np.linspace(-10, 10, 7)))
    mirrored = left.evaluate(kappa, alpha, 6000.0, 0.03)
    original = fitted.evaluate(kappa, -alpha, 6000.0, -0.03)
    for name, sign in (("Fx", 1), ("My", 1), ("Fy", -1), ("Mz", -1), ("Mx", -1)):
        np.testing.assert_allclose(mirrored[name], sign * original[name], rtol=1e-12,
                                   atol=1e-9, err_msg=name)
    # the file has ply-steer: the mirror differs from the tyre itself at zero slip
    assert fitted.evaluate(0.0, 0.0, 6000.0)["Fy"] == pytest.approx(
        -left.evaluate(0.0, 0.0, 6000.0)["Fy"], rel=1e-12)
    assert abs(fitted.evaluate(0.0, 0.0, 6000.0)["Fy"]) > 10.0
    forces_left = left.forces(-0.1, 0.05, 6000.0)
    forces_right = fitted.forces(-0.1, -0.05, 6000.0)
    assert forces_left.Fy == pytest.approx(-forces_right.Fy, rel=1e-12)


def test_road_friction_scales_the_peak_and_keeps_the_slip_stiffness(pacejka):
    kappa = np.linspace(-1.0, 1.0, 4001)
    dry = pacejka.forces(kappa, 0.0 * kappa, 4000.0, mu=1.0).Fx
    wet = pacejka.forces(kappa, 0.0 * kappa, 4000.0, mu=0.5).Fx
    # D_x = μ_x F_z: the peak halves (the Pacejka tyre has no shifts)
    assert np.max(wet) == pytest.approx(0.5 * np.max(dry), rel=1e-5)
    slope_dry = pacejka.forces(1e-7, 0.0, 4000.0, mu=1.0).Fx / 1e-7
    slope_wet = pacejka.forces(1e-7, 0.0, 4000.0, mu=0.5).Fx / 1e-7
    assert slope_wet == pytest.approx(slope_dry, rel=1e-5)


def test_slip_stiffness_is_the_written_out_formula_for_the_pacejka_tyre(pacejka):
    load, nominal = 4000.0, 4000.0
    # K_xκ = F_z PKX1 (PKX2 = PKX3 = 0); K_yα = PKY1 F_z0 sin(PKY4 atan(F_z/(PKY2 F_z0)))
    expected_kappa = 16.0 * load
    expected_alpha = 15.0 * nominal * math.sin(2.0 * math.atan(load / (2.0 * nominal)))
    stiffness_kappa, stiffness_alpha = pacejka.slip_stiffness(load)
    assert stiffness_kappa == pytest.approx(expected_kappa, rel=1e-6)
    assert stiffness_alpha == pytest.approx(expected_alpha, rel=1e-6)


def test_slip_stiffness_of_a_tyre_with_shifts_is_the_slope_at_zero_slip():
    tire = load_tir("MagicFormula61_Parameters")
    step = 1e-6
    for load in (2000.0, 6752.0):
        slope_kappa = (tire.forces(step, 0.0, load).Fx - tire.forces(-step, 0.0, load).Fx) / (
            2 * step)
        slope_alpha = (tire.forces(0.0, step, load).Fy - tire.forces(0.0, -step, load).Fy) / (
            2 * step)
        stiffness_kappa, stiffness_alpha = tire.slip_stiffness(load)
        assert stiffness_kappa == pytest.approx(slope_kappa, rel=1e-6)
        assert stiffness_alpha == pytest.approx(slope_alpha, rel=1e-6)


def test_a_lifted_tyre_gives_no_force_or_moment(pacejka):
    for load in (0.0, -500.0):
        forces = pacejka.forces(-0.2, 0.1, load)
        assert (forces.Fx, forces.Fy, forces.Mz) == (0.0, 0.0, 0.0)
        result = pacejka.evaluate(-0.2, 0.1, load)
        assert all(result[name] == 0.0 for name in CHANNELS)


def test_the_file_ranges_clip_the_inputs_unless_switched_off(pacejka):
    # KPUMAX = 1.5 and ALPMAX = 1.5 rad in the file
    assert pacejka.evaluate(3.0, 0.0, 4000.0)["Fx"] == pacejka.evaluate(1.5, 0.0, 4000.0)["Fx"]
    assert pacejka.evaluate(0.0, 1.55, 4000.0)["Fy"] == pacejka.evaluate(0.0, 1.5, 4000.0)["Fy"]
    free = dataclasses.replace(pacejka, apply_limits=False)
    assert free.evaluate(3.0, 0.0, 4000.0)["Fx"] != pacejka.evaluate(1.5, 0.0, 4000.0)["Fx"]
    # FZMAX = 10000 N
    assert pacejka.evaluate(-0.1, 0.0, 12000.0)["Fx"] == pacejka.evaluate(-0.1, 0.0, 10000.0)["Fx"]


def test_below_vxlow_the_forces_fade_to_zero_at_standstill(pacejka):
    at_rest = pacejka.evaluate(-0.2, 0.1, 4000.0, 0.0, 0.0)
    assert abs(at_rest["Fx"]) < 1e-9 and abs(at_rest["Fy"]) < 1e-9 and at_rest["My"] == 0.0
    # above VXLOW (1 m/s) the steady-state forces do not depend on speed
    slow = pacejka.evaluate(-0.2, 0.1, 4000.0, 0.0, 2.0)
    nominal = pacejka.evaluate(-0.2, 0.1, 4000.0, 0.0, 16.7)
    assert slow["Fx"] == pytest.approx(nominal["Fx"], rel=1e-12)
    assert slow["Fy"] == pytest.approx(nominal["Fy"], rel=1e-12)


def test_pressure_moves_the_slip_stiffness_by_the_written_out_law():
    tire = load_tir("MagicFormula61_Parameters")
    c = tire.coefficients
    nominal = c["NOMPRES"]
    higher = 1.2 * nominal
    ratio = tire.evaluate(0.0, 0.0, 5000.0, pressure=higher)["Kxk"] / tire.evaluate(
        0.0, 0.0, 5000.0)["Kxk"]
    dpi = (higher - nominal) / nominal
    assert ratio == pytest.approx(1 + c["PPX1"] * dpi + c["PPX2"] * dpi ** 2, rel=1e-12)
    assert abs(ratio - 1.0) > 1e-3  # the file has a pressure effect to see


def test_loaded_radius_of_a_linear_vertical_model_is_r0_minus_fz_over_cz(pacejka):
    # Q_FZ2 = 0 and Q_FCX = Q_FCY = Q_V2 = 0: F_z = C_z ρ (MFeval 4.3 reports ρ = 0 here)
    result = pacejka.evaluate(0.0, 0.0, 4000.0)
    assert result["rho"] == pytest.approx(4000.0 / 200000.0, rel=1e-12)
    assert result["Rl"] == pytest.approx(0.3135 - 0.02, rel=1e-12)


def test_mf62_loaded_radius_by_bisection_equals_the_mf61_closed_form_without_camber():
    tire = load_tir("MagicFormula62_Parameters")
    values = dict(tire.coefficients, Q_FCY2=0.0)
    as_62 = dataclasses.replace(tire, coefficients=MFCoefficients(
        values, fittyp=62, source=tire.coefficients.source, tyre_side="right"))
    as_61 = dataclasses.replace(tire, coefficients=MFCoefficients(
        values, fittyp=61, source=tire.coefficients.source, tyre_side="right"))
    loads = np.array([1000.0, 4000.0, 8000.0])
    bisection = as_62.evaluate(-0.05, 0.03, loads)["Rl"]
    closed_form = as_61.evaluate(-0.05, 0.03, loads)["Rl"]
    np.testing.assert_allclose(bisection, closed_form, rtol=0, atol=1e-12)
    assert np.all(np.diff(bisection) < 0)


@pytest.mark.parametrize(("call", "message"), [
    (lambda t: t.evaluate(np.nan, 0.0, 4000.0), "kappa must be finite"),
    (lambda t: t.evaluate(0.0, 0.0, 4000.0, pressure=-1.0), "pressure must be finite and > 0"),
    (lambda t: t.forces(0.0, 0.0, 4000.0, mu=0.0), "mu must be a finite number > 0"),
    (lambda t: dataclasses.replace(t, side="middle"), "side must be 'left', 'right' or None"),
    (lambda t: dataclasses.replace(t, reference_friction=0.0), "reference_friction"),
    (lambda t: MagicFormulaTire({"FNOMIN": 4000.0}), "coefficients must be MFCoefficients"),
    (lambda t: load_tir("MagicFormula52_Parameters").evaluate(0.0, 0.0, 4000.0,
                                                              pressure=2e5), "has no NOMPRES"),
], ids=["NaN slip", "negative pressure", "zero friction", "side", "reference friction",
        "raw dict", "pressure without NOMPRES"])
def test_bad_input_is_refused_with_its_name(pacejka, call, message):
    with pytest.raises(ParameterError, match=message):
        call(pacejka)


def test_a_casadi_nmpc_with_tir_tyres_solves():
    tire = load_tir("MagicFormula61_Parameters")
    plant = NonlinearBicycle(tire=tire, tire_rear=tire, cornering_stiffness="tires")
    mpc = NonlinearMPC(plant, 0.05, 15, ("steer_front",),
                       {"y_position": 1.0, "yaw_angle": 10.0, "vy": 0.1, "yaw_rate": 1.0},
                       {"steer_front": 1.0},
                       input_bounds={"steer_front": (-0.06, 0.06)}, solver="ipopt")
    start = dict(zip(plant.state_names, plant.initial_state(25.0), strict=True))
    solution = mpc.solve(start, {"y_position": 3.5})
    assert solution.status == "Solve_Succeeded"
    assert mpc.dynamics_residual(solution) < 1e-6
    assert np.max(np.abs(solution.inputs)) > 0.01  # it steers towards the new lane


def test_overturning_and_rolling_resistance_moments_follow_the_published_equations():
    """M_x (Besselink's eq. 49) and M_y (eq. A48) of the MF 6.1 file written out by hand: the
    Pacejka-book reference has M_x = 0 and no pressure terms, this file has both."""
    tire = load_tir("MagicFormula61_Parameters")
    q = tire.coefficients
    load, camber, pressure, speed = 5000.0, 0.03, 1.2 * q["NOMPRES"], 25.0
    out = tire.evaluate(-0.05, 0.06, load, camber, speed, pressure)
    Fx, Fy, R0, Fz0 = out["Fx"], out["Fy"], q["UNLOADED_RADIUS"], q["FNOMIN"]
    dpi = 0.2
    expected_mx = R0 * load * (
        q["QSX1"] - q["QSX2"] * camber * (1 + q["PPMX1"] * dpi) + q["QSX3"] * Fy / Fz0
        + q["QSX4"] * math.cos(q["QSX5"] * math.atan((q["QSX6"] * load / Fz0) ** 2))
        * math.sin(q["QSX7"] * camber + q["QSX8"] * math.atan(q["QSX9"] * Fy / Fz0))
        + q["QSX10"] * math.atan(q["QSX11"] * load / Fz0) * camber)
    expected_my = -R0 * Fz0 * (
        q["QSY1"] + q["QSY2"] * Fx / Fz0 + q["QSY3"] * speed / q["LONGVL"]
        + q["QSY4"] * (speed / q["LONGVL"]) ** 4) * (load / Fz0) ** q["QSY7"] * 1.2 ** q["QSY8"]
    assert out["Mx"] == pytest.approx(expected_mx, rel=1e-12)
    assert out["My"] == pytest.approx(expected_my, rel=1e-12)
    assert abs(out["Mx"]) > 1.0 and out["My"] < -1.0  # both moments are there to compare


def test_the_plants_mount_a_handed_tyre_as_mirror_images_left_and_right():
    """A file fitted on one side has ply-steer: F_y ≠ 0 at zero slip. Mounted left and right,
    the car's tyres are mirror images, so a car running straight stays straight."""
    tire = load_tir("MagicFormula61_Parameters")
    left, right = mounted(tire, "left"), mounted(tire, "right")
    assert left.mirrored and not right.mirrored  # the file is a right tyre
    assert left.forces(0.0, 0.0, 4000.0).Fy == pytest.approx(
        -right.forces(0.0, 0.0, 4000.0).Fy, rel=1e-12)
    assert abs(right.forces(0.0, 0.0, 4000.0).Fy) > 10.0
    straight = Maneuver("straight", {}, 2.0, 25.0)
    for plant in (PlanarVehicle(tire=tire, cornering_stiffness="tires"),
                  NonlinearBicycle(tire=tire, cornering_stiffness="tires")):
        run = simulate(plant, None, straight)
        assert abs(run["y_position"][-1]) < 1e-9 and abs(run["yaw_rate"][-1]) < 1e-12
    # one side only (the tyre forced onto the right at all four wheels) would drift
    one_sided = PlanarVehicle(tire=_RightEverywhere(tire), cornering_stiffness="tires")
    assert abs(simulate(one_sided, None, straight)["y_position"][-1]) > 0.01
    # a model without a handed fit is the same tyre on both sides
    symmetric = MagicFormula()
    assert mounted(symmetric, "left") is symmetric is mounted(symmetric, "right")
    with pytest.raises(ParameterError, match="side must be 'left' or 'right'"):
        mounted(tire, "centre")


@dataclasses.dataclass(frozen=True)
class _RightEverywhere:
    """A tyre that ignores the side it is mounted on (for the test above)."""

    tire: MagicFormulaTire

    def forces(self, *arguments, **options):
        return self.tire.on_side("right").forces(*arguments, **options)

    def slip_stiffness(self, Fz):
        return self.tire.slip_stiffness(Fz)


def test_road_friction_scales_the_combined_envelope_as_a_whole(pacejka):
    """Similarity on the combined formula: the resultant over all (κ, α), relative to μ F_z, is
    the same on every road (with λ_μ alone it grew from 1.03 to 1.25 at μ = 0.2, 4 kN), and
    it stays within 11 % of the pure-slip peak, as the file's combined formula gives it."""
    kappa, alpha = np.meshgrid(np.linspace(-1, 1, 201), np.linspace(-0.6, 0.6, 121))
    envelopes = []
    for mu in (1.0, 0.5, 0.2):
        combined = pacejka.forces(kappa, alpha, 4000.0, mu)
        resultant = np.max(np.hypot(combined.Fx, combined.Fy)) / (mu * 4000.0)
        pure = np.max(np.abs(pacejka.forces(np.linspace(-1, 1, 2001), 0.0, 4000.0, mu).Fx))
        envelopes.append(resultant)
        assert resultant <= 1.11 * pure / (mu * 4000.0)
    assert max(envelopes) - min(envelopes) < 0.01


@pytest.mark.parametrize("speed", [10.0, 25.0])
def test_planar_vehicle_on_tir_tyres_linearises_to_the_bicycle_of_their_stiffness(speed):
    """Axes, mounting and slip stiffness together: the narrow-track planar car on the MF 6.1
    file, linearised exactly, is the bicycle model with C_f, C_r from slip_stiffness. What is
    left is the file's free-rolling F_x shift (about 33 N per tyre, 0.04 % of C_α), which the
    steer turns sideways: 1e-4 on A, 1e-3 on B."""
    car = dataclasses.replace(preset("midsize_sedan"), rolling_resistance=0.0,
                              drag_coefficient=0.0, track_front=1e-3, track_rear=1e-3)
    plant = PlanarVehicle(vehicle=car, tire=load_tir("MagicFormula61_Parameters"),
                          cornering_stiffness="tires")
    linear = plant.linearize(plant.initial_state(speed), {})
    bicycle = lm.bicycle(plant.bicycle_parameters(), speed)
    rows = [linear.state_labels.index(s) for s in ("vy", "yaw_rate")]
    columns = [linear.input_labels.index(u) for u in ("steer_front", "yaw_moment")]
    np.testing.assert_allclose(linear.A[np.ix_(rows, rows)], bicycle.A, rtol=1e-4)
    np.testing.assert_allclose(linear.B[np.ix_(rows, columns)], bicycle.B, rtol=1e-3,
                               atol=1e-12)


def test_mf52_relaxation_lengths_follow_the_tno_manual():
    tire = load_tir("MagicFormula52_Parameters")
    q = tire.coefficients
    load, camber = 6000.0, 0.02
    out = tire.evaluate(0.0, 0.0, load, camber)
    dfz = (load - q["FNOMIN"]) / q["FNOMIN"]
    R0 = q["UNLOADED_RADIUS"]
    sigma_kappa = (q["PTX1"] + q["PTX2"] * dfz) * math.exp(-q["PTX3"] * dfz) * R0 * load / q[
        "FNOMIN"]
    sigma_alpha = (q["PTY1"] * math.sin(2 * math.atan(load / (q["PTY2"] * q["FNOMIN"])))
                   * (1 - q["PKY3"] * camber) * R0)
    assert out["sigmax"] == pytest.approx(sigma_kappa, rel=1e-12)
    assert out["sigmay"] == pytest.approx(sigma_alpha, rel=1e-12)
    assert 0.05 < out["sigmax"] < 0.5 and 0.05 < out["sigmay"] < 1.0  # tyre-sized lengths


def test_the_mf52_aligning_moment_takes_the_kappa_induced_side_force_out_whole():
    """MF 5.2: M_z = −t F'_y + M_zr + s F_x with F'_y = F_y − S_Vyκ (Pacejka 2006, 4.E74), the
    S_Vyκ of F_y itself. So with the F_y term of s removed (SSZ2 = 0), M_z does not depend on
    S_Vyκ's coefficients at all, camber and κ ≠ 0 included. (S_Vyκ taken at γ = 0 left a
    camber residue: 0.0054 N m at 12 kN, γ = 0.03, κ = 0.1, α = 0.05.)"""
    from vdc.tires.mf_coefficients import MFCoefficients
    from vdc.tires.mf_steady_state import steady_state

    base = load_tir("MagicFormula52_Parameters").coefficients
    assert base.is_mf52

    def with_values(**values) -> MFCoefficients:
        return MFCoefficients({**base, "SSZ2": 0.0, **values}, fittyp=base.fittyp,
                              source=base.source, tyre_side=base.tyre_side)

    kappa, alpha = np.meshgrid([-0.1, 0.05, 0.1], [-0.05, 0.02, 0.05])
    reference = steady_state(with_values(), kappa, alpha, 12000.0, 0.03)["Mz"]
    for changed in ({"RVY1": 0.3}, {"RVY3": -2.0}, {"RVY5": 3.0, "RVY6": 20.0}):
        varied = steady_state(with_values(**changed), kappa, alpha, 12000.0, 0.03)
        np.testing.assert_allclose(varied["Mz"], reference, rtol=0, atol=1e-9, err_msg=changed)
        assert np.max(np.abs(varied["Fy"] - steady_state(with_values(), kappa, alpha, 12000.0,
                                                         0.03)["Fy"])) > 1.0  # it does move F_y


def test_road_friction_on_a_tir_tyre_is_its_peak_coefficient_unless_its_surface_is_given():
    """Not told the surface, a .tir tyre takes it as grippy as itself: on road μ its peaks are
    at most μ F_z, as every other model's (the shipped MF 6.1 file peaked at 1.15 F_z on
    μ = 0.9 before, the lecture's Magic Formula at 0.84). Told, μ = reference_friction
    reproduces the file."""
    tire = load_tir("MagicFormula61_Parameters")
    assert tire.reference_friction == pytest.approx(tire.peak_friction)
    assert tire.peak_friction > 1.2  # the file's fit: μ_x above 1
    kappa = np.linspace(-1.0, 1.0, 4001)
    for load in (3000.0, 4400.0, 6752.0):
        peak = np.max(np.abs(tire.forces(kappa, 0.0, load, 0.9).Fx)) / load
        assert 0.8 < peak <= 0.9 * (1 + 1e-9)
    told = load_tir("MagicFormula61_Parameters", reference_friction=1.0)
    iso = told.evaluate(kappa, 0.0 * kappa, 4400.0)
    np.testing.assert_allclose(told.forces(kappa, 0.0, 4400.0, 1.0).Fx, iso["Fx"], rtol=1e-12,
                               atol=1e-9)


def test_the_slip_stiffness_on_a_symbolic_load_is_the_numeric_one_as_an_expression():
    tire = load_tir("MagicFormula61_Parameters")
    load = ca.SX.sym("Fz")
    longitudinal, lateral = tire.slip_stiffness(load)
    at = ca.Function("slopes", [load], [longitudinal, lateral])
    for value in (2500.0, 4000.0, 6500.0):
        expected = tire.slip_stiffness(value)
        assert [float(v) for v in at(value)] == pytest.approx(expected, rel=1e-14)
