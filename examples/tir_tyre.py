"""A tyre property file on the car: what a .tir tyre is (slip stiffness, friction, trail and
radii over load) and what it does to the midsize sedan (understeer gradient and the ISO 7401
step steer at 80 km/h), against the lecture's Magic Formula. Writes the file's standard figures.

Run:  python examples/tir_tyre.py [--tir FILE] --out out/   (--quick: three loads)
"""

from __future__ import annotations

import argparse

import numpy as np
import pandas as pd

from vdc import cornering, simulate
from vdc.maneuvers import maneuver
from vdc.metrics import step_response_metrics
from vdc.params import preset
from vdc.plants import PlanarVehicle
from vdc.plots.tir_file import write_tir_figures
from vdc.tires import MagicFormula, load_tir

LOAD_FACTORS = (0.5, 0.75, 1.0, 1.25, 1.5)
"""Loads of the table, as multiples of the file's nominal load [-]."""
QUICK_LOAD_FACTORS = (0.5, 1.0, 1.5)
"""The loads of ``--quick``."""
SMALL_SLIP_ANGLE = np.radians(1.0)
"""Slip angle at which the pneumatic trail is read [rad]."""


def tyre_table(tire, load_factors=LOAD_FACTORS) -> pd.DataFrame:
    """Slip stiffnesses, peak friction, trail and radii of the tyre at several loads."""
    kappa = np.linspace(-1.0, 1.0, 2001)
    alpha = np.radians(np.linspace(-15.0, 15.0, 1501))
    rows = []
    for load in tire.coefficients["FNOMIN"] * np.array(load_factors):
        stiffness_kappa, stiffness_alpha = tire.slip_stiffness(load)
        longitudinal = tire.evaluate(kappa, 0.0 * kappa, load)
        lateral = tire.evaluate(0.0 * alpha, alpha, load)
        small = tire.evaluate(0.0, SMALL_SLIP_ANGLE, load)
        rows.append({
            "Fz [N]": load,
            "C_kappa [kN]": stiffness_kappa / 1e3,
            "C_alpha [kN/rad]": stiffness_alpha / 1e3,
            "peak Fx/Fz [-]": np.max(np.abs(longitudinal["Fx"])) / load,
            "peak Fy/Fz [-]": np.max(np.abs(lateral["Fy"])) / load,
            "trail at 1 deg [mm]": 1e3 * small["t"] if tire.has_moments else np.nan,
            "Re [mm]": 1e3 * small["Re"] if "Re" in small else np.nan,
            "Rl [mm]": 1e3 * small["Rl"] if "Rl" in small else np.nan,
        })
    return pd.DataFrame(rows)


def on_the_car(tires: dict) -> pd.DataFrame:
    """Understeer gradient (small-slip bicycle of each tyre) and the step steer at 80 km/h."""
    test = maneuver("step_steer", speed_kph=80.0, amplitude_deg=25.0)
    rows = []
    for name, tire in tires.items():
        car = PlanarVehicle(vehicle=preset("midsize_sedan"), tire=tire,
                            cornering_stiffness="tires")  # the file's own stiffness
        run = simulate(car, None, test)
        step = step_response_metrics(run)
        rows.append({
            "tyre": name,
            "understeer gradient [deg/g]":
                cornering.understeer_gradient_deg_per_g(car.bicycle_parameters()),
            "steady yaw rate [deg/s]": np.degrees(step.steady_state),
            "steady a_y [m/s^2]": run["lateral_acceleration"][-1],
            "yaw-rate response time [s]": step.response_time,
            "yaw-rate overshoot [%]": 100 * step.overshoot,
        })
    return pd.DataFrame(rows)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--tir", default="MagicFormula61_Parameters",
                        help="a .tir file, or the name of a shipped one")
    parser.add_argument("--out", default="out", help="output folder")
    parser.add_argument("--quick", action="store_true", help="three loads in the table")
    arguments = parser.parse_args()
    tire = load_tir(arguments.tir)
    pd.set_option("display.width", 140)
    print(f"{tire.coefficients.source} (MF {tire.version}, fitted as a "
          f"{tire.coefficients.tyre_side} tyre)")
    factors = QUICK_LOAD_FACTORS if arguments.quick else LOAD_FACTORS
    print(tyre_table(tire, factors).round(3).to_string(index=False))
    print()
    print(on_the_car({"lecture Magic Formula": MagicFormula(),
                      f"MF {tire.version} (.tir)": tire}).round(3).to_string(index=False))
    for path in write_tir_figures(tire, arguments.out):
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
