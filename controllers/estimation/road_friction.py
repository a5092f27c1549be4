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

import numpy as np

from controllers.slip.friction_estimation import FrictionEstimator
from vdc import backend as bk
from vdc.conventions import GRAVITY, WHEELS, braking_slip, corner_signal_names
from vdc.errors import ParameterError
from vdc.params import VehicleParams
from vdc.plants import HydraulicBrake
from vdc.signals import read_signals
from vdc.symbolic_law import SymbolicLaw, build_reading_law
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
        """Every wheel at the initial estimate, no confidence, nothing sampled (the wheels'
        estimates live in the memory; ``wheels`` holds their settings and peak-slip tables)."""
        self._memory = self._memory_at_reset()

    def _memory_at_reset(self) -> list[float]:
        count = len(WHEELS)
        return [0.0, 0.0, float(self.initial), 0.0, *[0.0] * (2 * count),
                *[float(self.initial)] * count, *[0.0] * count]

    @property
    def estimate(self) -> float:
        """μ̂ [-] after the last sample."""
        return self._memory[2]

    @property
    def confidence(self) -> float:
        """Its confidence [-] after the last sample."""
        return self._memory[3]

    @property
    def utilisation(self) -> float:
        """The filtered used friction √(a_x² + a_y²) / g [-]."""
        return self._memory[1]

    def step(self, t, y, r) -> dict[str, float]:
        """One sample: :meth:`_sample` on numbers (the body the fused loop runs on symbols)."""
        self._memory, values = self._sample(self._memory, read_signals(self.reads, y, r))
        return {name: float(value) for name, value in values.items()}

    def symbolic_law(self, measured: tuple[str, ...]) -> SymbolicLaw:
        """The sample as a :class:`~vdc.symbolic_law.SymbolicLaw`: the same body as
        :meth:`step`, on symbols (the tyre evaluated symbolically at the halving's points).

        Parameters
        ----------
        measured : tuple of str
            The plant's output names.
        """
        return build_reading_law(self, measured, np.array(self._memory_at_reset()), self._sample)

    def _sample(self, memory, signals):
        """One sample on numbers or symbols: (the next memory, the published estimates).

        Memory: [sampled, utilisation, μ̂, c, per wheel (fl, fr, rl, rr): its last
        wheel-speed reading [rad/s], ..., its filtered wheel acceleration [rad/s²], ..., its
        μ̂, ..., its c, ...]."""
        count = len(WHEELS)
        sampled, utilisation, estimate = memory[0], memory[1], memory[2]
        last_speeds = [memory[4 + i] for i in range(count)]
        accelerations = [memory[4 + count + i] for i in range(count)]
        wheel_estimates = [memory[4 + 2 * count + i] for i in range(count)]
        wheel_confidences = [memory[4 + 3 * count + i] for i in range(count)]
        speed, radius = signals["vx_estimate"], self.vehicle.wheel_radius
        lateral = signals["lateral_acceleration_measured"]
        straight = bk.abs_(lateral) < self.max_lateral_acceleration
        rolling = bk.both(straight, speed > self.min_speed)
        speeds, estimates, weights = [], [], []
        next_accelerations, next_estimates, next_confidences = [], [], []
        for i, (wheel, estimator) in enumerate(self.wheels.items()):
            wheel_speed = signals[f"wheel_speed_measured_{wheel}"]
            difference = (wheel_speed - last_speeds[i]) / self.dt
            acceleration = bk.where(sampled, accelerations[i] + self._smoothing * (
                difference - accelerations[i]), accelerations[i])
            pressure = signals[f"brake_pressure_measured_{wheel}"]
            load = (signals[f"normal_load_estimate_{wheel}"] if self.loads
                    else estimator.normal_load)
            force = ((self.brake.torque_gain * pressure
                      + self.vehicle.wheel_inertia * acceleration) / radius
                     + self.vehicle.rolling_resistance * load)
            used = bk.both(rolling, pressure > 0.0)
            decayed = wheel_confidences[i] * math.exp(-self.dt / estimator.memory)
            if bk.is_symbolic(used) or used:
                updated, confident = estimator.sample(
                    wheel_estimates[i], wheel_confidences[i],
                    braking_slip(wheel_speed, radius, speed), bk.maximum(force, 0.0), self.dt,
                    load)
            else:  # on numbers: nothing to solve
                updated, confident = wheel_estimates[i], decayed
            next_estimates.append(bk.where(used, updated, wheel_estimates[i]))
            next_confidences.append(bk.where(used, confident, decayed))
            next_accelerations.append(acceleration)
            speeds.append(wheel_speed)
        estimates, weights = list(next_estimates), list(next_confidences)
        if self.lateral:
            estimates.append(signals["mu_lateral_estimate"])
            weights.append(signals["mu_lateral_confidence"])
        weighted, total = 0.0, 0.0
        for weight, value in zip(weights, estimates, strict=True):
            trusted = weight >= CONFIDENT
            weighted = weighted + bk.where(trusted, weight * value, 0.0)
            total = total + bk.where(trusted, weight, 0.0)
        estimate = bk.where(total > 0.0, weighted / bk.safe_positive(total), estimate)
        ax = signals["longitudinal_acceleration_measured"]
        used_friction = bk.sqrt(ax * ax + lateral * lateral) / GRAVITY
        utilisation = utilisation + self._utilisation_smoothing * (used_friction - utilisation)
        estimate = bk.maximum(estimate, utilisation)
        confidence = weights[0]
        for weight in weights[1:]:
            confidence = bk.maximum(confidence, weight)
        values = {"mu_estimate": estimate, "mu_confidence": confidence,
                  **{f"mu_estimate_{w}": e for w, e in zip(WHEELS, next_estimates,
                                                            strict=True)}}
        return [1.0, utilisation, estimate, confidence, *speeds, *next_accelerations,
                *next_estimates, *next_confidences], values
