"""The car's numbers: parameter dataclasses in SI units (vehicle, suspension), their TOML
files and the named presets. A foundation: imports only the errors, the validation and the
conventions."""

from vdc.params.presets import PRESETS, preset, preset_names
from vdc.params.suspension import FullCarParams, HalfCarParams, QuarterCarParams, SuspensionCorner
from vdc.params.toml_io import from_dict, load_toml, save_toml, to_dict
from vdc.params.vehicle import VehicleParams

__all__ = [
    "PRESETS",
    "FullCarParams",
    "HalfCarParams",
    "QuarterCarParams",
    "SuspensionCorner",
    "VehicleParams",
    "from_dict",
    "load_toml",
    "preset",
    "preset_names",
    "save_toml",
    "to_dict",
]
