"""Controllers that a scenario file designs rather than configures: an LQR by signal names on
a linear model of the scenario's own vehicle, closed around the plant as state feedback.

The linear model's states must be signals of the plant (measured outputs) or of the
manoeuvre's references: ``bicycle`` in its ``side_slip`` form has the states ``side_slip`` and
``yaw_rate``, both outputs of the planar vehicle, so a yaw controller on the plant's
``yaw_moment`` input needs no renaming.
"""

from __future__ import annotations

from collections.abc import Mapping

from controllers.optimal.lqr import lqr
from controllers.optimal.state_feedback import StateFeedback
from linear_models import BICYCLE_FORMS, bicycle
from vdc.maneuvers import KPH
from vdc.params import VehicleParams
from vdc.validation import choice_argument, positive_argument

__all__ = ["LINEAR_MODELS", "lqr_state_feedback"]

LINEAR_MODELS = ("bicycle",)
"""Linear models an LQR of a scenario file may be designed on."""
NO_LIMITS: Mapping[str, tuple[float, float]] = {}
NO_WEIGHTS: Mapping[str, float] = {}


def lqr_state_feedback(
    *, vehicle: VehicleParams, model: str = "bicycle", form: str = "side_slip",
    speed_kph: float = 80.0, state_weights: Mapping[str, float] = NO_WEIGHTS,
    input_weights: Mapping[str, float] = NO_WEIGHTS, dt: float = 0.01,
    limits: Mapping[str, tuple[float, float]] = NO_LIMITS,
) -> StateFeedback:
    """u = −K x with K the continuous LQR of ``model`` at ``speed_kph``, sampled every ``dt``.

    Parameters
    ----------
    vehicle : VehicleParams
        The design vehicle (a scenario gives the plant's own bicycle parameters).
    model : {"bicycle"}
        The linear model (:func:`linear_models.bicycle`); its declared control inputs
        (``yaw_moment``) are the ones the regulator commands.
    form : {"side_slip", "vy"}
        The bicycle's first state.
    speed_kph : float
        Design speed [km/h].
    state_weights, input_weights : mapping
        Q and R by signal name (:func:`controllers.optimal.lqr.lqr`).
    dt : float
        Sample time [s].
    limits : mapping
        ``{input: (lower, upper)}`` saturation of the commands.
    """
    choice_argument("model", model, LINEAR_MODELS)
    choice_argument("form", form, BICYCLE_FORMS)
    speed = positive_argument("speed_kph", speed_kph, "km/h") * KPH
    design = lqr(bicycle(vehicle, speed, form=form), dict(state_weights) or None,
                 dict(input_weights) or None)
    return StateFeedback(design, dt=dt, limits=dict(limits) or None)
