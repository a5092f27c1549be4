"""Numbers lifted out of generated code: a car of another mass runs the library built for the
first, bit for bit what its own would compute, and two such functions never share a table."""

from __future__ import annotations

import dataclasses
import re
import threading

import casadi as ca
import numpy as np
import pytest

from vdc.compiled import (
    CONSTANTS_TABLE,
    NativeFunction,
    compile_function,
    compiler,
    lift_constants,
)
from vdc.params import VehicleParams
from vdc.plants import PlanarVehicle

needs_compiler = pytest.mark.skipif(compiler() is None, reason="needs a C compiler")

STEPS = 50


def _generated(function: ca.Function, tmp_path) -> str:
    generator = ca.CodeGenerator("lifted.c", {"with_header": False})
    generator.add(function)
    generator.generate(str(tmp_path) + "/")
    return (tmp_path / "lifted.c").read_text()


def _small_function() -> ca.Function:
    x = ca.SX.sym("x", 2)
    inner = ca.Function("inner", [x], [ca.vertcat(1500.3 * x[0] + 0.5, ca.sin(x[1]) / 3.0,
                                                  -2.0 * x[0], 3e-310 * x[1])])
    outer_x = ca.MX.sym("x", 2)
    shifted = inner(outer_x) + ca.DM([np.inf, -np.inf, 2.5, 0.0])
    return ca.Function("outer", [outer_x], [ca.fmin(shifted, ca.DM([1e9, 7.25, np.nan, 4.0]))])


def test_every_number_is_lifted_and_parsed_back_exactly(tmp_path):
    lifted = lift_constants(_generated(_small_function(), tmp_path))
    body = lifted.code.split(f"static double {CONSTANTS_TABLE}", 1)[1]
    # no decimal literal is left in the code, and no comment quotes one
    assert not re.search(r"(?<![\w.])\d+\.\d*(e[+-]?\d+)?(?![\w.])", body)
    assert "/*" not in lifted.code
    for value in (1500.3, 0.5, 3.0, 2.0, 2.5, 1e9, 7.25, 4.0, 3e-310):
        assert value in lifted.constants.tolist()
    assert np.isposinf(lifted.constants).sum() == 1 and np.isneginf(lifted.constants).sum() == 1
    assert np.isnan(lifted.constants).sum() == 1


@needs_compiler
def test_a_lifted_library_computes_what_the_virtual_machine_does(tmp_path, monkeypatch):
    monkeypatch.setenv("VDC_CACHE_DIR", str(tmp_path))
    function = _small_function()
    native = compile_function(function)
    assert isinstance(native, NativeFunction)
    for point in ([0.3, -1.2], [-2.0, 0.7], [1e-3, 4.0]):
        expected = np.array(function(point)).ravel()
        np.testing.assert_array_equal(native(np.array(point))[0].ravel(), expected)


def _plant(mass: float) -> PlanarVehicle:
    return PlanarVehicle(vehicle=dataclasses.replace(VehicleParams(), mass=mass))


def _braking_turn(plant: PlanarVehicle) -> tuple[np.ndarray, np.ndarray]:
    inputs = plant.input_vector({"steer_front": 0.04, "brake_torque_fl": 900.0,
                                 "brake_torque_rr": 400.0})
    return plant.initial_state(25.0), np.tile(inputs[:, None], (1, STEPS))


def test_two_masses_have_the_same_code_and_their_own_numbers(tmp_path):
    period = [_plant(mass).period_function(1e-3, STEPS).function for mass in (1500.0, 1563.7)]
    first, second = (lift_constants(_generated(f, tmp_path)) for f in period)
    assert first.code == second.code
    changed = np.flatnonzero(first.constants != second.constants)
    assert changed.size > 0
    # the numbers that changed scale with the mass: 1/m, m g shares of the loads, ...
    ratios = np.abs(second.constants[changed] / first.constants[changed])
    assert np.all(ratios != 1.0)


@needs_compiler
def test_one_library_serves_both_masses_each_with_its_own_table(tmp_path, monkeypatch):
    monkeypatch.setenv("VDC_CACHE_DIR", str(tmp_path))
    plants = [_plant(mass) for mass in (1500.0, 1563.7)]
    native = [plant.period_function(1e-3, STEPS, compiled=True) for plant in plants]
    virtual = [plant.period_function(1e-3, STEPS, compiled=False) for plant in plants]
    assert all(isinstance(f, NativeFunction) for f in native)
    assert len(list(tmp_path.glob("*.so"))) == 1, "the second mass compiled nothing"
    runs = [_braking_turn(plant) for plant in plants]
    for _ in range(2):  # alternating: neither call leaves its numbers to the other
        for f, reference, (x0, inputs) in zip(native, virtual, runs, strict=True):
            for got, expected in zip(f(x0, inputs), reference(x0, inputs), strict=True):
                np.testing.assert_array_equal(got, expected)
    assert not np.allclose(native[0](*runs[0])[0], native[1](*runs[1])[0])


@needs_compiler
def test_threads_calling_both_masses_at_once_get_their_own_answers(tmp_path, monkeypatch):
    monkeypatch.setenv("VDC_CACHE_DIR", str(tmp_path))
    plants = [_plant(mass) for mass in (1450.0, 1620.0)]
    native = [plant.period_function(1e-3, STEPS, compiled=True) for plant in plants]
    runs = [_braking_turn(plant) for plant in plants]
    expected = [plant.period_function(1e-3, STEPS)(*run)[0]
                for plant, run in zip(plants, runs, strict=True)]
    wrong = []

    def repeat(which: int) -> None:
        for _ in range(200):
            if not np.array_equal(native[which](*runs[which])[0], expected[which]):
                wrong.append(which)

    threads = [threading.Thread(target=repeat, args=(which,)) for which in (0, 1, 0, 1)]
    for thread in threads:
        thread.start()
    for thread in threads:
        thread.join()
    assert not wrong


def test_code_of_an_unknown_form_is_refused():
    with pytest.raises(ValueError, match="math.h"):
        lift_constants("int f(void) { return 1.5; }")
    with pytest.raises(ValueError, match="not numbers"):
        lift_constants("#include <math.h>\n"
                       "static const casadi_real casadi_c0[2] = {1., SOMETHING};\n")


@needs_compiler
def test_code_that_cannot_be_lifted_is_compiled_as_generated(tmp_path, monkeypatch):
    monkeypatch.setenv("VDC_CACHE_DIR", str(tmp_path))

    def refuse(code):
        raise ValueError("a form not known")

    monkeypatch.setattr("vdc.compiled.lift_constants", refuse)
    function = _small_function()
    native = compile_function(function)
    assert isinstance(native, NativeFunction)
    assert not hasattr(native._library, f"vdc_set_{CONSTANTS_TABLE}")  # no table to fill
    point = np.array([0.3, -1.2])
    np.testing.assert_array_equal(native(point)[0].ravel(), np.array(function(point)).ravel())
