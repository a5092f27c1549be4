"""Run an assembled scenario: simulate (one run, or the FMVSS 126 series), then measure."""

from __future__ import annotations

import math
from collections.abc import Mapping

from vdc.conventions import WHEELS
from vdc.errors import MetricError
from vdc.maneuvers.fmvss126 import base_amplitude, sine_with_dwell_series, sine_with_dwell_test
from vdc.scenarios.assembly import Assembled, level_road_plant
from vdc.scenarios.measures import RunContext, get_measure
from vdc.scenarios.metric import Check, Metric
from vdc.scenarios.result import ScenarioResult
from vdc.simulation.loop import Standstill, simulate
from vdc.simulation.results import LimitLine
from vdc.tires.peak_slip import kept_peak_slip

__all__ = ["run_assembled"]


def _series(scenario: Assembled, progress: bool):
    """The FMVSS 126 series, and its run at the largest amplitude kept for the figures."""
    spec, options = scenario.spec, scenario.spec.maneuver.settings
    mu = next(iter(spec.road_mu.values())) if spec.road_mu else None
    direction = options.get("direction", 1)
    amplitudes = options.get("amplitudes_deg") or None
    base = None  # measured on the scenario's plant
    if spec.road_profile is not None:  # A on the level test surface
        base = base_amplitude(level_road_plant(spec), scenario.parameters,
                              plant_dt=spec.plant_step, integrator=spec.integrator)
    result = sine_with_dwell_series(
        scenario.plant, scenario.parameters, scenario.make_controllers, base=base,
        direction=direction, amplitudes=amplitudes, progress=progress, mu=mu,
        plant_dt=spec.plant_step, integrator=spec.integrator)
    test = sine_with_dwell_test(scenario.parameters,
                                direction * result.amplitudes[-1], mu=mu)
    controllers = scenario.make_controllers()
    run = simulate(scenario.plant, controllers, test, plant_dt=spec.plant_step,
                   integrator=spec.integrator)
    return run, test, controllers, result


def run_assembled(scenario: Assembled, progress: bool = False) -> ScenarioResult:
    """Simulate ``scenario`` and compute its metrics and requirement checks.

    A metric that comes out NaN or infinite stays in the result as it is: the comparison with a
    baseline fails on it, and a requirement on it fails. A metric that cannot judge the run (a
    car that did not stop, a run cut before the steer: a ``MetricError``) is NaN with its
    reason, and the scenario fails; the other metrics are kept.

    Parameters
    ----------
    scenario : Assembled
        The scenario.
    progress : bool
        A progress bar.
    """
    spec = scenario.spec
    series = None
    if scenario.maneuver is None:
        run, test, controllers, series = _series(scenario, progress)
    else:
        test, controllers = scenario.maneuver, scenario.make_controllers()
        run = simulate(scenario.plant, controllers, test, t_final=spec.duration,
                       plant_dt=spec.plant_step, integrator=spec.integrator,
                       stop=[Standstill("speed")] if spec.stop_at_standstill else (),
                       progress=progress)
    context = RunContext(run, test, scenario.plant, scenario.vehicle_plant,
                         scenario.parameters, scenario.tire, controllers, series)
    metrics, checks, limits = {}, [], {}
    for item in spec.metrics:
        measure = get_measure(item.compute)
        try:
            value, reason = float(measure.function(context, **item.options)), ""
        except MetricError as error:  # reported as such; the other metrics still count
            value, reason = math.nan, str(error)
        metrics[item.name] = Metric(value, measure.unit_for(item.options),
                                    item.tolerance or measure.tolerance, measure.description,
                                    reason)
        for relation, limit in (("<=", item.at_most), (">=", item.at_least)):
            if limit is None:
                continue
            checks.append(Check(item.name, value, relation, limit))
            if measure.limit_drawn:
                lines = limits.setdefault(item.options["signal"], [])
                applies = measure.applies(run, item.options)
                condition = measure.condition(item.options)
                lines.append(LimitLine(f"{item.name} {relation}", limit, applies, condition))
                if measure.limit_drawn == "abs":  # "_": one legend entry for both
                    lines.append(LimitLine(f"_{item.name}", -limit, applies, condition))
    return ScenarioResult(spec.name, metrics, checks, {"run": run}, spec.figure_signals,
                          spec.description, spec.source, series, limits, test,
                          _figure_options(scenario, test))


def _figure_options(scenario: Assembled, test) -> dict:
    """The wheel radius, and each wheel's road friction and its tyre's peak braking slip there
    (at the wheel's static load), for the standard braking figure; empty for a plant without
    wheels."""
    vehicle = getattr(scenario.vehicle_plant, "vehicle", None)
    tire = getattr(scenario.vehicle_plant, "tire", None)
    if vehicle is None or tire is None:
        return {}
    friction = test.road_friction
    by_wheel = dict(friction) if isinstance(friction, Mapping) else dict.fromkeys(WHEELS,
                                                                                  friction)
    mu = {w: float(v) for w, v in by_wheel.items() if v is not None and not callable(v)}
    if not mu:
        mu = dict.fromkeys(WHEELS, 1.0)
    axle = {"f": (tire, vehicle.static_load_front / 2),
            "r": (getattr(scenario.vehicle_plant, "rear_tire", None) or tire,
                  vehicle.static_load_rear / 2)}
    slip = {w: float(kept_peak_slip(*axle.get(w[:1], axle["f"]), value).braking_slip)
            for w, value in mu.items()}  # kept: a sweep's runs share their tyres
    return {"wheel_radius": vehicle.wheel_radius, "peak_slip": slip, "road_mu": mu}
