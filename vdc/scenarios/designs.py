"""Controllers that a scenario file designs rather than configures: an LQR by signal names on
a linear model of the scenario's own vehicle, closed around the plant as state feedback; the
ride controllers on the scenario's own ride parameters.

The linear model's states must be signals of the plant (measured outputs) or of the
manoeuvre's references: ``bicycle`` in its ``side_slip`` form has the states ``side_slip`` and
``yaw_rate``, both outputs of the planar vehicle, so a yaw controller on the plant's
``yaw_moment`` input needs no renaming.
"""

from __future__ import annotations

from collections.abc import Mapping

from controllers.optimal.lqr import lqr
from controllers.optimal.state_feedback import StateFeedback
from controllers.predictive.mpc import LinearMPC
from controllers.ride.h2_suspension import default_weights, h2_suspension
from controllers.ride.hook_damping import HookDamping
from controllers.ride.road_preview import RoadPreview
from controllers.ride.suspension_mpc import suspension_mpc
from linear_models import BICYCLE_FORMS, bicycle
from vdc.maneuvers import KPH
from vdc.params import QuarterCarParams, VehicleParams
from vdc.validation import choice_argument, instance_argument, positive_argument

__all__ = ["LINEAR_MODELS", "h2_state_feedback", "hook_damping", "lqr_state_feedback",
           "preview_suspension_mpc"]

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


def hook_damping(*, params: QuarterCarParams, mode: str = "continuous",
                 sky_damping: float = 2500.0, ground_damping: float = 0.0,
                 relative_damping: float = 300.0,
                 damper_range: tuple[float, float] = (300.0, 4000.0),
                 damper_bandwidth: float | None = 30.0, max_force: float = 3000.0,
                 dt: float = 0.001) -> HookDamping:
    """Sky/groundhook damping (:class:`controllers.ride.hook_damping.HookDamping`) on the
    scenario's quarter car, compensating its own passive damper; settings as there [N s/m,
    Hz, N, s].

    Parameters
    ----------
    params : QuarterCarParams
        The scenario's car.
    mode : str
        As :class:`controllers.ride.hook_damping.HookDamping`.
    sky_damping, ground_damping, relative_damping : float
        Coefficients [N s/m].
    damper_range : tuple of float
        The damper's coefficient range [N s/m].
    damper_bandwidth : float
        The valve's bandwidth [Hz].
    max_force : float
        Force limit [N].
    dt : float
        Sample time [s].
    """
    instance_argument("params", params, QuarterCarParams)
    return HookDamping(sky_damping=sky_damping, ground_damping=ground_damping,
                       relative_damping=relative_damping, mode=mode,
                       damper_range=tuple(damper_range), passive_damping=params.damping,
                       damper_bandwidth=damper_bandwidth, max_force=max_force, dt=dt)


def h2_state_feedback(*, params, weights: Mapping[str, float] = NO_WEIGHTS,
                      max_force: float = 3000.0, dt: float = 0.001) -> StateFeedback:
    """The H2 active suspension (:func:`controllers.ride.h2_suspension.h2_suspension`) of the
    scenario's quarter, half or full car, its forces clipped to ±``max_force`` [N];
    ``weights`` replace the default weights of the outputs they name (the others stay).

    Parameters
    ----------
    params : QuarterCarParams, HalfCarParams or FullCarParams
        The scenario's car.
    weights : mapping of str to float
        Output weights replacing the defaults.
    max_force : float
        Force limit [N].
    dt : float
        Sample time [s].
    """
    default = h2_suspension(params)
    if not weights:
        return default.controller(dt=dt, max_force=max_force)
    merged = {**default_weights(default.model), **dict(weights)}
    return h2_suspension(params, weights=merged).controller(dt=dt, max_force=max_force)


def preview_suspension_mpc(*, params: QuarterCarParams, road, preview: bool = True,
                           dt: float = 0.005, horizon: int = 30, max_force: float = 2000.0,
                           stroke: float = 0.07) -> LinearMPC:
    """The predictive active suspension (:func:`controllers.ride.suspension_mpc.suspension_mpc`) of
    the scenario's quarter car, previewing the scenario's road when
    ``preview``; settings as there [s, -, N, m].

    Parameters
    ----------
    params : QuarterCarParams
        The scenario's car.
    road : ScenarioRoad
        The scenario's road.
    preview : bool
        Preview the road.
    dt : float
        Sample time [s].
    horizon : int
        N.
    max_force : float
        Force limit [N].
    stroke : float
        Suspension travel limit [m].
    """
    look_ahead = (RoadPreview(road.profile, road.speed, dt, horizon * dt) if preview
                  else None)
    return suspension_mpc(params, dt=dt, horizon=horizon, max_force=max_force, stroke=stroke,
                          preview=look_ahead)
