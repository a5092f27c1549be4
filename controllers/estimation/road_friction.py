"""Road friction online from what the car measures, with its confidence.

Longitudinal, per wheel (:class:`~controllers.slip.friction_estimation.FrictionEstimator`):
the braking slip λ = (v̂_x − R ω_meas) / v̂_x from the speed estimate and the wheel-speed
reading, the braking force from the wheel equation R F̂ = T_b + T_rr + I ω̇ with
T_b = k_p p_meas (the pressure reading), the rolling-resistance moment T_rr = f_r F_z R and ω̇
the low-pass filtered difference of the readings, and the tyre model inverted at the
estimated wheel load, and only while the car hardly corners (|a_y| below
``max_lateral_acceleration``: a braked wheel that also carries a lateral force gives less
longitudinal force at the same slip, which a pure-slip inversion reads as low μ). Lateral,
where given: the side-slip filter's
μ and confidence (:class:`~controllers.estimation.side_slip_ekf.SideSlipEKF`).

Fusion: the confidence-weighted mean μ̂ = Σ c_i μ_i / Σ c_i over the sources (the wheels,
the lateral estimate) whose confidence c_i is at least 0.5, and the confidence max c_i. Where
none is (rolling straight, the tyres in their linear range, where an unexcited filter's μ
wanders with the sensors' biases) the last confident estimate is held. Either way μ̂ is no
less than what the car uses now, √(a_x² + a_y²) / g of the accelerometer low-pass filtered
over ``utilisation_time_constant`` (the road gives at least that much; a floor that
remembered a past peak would hold μ̂ high over a sudden drop, an ice patch).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from controllers.slip.friction_estimation import FrictionEstimator
from vdc.conventions import GRAVITY, WHEELS, braking_slip, corner_signal_names
from vdc.errors import ParameterError
from vdc.params import VehicleParams
from vdc.plants import HydraulicBrake
from vdc.signals import read_signals
from vdc.tires import MagicFormula, TireModel
from vdc.validation import instance_argument, positive_argument

__all__ = ["RoadFrictionEstimator"]

CONFIDENT = 0.5
"""Confidence from which a source enters the estimate (none: the last estimate is held)."""


@dataclass
class RoadFrictionEstimator:
    """Publishes ``mu_estimate`` and ``mu_confidence`` [-], and each wheel's own estimate
    ``mu_estimate_<w>`` (split μ) (Controller protocol: drives no input).

    Parameters
    ----------
    vehicle : VehicleParams
        Wheel radius and inertia, static loads.
    tire : TireModel
        The tyre model inverted for μ (the plant's).
    brake : HydraulicBrake
        Its ``torque_gain`` turns the pressure readings into brake torques.
    initial : float
        μ̂ before any excitation.
    excitation, deepest : float
        A wheel's update needs excitation × its peak slip < λ < deepest × its peak slip:
        below, the force hardly depends on μ; far beyond, the lagging wheel-speed reading
        understates λ most.
    time_constant : float
        τ [s] of each wheel's estimate (its low-pass filter).
    utilisation_time_constant : float
        τ [s] of the filter on the used friction √(a_x² + a_y²) / g, the estimate's floor.
    acceleration_time_constant : float
        τ [s] of the wheel-acceleration filter.
    max_lateral_acceleration : float
        [m/s²] of measured |a_y| above which the wheels are not used.
    min_speed : float
        [m/s] below which the wheels are not used (the estimate is held): the speed
        estimate's error of about 0.3 m/s is a slip error as large as μ = 0.3's peak slip of
        2.6 % below 30 km/h.
    lateral : bool
        Fuse the side-slip filter's ``mu_lateral_estimate`` and ``mu_lateral_confidence``.
    loads : bool
        Invert the tyre at ``normal_load_estimate_<w>`` (else at the static loads).
    dt : float
        Sample time [s].
    output_names : tuple of str
        The plant inputs it drives (none).
    published_names : tuple of str
        The signals it publishes.

    """

    vehicle: VehicleParams = field(default_factory=VehicleParams)
    tire: TireModel = field(default_factory=MagicFormula)
    brake: HydraulicBrake = field(default_factory=HydraulicBrake)
    initial: float = 1.0
    excitation: float = 0.5
    deepest: float = 1.5
    time_constant: float = 0.03
    utilisation_time_constant: float = 0.1
    acceleration_time_constant: float = 0.01
    max_lateral_acceleration: float = 1.0
    min_speed: float = 8.0
    lateral: bool = False
    loads: bool = True
    dt: float = 0.002
    output_names: tuple[str, ...] = ()
    published_names: tuple[str, ...] = ("mu_estimate", "mu_confidence",
                                        *corner_signal_names("mu_estimate"))
    signal_units = {"mu_confidence": "-"}

    def __post_init__(self) -> None:
        instance_argument("vehicle", self.vehicle, VehicleParams)
        instance_argument("brake", self.brake, HydraulicBrake)
        for name in ("time_constant", "utilisation_time_constant", "acceleration_time_constant",
                     "dt"):
            positive_argument(name, getattr(self, name), "s")
        positive_argument("initial", self.initial)
        positive_argument("excitation", self.excitation)
        if not self.deepest > self.excitation:
            raise ParameterError(f"deepest ({self.deepest!r}) must exceed excitation "
                                 f"({self.excitation!r})")
        v = self.vehicle
        static = {"fl": v.static_load_front / 2, "fr": v.static_load_front / 2,
                  "rl": v.static_load_rear / 2, "rr": v.static_load_rear / 2}
        self.wheels = {w: FrictionEstimator(self.tire, static[w], initial=self.initial,
                                            excitation=self.excitation,
                                            deepest=self.deepest,
                                            time_constant=self.time_constant)
                       for w in WHEELS}
        positive_argument("max_lateral_acceleration", self.max_lateral_acceleration, "m/s²")
        self.reads = ("vx_estimate", "longitudinal_acceleration_measured",
                      "lateral_acceleration_measured",
                      *(f"wheel_speed_measured_{w}" for w in WHEELS),
                      *(f"brake_pressure_measured_{w}" for w in WHEELS),
                      *((f"normal_load_estimate_{w}" for w in WHEELS) if self.loads else ()),
                      *(("mu_lateral_estimate", "mu_lateral_confidence") if self.lateral
                        else ()))
        self._smoothing = 1.0 - math.exp(-self.dt / self.acceleration_time_constant)
        self._utilisation_smoothing = 1.0 - math.exp(-self.dt / self.utilisation_time_constant)
        self.reset()

    def reset(self) -> None:
        """Every wheel at the initial estimate, no confidence, nothing sampled."""
        for estimator in self.wheels.values():
            estimator.reset()
        self.estimate, self.confidence = float(self.initial), 0.0
        self._speeds: dict[str, float] | None = None
        self._accelerations = dict.fromkeys(WHEELS, 0.0)
        self.utilisation = 0.0

    def step(self, t, y, r) -> dict[str, float]:
        signals = read_signals(self.reads, y, r)
        speed, radius = signals["vx_estimate"], self.vehicle.wheel_radius
        speeds = {w: signals[f"wheel_speed_measured_{w}"] for w in WHEELS}
        straight = abs(signals["lateral_acceleration_measured"]) < self.max_lateral_acceleration
        estimates, weights = [], []
        for wheel, estimator in self.wheels.items():
            if self._speeds is not None:
                difference = (speeds[wheel] - self._speeds[wheel]) / self.dt
                self._accelerations[wheel] += self._smoothing * (
                    difference - self._accelerations[wheel])
            pressure = signals[f"brake_pressure_measured_{wheel}"]
            if straight and speed > self.min_speed and pressure > 0.0:
                load = (signals[f"normal_load_estimate_{wheel}"] if self.loads
                        else estimator.normal_load)
                force = ((self.brake.torque_gain * pressure
                          + self.vehicle.wheel_inertia * self._accelerations[wheel]) / radius
                         + self.vehicle.rolling_resistance * load)
                estimator.update(float(braking_slip(speeds[wheel], radius, speed)),
                                 max(force, 0.0), self.dt, load)
            else:
                estimator.confidence *= math.exp(-self.dt / estimator.memory)
            estimates.append(estimator.estimate)
            weights.append(estimator.confidence)
        if self.lateral:
            estimates.append(signals["mu_lateral_estimate"])
            weights.append(signals["mu_lateral_confidence"])
        self._speeds = speeds
        trusted = [(w, e) for w, e in zip(weights, estimates, strict=True) if w >= CONFIDENT]
        if trusted:
            self.estimate = sum(w * e for w, e in trusted) / sum(w for w, _ in trusted)
        used = math.hypot(signals["longitudinal_acceleration_measured"],
                          signals["lateral_acceleration_measured"]) / GRAVITY
        self.utilisation += self._utilisation_smoothing * (used - self.utilisation)
        self.estimate = max(self.estimate, self.utilisation)
        self.confidence = max(weights)
        return {"mu_estimate": self.estimate, "mu_confidence": self.confidence,
                **{f"mu_estimate_{w}": e.estimate for w, e in self.wheels.items()}}
