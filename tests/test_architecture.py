"""The architecture holds: layer rules and no import circle (read from the source), signal roles
declared where a model is built and used by the designs, every plant declaring its roles."""

from __future__ import annotations

import ast
from pathlib import Path

import numpy as np
import pytest

import linear_models as lm
from controllers import LinearMPC, lqr
from vdc.conventions import CONTROL_INPUT, SIGNAL_ROLES
from vdc.params import VehicleParams

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("vdc", "controllers", "linear_models")
APPLICATION = ("vdc.scenarios", "vdc.cli", "vdc.__main__")
"""The application layer of vdc: the one part that may import controllers."""
LINEAR_MODELS_MAY_USE = ("vdc.params", "vdc.conventions", "vdc.errors", "vdc.cornering",
                         "vdc.validation", "vdc.backend", "vdc.roads", "vdc.metrics.ride",
                         "linear_models")
"""What the hand-written linear models build on (vdc.conventions brings vdc.backend; the road
classes of ISO 8608 and the W_k filter of ISO 2631 are the standards a ride design uses)."""


def _module_name(path: Path) -> str:
    parts = path.relative_to(ROOT).with_suffix("").parts
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def _is_type_checking(node: ast.If) -> bool:
    return isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING"


def _imports(path: Path) -> set[str]:
    """Every module of ours that ``path`` imports, at the top or inside a function (the
    imports under ``if TYPE_CHECKING:`` run never and are left out)."""
    found: set[str] = set()

    def visit(node: ast.AST) -> None:
        if isinstance(node, ast.If) and _is_type_checking(node):
            return
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            found.add(node.module)
            found.update(f"{node.module}.{alias.name}" for alias in node.names)
        for child in ast.iter_child_nodes(node):
            visit(child)

    visit(ast.parse(path.read_text(encoding="utf-8")))
    return {name for name in found if name.split(".")[0] in PACKAGES}


@pytest.fixture(scope="module")
def graph() -> dict[str, set[str]]:
    modules = {_module_name(p): p for package in PACKAGES for p in (ROOT / package).rglob("*.py")}
    return {name: {m for m in _imports(path) if m in modules and m != name}
            for name, path in modules.items()}


def _in(module: str, prefixes) -> bool:
    return any(module == p or module.startswith(p + ".") for p in prefixes)


def test_the_physics_core_imports_neither_controllers_nor_linear_models(graph):
    offenders = {m: sorted(d for d in deps if _in(d, ("controllers", "linear_models")))
                 for m, deps in graph.items()
                 if _in(m, ("vdc",)) and not _in(m, APPLICATION)}
    assert not {m: d for m, d in offenders.items() if d}


def test_linear_models_use_only_the_parameters_and_conventions(graph):
    offenders = {m: sorted(d for d in deps if not _in(d, LINEAR_MODELS_MAY_USE))
                 for m, deps in graph.items() if _in(m, ("linear_models",))}
    assert not {m: d for m, d in offenders.items() if d}


def test_controllers_never_import_the_application_layer(graph):
    offenders = {m: sorted(d for d in deps if _in(d, APPLICATION))
                 for m, deps in graph.items() if _in(m, ("controllers",))}
    assert not {m: d for m, d in offenders.items() if d}


def test_there_is_no_import_circle(graph):
    """A package's ``__init__`` may name its own modules (the lazy map); circles through
    submodules are what counts."""
    edges = {m: {d for d in deps if not m.startswith(d + ".") and not d.startswith(m + ".")}
             for m, deps in graph.items()}
    state: dict[str, int] = {}
    circles = []

    def walk(node: str, path: list[str]) -> None:
        state[node] = 1
        for nxt in sorted(edges.get(node, ())):
            if state.get(nxt) == 1:
                circles.append(path[path.index(nxt):] + [nxt] if nxt in path else [node, nxt])
            elif nxt not in state:
                walk(nxt, [*path, nxt])
        state[node] = 2

    for module in sorted(edges):
        if module not in state:
            walk(module, [module])
    assert not circles


def test_a_rear_steer_input_is_a_control_input_of_lqr_and_mpc_by_declaration_alone():
    vehicle = VehicleParams()
    model = lm.bicycle(vehicle, 20.0, rear_steer=True)
    assert lm.input_roles(model)["steer_rear"] == CONTROL_INPUT
    # the declared column is the rear axle force C_r δ_r: (C_r / m, −l_r C_r / I_z)
    column = np.asarray(model.B)[:, list(model.input_labels).index("steer_rear")]
    expected = (vehicle.cornering_stiffness_rear / vehicle.mass,
                -vehicle.lr * vehicle.cornering_stiffness_rear / vehicle.yaw_inertia)
    np.testing.assert_allclose(column, expected, rtol=1e-15)
    tracking = lm.augment_with_reference(model, lm.reference_yaw_rate(vehicle, 20.0))
    weights = {"yaw_rate_error_integral": 10.0, "vy": 1.0}
    design = lqr(tracking, weights, {"yaw_moment": 1e-8, "steer_rear": 10.0})
    assert design.input_names == ("yaw_moment", "steer_rear")
    mpc = LinearMPC(lm.discretize(tracking, 0.01), 10, weights,
                    {"yaw_moment": 1e-8, "steer_rear": 10.0})
    assert mpc.output_names == ("yaw_moment", "steer_rear")
    assert mpc.disturbance_names == ("steer_front",)
    assert lqr(lm.augment_with_reference(lm.bicycle(vehicle, 20.0),
                                         lm.reference_yaw_rate(vehicle, 20.0)),
               weights, {"yaw_moment": 1e-8}).input_names == ("yaw_moment",)


def test_a_model_that_declares_no_control_input_needs_the_inputs_named():
    from vdc.errors import ConfigError

    reference = lm.reference_yaw_rate(VehicleParams(), 20.0).model
    with pytest.raises(ConfigError, match="declares no control input"):
        lqr(reference, [[1.0]], [[1.0]])


def test_a_plants_linearisation_carries_its_declared_roles():
    from vdc.plants import HydraulicBrake, PlanarVehicle, series

    plant = series(HydraulicBrake(), PlanarVehicle())
    roles = plant.input_roles
    assert set(roles.values()) <= set(SIGNAL_ROLES)
    assert roles["steer_front"] == "disturbance" and roles["mu_fl"] == "parameter"
    assert roles["brake_pressure_command_fl"] == CONTROL_INPUT
    model = plant.linearize({"vx": 20.0, "wheel_speed_fl": 20.0 / 0.31}, None)
    assert lm.control_inputs(model) == plant.inputs_with_role(CONTROL_INPUT)


def _every_plant():
    from vdc.params import HalfCarParams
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

    return [SingleWheel(), LongitudinalVehicle(), PlanarVehicle(roll=True, rear_steer=True),
            NonlinearBicycle(), QuarterCar(), HalfCar(params=HalfCarParams()), FullCar(),
            HydraulicBrake(), EngineTorque(), SuspensionActuator(),
            series(HydraulicBrake(), PlanarVehicle())]


@pytest.mark.parametrize("plant", _every_plant(), ids=lambda p: type(p).__name__)
def test_every_plant_declares_one_known_role_for_every_input(plant):
    assert tuple(plant.input_roles) == tuple(plant.input_names)
    assert set(plant.input_roles.values()) <= set(SIGNAL_ROLES)
    assert plant.inputs_with_role(CONTROL_INPUT)  # every plant has something to command
