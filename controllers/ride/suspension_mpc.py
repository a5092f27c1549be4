"""Model predictive active suspension: force and stroke limits, road preview.

The H2 cost of :mod:`controllers.ride.h2_suspension` (body acceleration, travel and tyre
deflection weighted as outputs) on the quarter car driven by road velocity, sampled with a
zero-order hold, over N samples, subject to

    |u_k| ≤ F_max  (the actuator, hard),      |z_s − z_u|_k ≤ stroke  (soft, k = 1..N),

solved by :class:`controllers.predictive.mpc.LinearMPC` on OSQP every sample. The road ahead
is either previewed (:class:`controllers.ride.road_preview.RoadPreview`: the road velocity of
every sample of the horizon) or unknown (taken as zero: the MPC then sees the road only through
the states it measures). Without any active limit the first move is the discrete LQR's with the
same cost.

References
----------
Mehra, Amin, Hedrick, Osorio & Gopalasamy, "Active suspension using preview information and
model predictive control", IEEE CCA 1997. Göhrle, Schindler, Wagner & Sawodny, "Design and
vehicle implementation of preview active suspension controllers", IEEE Trans. Control Syst.
Technol. 22(3), 2014.
"""

from __future__ import annotations

from collections.abc import Mapping

from controllers.predictive.mpc import LinearMPC
from controllers.ride.h2_suspension import DEFAULT_QUARTER_CAR, DEFAULT_WEIGHTS
from controllers.ride.road_preview import RoadPreview
from linear_models.discrete import discretize
from linear_models.road_noise import quarter_car_road_velocity
from vdc.errors import ParameterError
from vdc.params import QuarterCarParams
from vdc.validation import instance_argument, positive_argument

__all__ = ["STROKE_SLACK_WEIGHTS", "suspension_mpc"]

STROKE_SLACK_WEIGHTS = (1e7, 1e5)
"""(ρ₂, ρ₁) on stroke violations [1/m², 1/m]: a millimetre past the stroke costs 110, as much
as 10 m/s² of body acceleration for a sample, so the MPC spends any force it has on the
stroke first (the exact penalty ρ₁ keeps it inside whenever it can). 100 times more measured
the same travel and left OSQP at its iteration limit on 4 steps in 300 over the bump."""


def suspension_mpc(params: QuarterCarParams = DEFAULT_QUARTER_CAR, *, dt: float = 0.005,
                   horizon: int = 30, max_force: float = 2000.0, stroke: float = 0.07,
                   preview: RoadPreview | None = None,
                   weights: Mapping[str, float] | None = None,
                   formulation: str = "condensed") -> LinearMPC:
    """The quarter car's predictive active suspension.

    Parameters
    ----------
    params : QuarterCarParams
        The design quarter car.
    dt : float
        Sample time T [s].
    horizon : int
        N samples.
    max_force : float
        Actuator limit F_max [N].
    stroke : float
        Soft limit on |suspension travel| [m] (inside the bump stops' clearance).
    preview : RoadPreview, optional
        The road ahead; its ``preview_time`` must cover the horizon. ``None``: no preview.
    weights : mapping, optional
        Output weights (default :data:`controllers.ride.h2_suspension.DEFAULT_WEIGHTS`).
    formulation : {"condensed", "sparse"}
        The QP form of :class:`~controllers.predictive.mpc.LinearMPC`.

    Raises
    ------
    ParameterError
        A preview shorter than the horizon (or longer than its road, from RoadPreview).
    """
    instance_argument("params", params, QuarterCarParams)
    positive_argument("dt", dt, "s")
    positive_argument("max_force", max_force, "N")
    positive_argument("stroke", stroke, "m")
    if preview is not None:
        instance_argument("preview", preview, RoadPreview)
        if preview.preview_time < horizon * dt - 1e-12:
            raise ParameterError(f"the preview covers {preview.preview_time:g} s, the horizon "
                                 f"{horizon} × {dt:g} s = {horizon * dt:g} s")
    model = discretize(quarter_car_road_velocity(params), dt)
    return LinearMPC(
        model, horizon, output_weights=dict(DEFAULT_WEIGHTS if weights is None else weights),
        input_bounds={"actuator_force": (-max_force, max_force)},
        soft_state_bounds={"suspension_travel": (-stroke, stroke)},
        slack_weights=STROKE_SLACK_WEIGHTS, formulation=formulation,
        disturbance_preview=preview,
        unmeasured_disturbances=() if preview is not None else ("road_velocity",))
