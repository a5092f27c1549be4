"""Benchmark: loops closed on sensors and estimates, fused, against the same on ideal
measurements, fused.

**ABS.** 
``series(HydraulicBrake(), PlanarVehicle())`` (Magic Formula, 0.5 ms RK4, as the sensor
scenarios run) braking from 80 km/h on μ = 0.6 to standstill, every run compiled, its
controllers built anew (as each run of a sweep builds them):

- **ideal, fused**: the rule-based ABS at 500 Hz reading the plant's true v_x, wheel speeds
  and pressures;
- **on sensors, fused**: wheel-speed sensors (48 teeth, pitch errors), IMU and pressure
  sensors with their noise, the speed estimate and the same ABS on them
  (:func:`controllers.estimation.measured_abs.abs_on_measurements`), in one generated function
  with the plant (issue 32, deliverable 2);
- **on sensors, numeric**: the same chain in Python, sample by sample, for information.

The two runs stop at different times (the estimate brakes a little differently), so each is
timed per simulated second; the medians of runs taken in turn. Target (issue 32): on sensors
fused within 1.5x of ideal fused.

**ESC.** The built-in scenario ``esc_lqr_wet_on_estimates`` (the FMVSS 126 series, 25 runs,
on μ = 0.5 with LQR ESC on every sensor and estimator: speed, side-slip EKF, wheel loads,
road friction) against the same series on the same road with LQR ESC on ideal measurements,
both fused (``fused="auto"``), each scenario run whole (assembly, runs, metrics), medians of
series taken in turn. Target (issue 32): within 2x of the ideal series.

Run:  python benchmarks/bench_sensors.py [--repeats 7]
"""

from __future__ import annotations

import argparse
import copy

import numpy as np
from report import Row, print_rows
from timing import interleaved_medians

from controllers.estimation.measured_abs import abs_on_measurements
from controllers.slip.abs_rule import RuleBasedABS
from vdc import simulate
from vdc.compiled import compiler
from vdc.conventions import WHEELS
from vdc.maneuvers import Maneuver
from vdc.plants import HydraulicBrake, PlanarVehicle, series
from vdc.plants.actuators import BAR
from vdc.scenarios.collection import ScenarioTables, scenario_tables
from vdc.simulation import Standstill

PLANT_DT = 5e-4
SAMPLE = 0.002
"""[s] the sensors', the estimator's and both ABS's sample time."""
CAR = PlanarVehicle()
PLANT = series(HydraulicBrake(), CAR)
GROUP = "ABS on sensors, 80 km/h to standstill on mu 0.6, per simulated second"
ESC_GROUP = "ESC on estimates, FMVSS 126 series (25 runs) on mu 0.5, per series"
WET_SERIES = "esc_lqr_wet_on_estimates"


def _braking() -> Maneuver:
    signals = {f"brake_pressure_command_{w}": (
        lambda t: 150 * BAR * np.clip((t - 0.2) / 0.15, 0, 1)) for w in WHEELS}
    signals.update({f"mu_{w}": 0.6 for w in WHEELS})
    return Maneuver("pressure_braking", signals, 25.0, 80 / 3.6)


def measure(repeats: int = 7) -> list[Row]:
    """Rows of the ideal and the on-sensors stop, fused, and the numeric chain."""
    if compiler() is None:
        return [Row(GROUP, "no C compiler: skipped", float("nan"), "x")]
    test = _braking()
    chains = {
        "ideal": lambda: {"abs": RuleBasedABS(CAR.vehicle, dt=SAMPLE)},
        "sensors": lambda: abs_on_measurements(CAR.vehicle, seed=0, dt=SAMPLE),
    }

    def run(chain: str, fused: bool):
        return simulate(PLANT, chains[chain](), test, plant_dt=PLANT_DT, compiled=True,
                        fused=fused, stop=[Standstill()])

    simulated = {}
    for chain in chains:  # builds and compiles outside the timing
        result = run(chain, True)
        simulated[chain] = result.time[-1] + PLANT_DT
    medians = interleaved_medians({
        "ideal": lambda: run("ideal", True),
        "sensors": lambda: run("sensors", True),
        "numeric": lambda: run("sensors", False)}, repeats)
    per_second = {"ideal": medians["ideal"] / simulated["ideal"],
                  "sensors": medians["sensors"] / simulated["sensors"],
                  "numeric": medians["numeric"] / simulated["sensors"]}
    versus = "ideal measurements, fused, compiled"
    return [*_abs_rows(per_second, versus), *_esc_rows(repeats)]


def _ideal_wet_series():
    """The wet series' scenario with ESC on ideal measurements (the truth of v_x, β, v_y, the
    loads; μ assumed 1)."""
    tables = copy.deepcopy(scenario_tables(WET_SERIES).tables)
    tables["name"] = "esc_lqr_wet_ideal"
    tables["controllers"] = {"esc": {"type": "esc", "upper": "lqr",
                                     "allocation": "single_wheel"}}
    tables["figures"] = {"signals": ["yaw_rate", "side_slip"]}
    return ScenarioTables("esc_lqr_wet_ideal", tables, "bench_sensors", None).parse()


def _esc_rows(repeats: int) -> list[Row]:
    """The wet series on estimates against the same series on ideal measurements."""
    on_estimates = scenario_tables(WET_SERIES).parse()
    ideal = _ideal_wet_series()
    for scenario in (on_estimates, ideal):  # compiles outside the timing
        scenario.run()
    medians = interleaved_medians({"ideal": ideal.run, "estimates": on_estimates.run},
                                  max(3, repeats // 2))
    versus = "ideal measurements, fused"
    return [
        Row(ESC_GROUP, versus, medians["ideal"], "s"),
        Row(ESC_GROUP, "on sensors and estimates, fused", medians["estimates"], "s",
            ratio=medians["estimates"] / medians["ideal"], versus=versus, target=2.0),
    ]


def _abs_rows(per_second: dict, versus: str) -> list[Row]:
    return [
        Row(GROUP, versus, 1 / per_second["ideal"], "x real time"),
        Row(GROUP, "on sensors and the speed estimate, fused, compiled",
            1 / per_second["sensors"], "x real time",
            ratio=per_second["sensors"] / per_second["ideal"], versus=versus, target=1.5),
        Row(GROUP, "on sensors and the speed estimate, numeric (Python chain)",
            1 / per_second["numeric"], "x real time",
            ratio=per_second["numeric"] / per_second["ideal"], versus=versus),
    ]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=7)
    print_rows(measure(parser.parse_args().repeats))


if __name__ == "__main__":
    main()
