"""What a scenario file may name: plants, actuators, controller types (its manoeuvres are
:data:`vdc.maneuvers.registry.MANEUVER_TYPES`, its tyres :data:`vdc.tires.MODELS`).

Each entry points at its class by import path and is imported only when a scenario uses it,
so that checking a scenario file stays fast (python-control alone takes seconds to import).
"""

from __future__ import annotations

import importlib
from dataclasses import dataclass

__all__ = ["ACTUATORS", "CONTROLLERS", "PLANTS", "ControllerType", "PlantType", "resolve"]


def resolve(path: str) -> type:
    """The object at ``"package.module:Name"``.

    Parameters
    ----------
    path : str
        ``"package.module:Name"``.
    """
    module, _, name = path.partition(":")
    return getattr(importlib.import_module(module), name)


@dataclass(frozen=True)
class PlantType:
    """A plant model and the parameter set it is built from.

    Parameters
    ----------
    plant : str
        The class, ``"package.module:Name"``.
    parameters : str
        The parameter set's class.
    parameters_argument : str
        The constructor argument that takes it.
    takes_tires : bool
        Whether the plant takes tyre models.
    takes_road : bool
        Whether the plant takes the ``[road.profile]`` tracks (``road``) and reads them where
        its wheels are; otherwise the profile is fed as road-displacement schedules at the
        manoeuvre's start speed (a ride plant, whose speed is that).
    """

    plant: str
    parameters: str
    parameters_argument: str
    """The constructor argument that takes the parameter set."""
    takes_tires: bool
    takes_road: bool = False


@dataclass(frozen=True)
class ControllerType:
    """A controller class and the constructor arguments the scenario wires (never settings).

    Parameters
    ----------
    cls : str
        The class, ``"package.module:Name"``.
    wired : tuple of str
        The constructor arguments the scenario supplies.
    design_vehicle : bool
        Whether it is designed on the plant's bicycle model.
    """

    cls: str
    wired: tuple[str, ...] = ()
    design_vehicle: bool = False
    """``vehicle`` is the plant's own bicycle parameters (axle cornering stiffnesses of its
    tyres), not the parameter set as given."""


PLANTS: dict[str, PlantType] = {
    "planar": PlantType("vdc.plants.planar:PlanarVehicle", "vdc.params:VehicleParams",
                        "vehicle", takes_tires=True),
    "full_car": PlantType("vdc.plants.ride:FullCar", "vdc.params:FullCarParams", "params",
                          takes_tires=False),
    "full_vehicle": PlantType("vdc.plants.full_vehicle:FullVehicle", "vdc.params:FullCarParams",
                              "params", takes_tires=True, takes_road=True),
    "quarter_car": PlantType("vdc.plants.ride:QuarterCar", "vdc.params:QuarterCarParams",
                             "params", takes_tires=False),
}
"""Plant model name → its type."""
ACTUATORS: dict[str, str] = {"hydraulic_brake": "vdc.plants.actuators:HydraulicBrake",
                             "electric_motor": "vdc.plants.actuators:ElectricMotor"}
"""Actuators that may stand in front of the plant (``series(actuator, plant)``)."""
CONTROLLERS: dict[str, ControllerType] = {
    "rule_based_abs": ControllerType("controllers.slip.abs_rule:RuleBasedABS", ("vehicle",)),
    "traction_control": ControllerType("controllers.slip.tcs:TractionControl", ("vehicle",)),
    "esc": ControllerType("controllers.yaw.esc:ESC", ("vehicle",), design_vehicle=True),
    "lqr_state_feedback": ControllerType("vdc.scenarios.designs:lqr_state_feedback",
                                         ("vehicle",), design_vehicle=True),
    "preview_driver": ControllerType("vdc.maneuvers.driver:PreviewDriver", ("path", "vehicle")),
    "speed_driver": ControllerType("vdc.maneuvers.driver:SpeedDriver"),
    "hook_damping": ControllerType("vdc.scenarios.designs:hook_damping", ("params",)),
    "h2_suspension": ControllerType("vdc.scenarios.designs:h2_state_feedback", ("params",)),
    "suspension_mpc": ControllerType("vdc.scenarios.designs:preview_suspension_mpc",
                                     ("params", "road")),
    "active_anti_roll_bar": ControllerType(
        "controllers.ride.active_anti_roll_bar:ActiveAntiRollBar", ("vehicle",)),
    "rear_wheel_steering": ControllerType(
        "controllers.chassis.rear_steer:RearWheelSteering", ("vehicle",), design_vehicle=True),
    "rollover_stability_control": ControllerType(
        "controllers.chassis.rollover:RolloverStabilityControl"),
    "torque_vectoring": ControllerType(
        "controllers.chassis.torque_vectoring:TorqueVectoring", ("vehicle",),
        design_vehicle=True),
    "chassis_coordinator": ControllerType(
        "controllers.chassis.coordinator:ChassisCoordinator", ("vehicle",),
        design_vehicle=True),
    "regenerative_braking": ControllerType(
        "controllers.chassis.regen:RegenerativeBraking", ("vehicle",)),
    "abs_on_sensors": ControllerType(
        "controllers.estimation.measured_abs:abs_on_measurements", ("vehicle",)),
    "tcs_on_sensors": ControllerType(
        "controllers.estimation.measured_tcs:tcs_on_measurements", ("vehicle",)),
    "esc_on_estimates": ControllerType(
        "controllers.estimation.measured_esc:esc_on_measurements", ("plant",)),
}
"""Controller type → class (or design function). ESC, the LQR and the rear-wheel steering are
designed on the plant's own bicycle parameters; a preview driver follows the manoeuvre's path;
ride controllers are designed on the scenario's ride parameters (``params``) and the MPC
previews its road. The ``*_on_sensors`` / ``*_on_estimates`` types build a chain (sensors,
estimators, the controller reading them), run as ``<name>.<block>``; ESC's chain takes the
vehicle plant (``plant``)."""

