"""The FMVSS 126 test procedure on a vdc plant: base amplitude, amplitude series, results table.

1. Slowly increasing steer at 80 km/h, 13.5 °/s (S6.3.1): the handwheel angle A at 0.3 g.
2. Sine with dwell (0.7 Hz, 500 ms dwell) at 1.5 A, 2 A, … up to 6.5 A or 270° (S6.3.2),
   each run judged by the yaw-rate ratios at COS + 1.00 s / 1.75 s (≤ 35 % / 20 %, S5.2.1–2)
   and, for amplitudes ≥ 5 A, the lateral displacement at BOS + 1.07 s (≥ 1.83 m, S5.2.3).

The plant is any vdc plant with the PlanarVehicle's signals (``steer_front``, ``yaw_rate``,
``x_position``, ``y_position``); controllers come from a factory, so that each run starts from
fresh controller objects.

References
----------
49 CFR 571.126, Standard No. 126, Electronic stability control systems for light vehicles;
NHTSA TP-126-03 (laboratory test procedure).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Callable, Mapping
from dataclasses import dataclass

import numpy as np

from vdc.conventions import corner_signal_names
from vdc.maneuvers.library import Maneuver, fmvss126_amplitudes, maneuver
from vdc.metrics import (
    SineWithDwellMetrics,
    handwheel_angle_at,
    sine_with_dwell_metrics,
)
from vdc.params import VehicleParams
from vdc.plants.base import Plant
from vdc.signals import corner_of
from vdc.simulation.loop import simulate
from vdc.simulation.progress import ProgressBar
from vdc.simulation.results import SimResult
from vdc.simulation.wiring import batch_of
from vdc.validation import positive_argument

__all__ = [
    "SeriesResult", "base_amplitude", "brake_effort", "judge", "on_road", "sine_with_dwell_run",
    "sine_with_dwell_series", "sine_with_dwell_test",
]

PASCAL_PER_BAR = 1e5
RESPONSIVENESS_FROM = 5.0
"""The displacement criterion applies from 5 A on (S5.2.3)."""


def base_amplitude(plant: Plant, vehicle: VehicleParams, speed_kph: float = 80.0, *,
                   plant_dt: float = 1e-3, integrator: str = "rk4") -> float:
    """Handwheel angle A [deg] at 0.3 g in the 13.5 °/s slowly increasing steer (run at the
    plant step ``plant_dt`` [s] with ``integrator``, as :func:`vdc.simulate`).

    Parameters
    ----------
    plant : Plant
        The vehicle plant.
    vehicle : VehicleParams
        Its parameters (the steering ratio).
    speed_kph : float
        Speed of the slowly increasing steer [km/h].
    plant_dt : float
        The plant step [s].
    integrator : str
        The plant's integrator.
    """
    test = maneuver("ramp_steer", rate_deg_s=13.5, duration=12.0, vehicle=vehicle,
                    speed_kph=speed_kph)
    run = simulate(plant, None, test, plant_dt=plant_dt, integrator=integrator)
    handwheel = np.degrees(run["steer_front"]) * vehicle.steering_ratio
    return handwheel_angle_at(run["lateral_acceleration"], handwheel)


def on_road(test: Maneuver, mu: float | None) -> Maneuver:
    """The manoeuvre on a road of friction ``mu`` under every wheel (written onto the plant's
    road friction inputs by :func:`vdc.simulate`).

    FMVSS 126 is run on a dry surface (peak μ ≈ 0.9 by ASTM E1337); a lower ``mu`` shows how
    a controller copes with a wet or snowy road. ``None`` leaves the plant's default (μ = 1).

    Parameters
    ----------
    test : Maneuver
        The manoeuvre.
    mu : float or None
        Road friction [-] (``None``: the manoeuvre as given).
    """
    if mu is None:
        return test
    return dataclasses.replace(test, road_friction=positive_argument("mu", mu))


def sine_with_dwell_test(vehicle: VehicleParams, amplitude_deg: float,
                         speed_kph: float = 80.0, mu: float | None = None) -> Maneuver:
    """The sine with dwell at ``amplitude_deg`` (handwheel; negative: right first) on a road of
    friction ``mu`` (default: the plant's).

    Parameters
    ----------
    vehicle : VehicleParams
        The vehicle (the steering ratio).
    amplitude_deg : float
        Handwheel amplitude [deg]; negative: right first.
    speed_kph : float
        Entry speed [km/h].
    mu : float, optional
        Road friction [-].
    """
    return on_road(maneuver("sine_with_dwell", amplitude_deg=amplitude_deg, vehicle=vehicle,
                            speed_kph=speed_kph), mu)


def judge(run: SimResult, test: Maneuver) -> SineWithDwellMetrics:
    """The FMVSS 126 metrics of a sine-with-dwell run: ratios, displacement, verdicts.

    Parameters
    ----------
    run : SimResult
        The sine-with-dwell run.
    test : Maneuver
        Its manoeuvre (the beginning and completion of steer in ``info``).
    """
    return sine_with_dwell_metrics(run, test)


def sine_with_dwell_run(
    plant: Plant, vehicle: VehicleParams, amplitude_deg: float,
    controllers: Mapping | None = None, speed_kph: float = 80.0, mu: float | None = None, *,
    plant_dt: float = 1e-3, integrator: str = "rk4",
) -> tuple[SineWithDwellMetrics, SimResult]:
    """One sine with dwell (:func:`sine_with_dwell_test`), simulated at the plant step
    ``plant_dt`` [s] with ``integrator`` and judged.

    Parameters
    ----------
    plant : Plant
        The vehicle plant (with its actuators).
    vehicle : VehicleParams
        Its parameters (the steering ratio).
    amplitude_deg : float
        Handwheel amplitude [deg]; negative: right first.
    controllers : mapping, optional
        The run's controllers by name (none: the car without ESC).
    speed_kph : float
        Entry speed [km/h].
    mu : float, optional
        Road friction [-] (default: the plant's).
    plant_dt : float
        The plant step [s].
    integrator : str
        The plant's integrator.
    """
    test = sine_with_dwell_test(vehicle, amplitude_deg, speed_kph, mu)
    run = simulate(plant, controllers, test, plant_dt=plant_dt, integrator=integrator)
    return judge(run, test), run


@dataclass(frozen=True)
class SeriesResult:
    """The amplitude series: A, and per run the amplitude [deg], its metrics and its brake
    effort.

    Parameters
    ----------
    base_amplitude : float
        A [deg]: the handwheel angle at 0.3 g in the slowly increasing steer.
    amplitudes : tuple of float
        The handwheel amplitude of each run [deg].
    results : tuple of SineWithDwellMetrics
        The metrics of each run.
    """

    base_amplitude: float
    amplitudes: tuple[float, ...]
    results: tuple[SineWithDwellMetrics, ...]
    brake_efforts: tuple[float, ...] = ()
    """Per run, ∫ Σ_wheels p_brake dt [bar s] (:func:`brake_effort`); empty for a plant
    without brake pressures."""

    def responsive_required(self, amplitude: float) -> bool:
        """Whether the responsiveness criterion (the lateral displacement) applies at ``amplitude``.

        Parameters
        ----------
        amplitude : float
            A run's handwheel amplitude [deg] (the criterion applies from 5 A).
        """
        return amplitude >= RESPONSIVENESS_FROM * self.base_amplitude - 1e-9

    @property
    def stable(self) -> bool:
        """Every run meets both yaw-rate ratio limits."""
        return all(r.stable for r in self.results)

    @property
    def responsive(self) -> bool:
        """Every run from 5 A on displaces the car by at least 1.83 m at BOS + 1.07 s."""
        return all(r.responsive() for a, r in zip(self.amplitudes, self.results, strict=True)
                   if self.responsive_required(a))

    @property
    def passed(self) -> bool:
        return self.stable and self.responsive

    def worst(self) -> dict[str, float]:
        """Largest ratios, smallest displacement where it is required."""
        required = [r.lateral_displacement for a, r in zip(self.amplitudes, self.results,
                                                           strict=True)
                    if self.responsive_required(a)]
        return {"ratio_at_1_00": max(r.ratio_at_1_00 for r in self.results),
                "ratio_at_1_75": max(r.ratio_at_1_75 for r in self.results),
                "lateral_displacement": min(required) if required else float("nan")}

    def to_pandas(self):
        """One row per amplitude: ratios, displacement, and the verdicts."""
        import pandas as pd

        return pd.DataFrame([{
            "amplitude_deg": a, "ratio_at_1_00": r.ratio_at_1_00,
            "ratio_at_1_75": r.ratio_at_1_75, "lateral_displacement": r.lateral_displacement,
            "stable": r.stable,
            "responsive": r.responsive() if self.responsive_required(a) else None,
        } for a, r in zip(self.amplitudes, self.results, strict=True)])


def sine_with_dwell_series(
    plant: Plant, vehicle: VehicleParams,
    make_controllers: Callable[[], Mapping] | None = None, *,
    base: float | None = None, direction: int = 1, amplitudes=None, progress: bool = False,
    mu: float | None = None, plant_dt: float = 1e-3, integrator: str = "rk4",
) -> SeriesResult:
    """The FMVSS 126 series on ``plant``; ``make_controllers()`` gives each run its controllers.

    ``base``: A [deg] (default measured on ``plant`` without controllers, on the plant's
    default road); ``direction``: +1 left first, −1 right first; ``amplitudes``: override the
    series (e.g. a quick subset); ``mu``: road friction of the sine-with-dwell runs;
    ``plant_dt`` [s] and ``integrator``: every run's plant step and integrator.

    Parameters
    ----------
    plant : Plant
        The vehicle plant (with its actuators).
    vehicle : VehicleParams
        Its parameters (the steering ratio).
    make_controllers : callable, optional
        Returns fresh controllers (a mapping by name) for each run; none: the car without ESC.
    base : float, optional
        A [deg].
    direction : int
        +1 left first, −1 right first.
    amplitudes : sequence of float, optional
        The handwheel amplitudes [deg] to run instead of the standard's series.
    progress : bool
        Show a progress bar over the runs.
    mu : float, optional
        Road friction of the sine-with-dwell runs [-].
    plant_dt : float
        The plant step [s].
    integrator : str
        The plant's integrator.
    """
    if direction not in (1, -1):
        raise ValueError(f"direction must be +1 (left first) or -1 (right first); got "
                         f"{direction!r}")
    a = (base_amplitude(plant, vehicle, plant_dt=plant_dt, integrator=integrator)
         if base is None else float(base))
    series = tuple(fmvss126_amplitudes(a) if amplitudes is None else amplitudes)
    bar = ProgressBar(len(series), progress, "sine with dwell", "runs")
    results, efforts = [], []
    with batch_of(len(series)):  # one plant and loop for every run: a compile pays off
        for done, amplitude in enumerate(series, start=1):
            controllers = None if make_controllers is None else make_controllers()
            metrics, run = sine_with_dwell_run(plant, vehicle, direction * amplitude,
                                               controllers, mu=mu, plant_dt=plant_dt,
                                               integrator=integrator)
            results.append(metrics)
            efforts.append(brake_effort(run))
            bar.update(done)
    bar.close()
    has_brakes = any(corner_of(name, "brake_pressure") for name in plant.output_names)
    return SeriesResult(a, series, tuple(results), tuple(efforts) if has_brakes else ())


def brake_effort(run: SimResult) -> float:
    """∫ Σ_wheels p_brake dt [bar s] of a run with ``brake_pressure_<wheel>`` signals (0 for
    a run without): what an ESC spends on its intervention.

    Parameters
    ----------
    run : SimResult
        The run.
    """
    names = [name for name in corner_signal_names("brake_pressure") if name in run.signal_names]
    if not names:
        return 0.0
    total = np.sum([run[name] for name in names], axis=0) / PASCAL_PER_BAR
    return float(np.sum(total) * float(np.mean(np.diff(run.time))))
