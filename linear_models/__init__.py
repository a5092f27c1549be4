"""Analytic linear models written out by hand from the equations, with named signals.

Every builder returns a ``control.StateSpace`` whose states, inputs and outputs are named;
disturbance inputs (steer, road, lateral acceleration) and control inputs (yaw moment, roll
moment, actuator forces) are separate inputs; every builder declares each input's role
(:func:`input_roles`), which :func:`control_inputs` and :func:`disturbance_inputs` read.
See ``docs/linear_models.md``.
"""

from linear_models.augment import augment_with_reference
from linear_models.bicycle import BICYCLE_FORMS, bicycle
from linear_models.discrete import discretize
from linear_models.path_error import path_error_bicycle
from linear_models.reference import ReferenceModel, reference_side_slip, reference_yaw_rate
from linear_models.road_noise import (
    iso8608_velocity_intensity,
    quarter_car_road_velocity,
    stationary_rms,
    wk_weighting,
)
from linear_models.roll import roll_1d
from linear_models.signals import (
    control_inputs,
    disturbance_inputs,
    input_roles,
    with_input_roles,
)
from linear_models.suspension import (
    HALF_CAR_ROLL_ACTUATORS,
    full_car,
    half_car_pitch,
    half_car_roll,
    quarter_car,
)
from linear_models.yaw_roll import yaw_roll

__all__ = [
    "BICYCLE_FORMS",
    "HALF_CAR_ROLL_ACTUATORS",
    "ReferenceModel",
    "augment_with_reference",
    "bicycle",
    "control_inputs",
    "discretize",
    "disturbance_inputs",
    "input_roles",
    "iso8608_velocity_intensity",
    "full_car",
    "half_car_pitch",
    "half_car_roll",
    "path_error_bicycle",
    "quarter_car",
    "quarter_car_road_velocity",
    "reference_side_slip",
    "reference_yaw_rate",
    "roll_1d",
    "stationary_rms",
    "yaw_roll",
    "with_input_roles",
    "wk_weighting",
]
