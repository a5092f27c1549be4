"""The architecture holds: layer rules and no import circle (read from the source), signal roles
declared where a model is built and used by the designs, every plant declaring its roles."""

from __future__ import annotations

import ast
import re
from pathlib import Path

import numpy as np
import pytest

import linear_models as lm
from controllers import LinearMPC, lqr
from vdc.conventions import CONTROL_INPUT, SIGNAL_ROLES
from vdc.params import VehicleParams

ROOT = Path(__file__).resolve().parents[1]
PACKAGES = ("vdc", "controllers", "linear_models")
VDC_LAYERS = (
    ("foundations", ("vdc._version", "vdc.errors", "vdc.validation", "vdc.backend",
                     "vdc.conventions", "vdc.signals", "vdc.validity", "vdc.compiled",
                     "vdc.files", "vdc.cornering", "vdc.params", "vdc.symbolic_law")),
    ("physics core", ("vdc.tires", "vdc.plants", "vdc.sensors")),
    ("engine", ("vdc.simulation",)),
    ("metrics", ("vdc.metrics",)),
    ("test world", ("vdc.maneuvers",)),
    ("figures", ("vdc.plots",)),
    ("exchange", ("vdc.fmi",)),
    ("application", ("vdc.scenarios", "vdc.cli", "vdc.__main__")),
)
"""vdc's layers, bottom up: a module imports only its own layer and those below."""
APPLICATION = VDC_LAYERS[-1][1]
"""The application layer of vdc: the one part that may import controllers."""
DRAWING_A_RESULT = ("vdc.simulation.results", "vdc.plots.axes")
"""The one import upwards: ``SimResult.plot`` draws through the figures' axis helpers (inside
the method, so that a run never loads matplotlib)."""
LINEAR_MODELS_MAY_USE = ("vdc.params", "vdc.conventions", "vdc.errors", "vdc.cornering",
                         "vdc.validation", "vdc.backend", "vdc.signals", "vdc.maneuvers.roads",
                         "vdc.metrics.ride", "linear_models")
"""What the hand-written linear models build on (vdc.conventions brings vdc.backend; the road
classes of ISO 8608 and the W_k filter of ISO 2631 are the standards a ride design uses)."""
TOP_LEVEL_MODULES = 12
"""At most this many modules beside the subpackages at vdc's top (``__init__`` and
``__main__`` not counted): the folder listing shows the architecture."""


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


def _sources() -> dict[str, Path]:
    return {_module_name(p): p for package in PACKAGES for p in (ROOT / package).rglob("*.py")}


@pytest.fixture(scope="module")
def graph() -> dict[str, set[str]]:
    modules = _sources()
    return {name: {m for m in _imports(path) if m in modules and m != name}
            for name, path in modules.items()}


def _in(module: str, prefixes) -> bool:
    return any(module == p or module.startswith(p + ".") for p in prefixes)


def _layer(module: str) -> int | None:
    return next((i for i, (_, members) in enumerate(VDC_LAYERS) if _in(module, members)), None)


def test_every_vdc_module_belongs_to_one_layer():
    unplaced = [m for m in _sources() if _in(m, ("vdc",)) and m != "vdc" and _layer(m) is None]
    assert not unplaced


def test_each_vdc_layer_imports_only_itself_and_the_layers_below(graph):
    offenders = {}
    for module, deps in graph.items():
        if not _in(module, ("vdc",)) or module == "vdc":
            continue
        upward = sorted(d for d in deps if _in(d, ("vdc",)) and d != "vdc"
                        and _layer(d) > _layer(module) and (module, d) != DRAWING_A_RESULT)
        if upward:
            offenders[module] = upward
    assert not offenders


def test_the_top_of_vdc_shows_the_architecture():
    """A handful of foundation modules; everything else in a subpackage that says what it
    holds and what it may import."""
    modules = [p.stem for p in (ROOT / "vdc").glob("*.py")
               if p.stem not in ("__init__", "__main__")]
    assert len(modules) <= TOP_LEVEL_MODULES, sorted(modules)
    for package in sorted(p.parent for p in (ROOT / "vdc").glob("*/__init__.py")):
        text = ast.get_docstring(ast.parse((package / "__init__.py").read_text("utf-8")))
        assert text and len(text) > 60, f"vdc.{package.name} says not what it holds"
    for package in ("simulation", "maneuvers"):  # the layers of their own: what they import
        text = ast.get_docstring(ast.parse((ROOT / "vdc" / package / "__init__.py").read_text(
            "utf-8")))
        assert "May import" in text and "never" in text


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


def _private_names_taken_from_other_modules(path: Path, modules: set[str],
                                            own: str) -> list[str]:
    """``from m import _x`` and ``m._x`` for a module ``m`` of ours other than ``own`` (the
    module at ``path``)."""
    tree = ast.parse(path.read_text(encoding="utf-8"))
    aliases, found = {}, []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                if alias.name in modules:
                    aliases[alias.asname or alias.name] = alias.name
        elif isinstance(node, ast.ImportFrom) and node.module and node.module != own:
            for alias in node.names:
                if alias.name.startswith("_") and not alias.name.startswith("__"):
                    found.append(f"from {node.module} import {alias.name}")
                if f"{node.module}.{alias.name}" in modules:
                    aliases[alias.asname or alias.name] = f"{node.module}.{alias.name}"
    for node in ast.walk(tree):
        if (isinstance(node, ast.Attribute) and node.attr.startswith("_")
                and not node.attr.startswith("__") and isinstance(node.value, ast.Name)
                and node.value.id in aliases):
            found.append(f"{aliases[node.value.id]}.{node.attr}")
    return found


def test_no_module_takes_a_private_name_of_another():
    modules = _sources()
    offenders = {name: found for name, path in modules.items()
                 if (found := _private_names_taken_from_other_modules(path, set(modules),
                                                                      own=name))}
    assert not offenders


def test_the_private_name_rule_can_fail(tmp_path):
    source = tmp_path / "borrower.py"
    source.write_text("from vdc.simulation.wiring import _steps\n"
                      "import vdc.signals as signals\nsignals._private\n", encoding="utf-8")
    found = _private_names_taken_from_other_modules(source, {"vdc.signals"}, own="borrower")
    assert found == ["from vdc.simulation.wiring import _steps", "vdc.signals._private"]


def test_controllers_export_every_public_name_of_their_subpackages():
    import importlib

    import controllers

    union: dict[str, str] = {}
    for package in controllers.SUBPACKAGES:
        sub = importlib.import_module(f"controllers.{package}")
        modules = {p.stem for p in (ROOT / "controllers" / package).glob("*.py")
                   if p.stem != "__init__"}
        names = set()
        for module in modules:
            names |= set(importlib.import_module(f"controllers.{package}.{module}").__all__)
        assert set(sub.__all__) == names, package
        union.update(dict.fromkeys(sub.__all__, package))
    subpackages = {p.parent.name for p in (ROOT / "controllers").glob("*/__init__.py")}
    assert set(controllers.SUBPACKAGES) == subpackages
    assert set(controllers.__all__) == set(union)
    for name in controllers.__all__:
        assert getattr(controllers, name) is not None


NAME_RULES = re.compile(r"""\.startswith\(\s*f?["'](mu|road|brake|steer|drive|wheel)""")
"""A rule that decides what a signal is from how its name begins (``name.startswith("mu")``)."""


def test_no_rule_decides_a_role_from_a_signal_name():
    offenders = []
    for package in PACKAGES:
        for path in (ROOT / package).rglob("*.py"):
            if path == ROOT / "vdc" / "signals.py":
                continue  # the signal table itself: names → units, its one job
            for number, line in enumerate(path.read_text(encoding="utf-8").splitlines(), 1):
                if NAME_RULES.search(line):
                    offenders.append(f"{path.relative_to(ROOT)}:{number}: {line.strip()}")
    assert not offenders
    assert NAME_RULES.search('if name.startswith("mu_")')  # the rule finds what it looks for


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
