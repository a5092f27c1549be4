"""Parameter dataclasses: defaults, derived quantities, validation, TOML io, presets."""

from __future__ import annotations

import dataclasses
import math

import pytest

from vdc.conventions import GRAVITY
from vdc.errors import ConfigError, ParameterError
from vdc.params import (
    FullCarParams,
    HalfCarParams,
    QuarterCarParams,
    SuspensionCorner,
    VehicleParams,
    load_toml,
    preset,
    preset_names,
    save_toml,
)


def test_partial_keywords_are_valid_and_positional_arguments_are_not():
    vehicle = VehicleParams(mass=1500.0, lf=1.1)
    assert vehicle.wheelbase == pytest.approx(1.1 + vehicle.lr)
    with pytest.raises(TypeError):
        VehicleParams(1500.0)  # type: ignore[misc]


def test_unknown_keyword_is_a_type_error():
    with pytest.raises(TypeError):
        VehicleParams(mas=1500.0)  # type: ignore[call-arg]


def test_static_axle_loads_balance_the_weight_and_the_moments():
    vehicle = VehicleParams()
    assert vehicle.static_load_front + vehicle.static_load_rear == pytest.approx(
        vehicle.mass * GRAVITY
    )
    assert vehicle.static_load_front * vehicle.lf == pytest.approx(
        vehicle.static_load_rear * vehicle.lr
    )
    assert sum(vehicle.static_wheel_loads) == pytest.approx(vehicle.weight)


def test_default_car_understeers_mildly():
    vehicle = VehicleParams()
    gradient = (vehicle.static_load_front / vehicle.cornering_stiffness_front
                - vehicle.static_load_rear / vehicle.cornering_stiffness_rear)
    assert 0.5 < math.degrees(gradient) < 3.0, "deg/g"


def test_quarter_car_frequencies_match_their_formulas():
    corner = QuarterCarParams()
    ride_rate = 1 / (1 / corner.spring_stiffness + 1 / corner.tire_stiffness)
    assert corner.body_frequency == pytest.approx(
        math.sqrt(ride_rate / corner.sprung_mass) / (2 * math.pi)
    )
    assert 0.9 < corner.body_frequency < 1.5
    assert 9.0 < corner.wheel_hop_frequency < 13.0
    assert corner.static_tire_deflection == pytest.approx(
        (corner.sprung_mass + corner.unsprung_mass) * GRAVITY / corner.tire_stiffness
    )


def test_half_car_carries_half_the_body():
    half = HalfCarParams()
    assert half.sprung_mass == pytest.approx(half.vehicle.sprung_mass / 2)
    assert half.pitch_inertia == pytest.approx(half.vehicle.pitch_inertia / 2)


@pytest.mark.parametrize(
    ("build", "field"),
    [
        (lambda: VehicleParams(mass=-1.0), "mass"),
        (lambda: VehicleParams(lf=0.0), "lf"),
        (lambda: VehicleParams(lr=-0.2), "lr"),
        (lambda: VehicleParams(mass=float("nan")), "mass"),
        (lambda: VehicleParams(yaw_inertia=float("inf")), "yaw_inertia"),
        (lambda: VehicleParams(mass="heavy"), "mass"),
        (lambda: VehicleParams(sprung_mass=2000.0), "sprung_mass"),
        (lambda: VehicleParams(roll_center_height=0.6), "roll_center_height"),
        (lambda: VehicleParams(drag_coefficient=-0.1), "drag_coefficient"),
        (lambda: QuarterCarParams(spring_stiffness=0.0), "spring_stiffness"),
        (lambda: QuarterCarParams(damping=-5.0), "damping"),
        (lambda: SuspensionCorner(tire_stiffness=-1.0), "tire_stiffness"),
        (lambda: FullCarParams(anti_roll_bar_front=-1.0), "anti_roll_bar_front"),
    ],
)
def test_invalid_values_raise_parameter_error_naming_field_and_value(build, field):
    with pytest.raises(ParameterError, match=field) as error:
        build()
    assert "got" in str(error.value)


def test_parameter_error_is_a_value_error():
    assert issubclass(ParameterError, ValueError)


def test_toml_round_trip_is_exact(tmp_path):
    vehicle = dataclasses.replace(VehicleParams(), mass=1623.5, lf=1.05)
    path = save_toml(vehicle, tmp_path / "car.toml")
    assert load_toml(VehicleParams, path) == vehicle


def test_nested_toml_round_trip(tmp_path):
    full = FullCarParams(front=SuspensionCorner(spring_stiffness=21_000.0))
    path = save_toml(full, tmp_path / "full.toml")
    assert "[front]" in path.read_text()
    assert load_toml(FullCarParams, path) == full


def test_missing_toml_keys_keep_defaults(tmp_path):
    path = tmp_path / "car.toml"
    path.write_text("mass = 1400.0\n")
    assert load_toml(VehicleParams, path) == VehicleParams(mass=1400.0)


def test_unknown_toml_key_is_an_error_with_a_suggestion(tmp_path):
    path = tmp_path / "car.toml"
    path.write_text("mass = 1400.0\nyaw_inertai = 2000.0\n")
    with pytest.raises(ConfigError, match="yaw_inertai.*Did you mean 'yaw_inertia'"):
        load_toml(VehicleParams, path)


def test_unknown_nested_toml_key_is_an_error(tmp_path):
    path = tmp_path / "full.toml"
    path.write_text("[front]\nspring = 1.0\n")
    with pytest.raises(ConfigError, match="front.*spring"):
        load_toml(FullCarParams, path)


def test_invalid_toml_value_is_a_parameter_error(tmp_path):
    path = tmp_path / "car.toml"
    path.write_text("mass = -3.0\n")
    with pytest.raises(ParameterError, match="mass"):
        load_toml(VehicleParams, path)


def test_malformed_toml_is_a_config_error(tmp_path):
    path = tmp_path / "car.toml"
    path.write_text("mass = = 3\n")
    with pytest.raises(ConfigError, match="not valid TOML"):
        load_toml(VehicleParams, path)


def test_presets_build_and_cite_a_source():
    from vdc.params.presets import PRESETS

    for name in preset_names():
        assert preset(name) is not None
        assert "Source" in PRESETS[name].__doc__


def test_oversteer_preset_oversteers_with_the_documented_critical_speed():
    vehicle = preset("oversteer_sedan")
    gradient = (vehicle.static_load_front / vehicle.cornering_stiffness_front
                - vehicle.static_load_rear / vehicle.cornering_stiffness_rear)
    assert gradient < 0
    assert math.sqrt(GRAVITY * vehicle.wheelbase / -gradient) == pytest.approx(37.5, abs=0.3)


def test_misspelt_preset_suggests_the_nearest_name():
    with pytest.raises(ConfigError, match="Did you mean 'midsize_sedan'"):
        preset("midsize_sedna")


@pytest.mark.parametrize(("build", "message"), [
    (lambda: VehicleParams(mas=1500.0), r"VehicleParams has no field 'mas'\. Did you mean "
                                         r"'mass'\?"),
    (lambda: dataclasses.replace(VehicleParams(), lff=1.2), r"Did you mean 'lf'\?"),
])
def test_a_misspelt_parameter_name_suggests_the_field(build, message):
    with pytest.raises(TypeError, match=message):
        build()


def test_a_misspelt_tyre_coefficient_suggests_the_field():
    from vdc.tires import MagicFormula, TMeasyTire

    with pytest.raises(TypeError, match="MagicFormula has no field 'lateal'. Did you mean"):
        MagicFormula(lateal=None)
    with pytest.raises(TypeError, match="Did you mean"):
        TMeasyTire(longitudnal=None)
