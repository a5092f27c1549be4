"""Road preview: the road velocity ahead of a wheel, as a look-ahead sensor would give it.

A wheel at distance s(t) = v t − l (l: how far it trails the front axle, the wheelbase for a
rear wheel) meets the road height h(s). Over one controller sample [t_k, t_k + T) the model's
road velocity, held constant, is the mean slope

    ż_r,k = (h(s(t_k + T)) − h(s(t_k))) / T,

which integrates to the exact change of road height over the sample (the road-velocity model
of :func:`linear_models.road_noise.quarter_car_road_velocity` has the road as an integrator).
A rear wheel's preview is the front wheel's, one wheelbase later: what a front-axle sensor has
already seen.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from vdc.errors import ParameterError
from vdc.maneuvers.roads import RoadProfile
from vdc.validation import instance_argument, nonnegative_argument, positive_argument

__all__ = ["RoadPreview"]


@dataclass(frozen=True)
class RoadPreview:
    """``preview(times) -> {"road_velocity": values}`` over a road profile.

    Parameters
    ----------
    profile : RoadProfile
        The road ahead, height [m] against distance [m].
    speed : float
        Forward speed v [m/s].
    sample_time : float
        T [s], the controller's sample (the mean slope is taken over it).
    preview_time : float
        How far ahead the controller looks [s] (its horizon N T); the distance v × this must
        lie on the profile.
    lag : float
        l [m], how far the wheel trails the front axle.
    signal : str
        The name the preview is given under (the model's disturbance input).
    """

    profile: RoadProfile
    speed: float
    sample_time: float
    preview_time: float
    lag: float = 0.0
    signal: str = "road_velocity"

    def __post_init__(self) -> None:
        instance_argument("profile", self.profile, RoadProfile)
        positive_argument("speed", self.speed, "m/s")
        positive_argument("sample_time", self.sample_time, "s")
        positive_argument("preview_time", self.preview_time, "s")
        nonnegative_argument("lag", self.lag, "m")
        length = float(self.profile.distance[-1] - self.profile.distance[0])
        if self.speed * self.preview_time > length:
            raise ParameterError(
                f"a preview of {self.speed * self.preview_time:.3g} m ({self.preview_time:g} s "
                f"at {self.speed:g} m/s) is longer than the road ({length:.3g} m)")

    def __call__(self, times) -> dict[str, np.ndarray]:
        start = self.speed * np.asarray(times, dtype=float) - self.lag
        rise = self.profile(start + self.speed * self.sample_time) - self.profile(start)
        return {self.signal: rise / self.sample_time}
