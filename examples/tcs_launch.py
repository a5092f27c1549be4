"""TCS launch on split μ (0.2 left / 0.9 right, front drive): with and without traction
control. Prints the mean acceleration and saves speed, wheel speeds, slip and torques.

Run:  python examples/tcs_launch.py --out out/
"""

from __future__ import annotations

import argparse

from matplotlib.figure import Figure

from controllers.slip.tcs import TractionControl
from vdc import simulate
from vdc.conventions import traction_slip
from vdc.maneuvers import maneuver
from vdc.plants import PlanarVehicle
from vdc.plots.figures import label_time_axes, save_figures


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder")
    parser.add_argument("--quick", action="store_true", help="a shorter launch (tests)")
    arguments = parser.parse_args(argv)
    car = PlanarVehicle()
    test = maneuver("split_mu_launch", drive_torque=2000.0, mu_left=0.2, mu_right=0.9,
                    duration=2.0 if arguments.quick else 5.0)
    runs = {"no TCS": simulate(car, None, test, integrator="cvodes"),
            "TCS": simulate(car, [TractionControl(vehicle=car.vehicle)], test,
                            integrator="cvodes")}
    fig = Figure(figsize=(12, 8), layout="constrained")
    axes = fig.subplots(2, 2)
    radius = car.vehicle.wheel_radius
    for label, run in runs.items():
        axes[0, 0].plot(run.time, run["vx"] * 3.6, label=label)
        for wheel, style in (("fl", "-"), ("fr", "--")):
            slip = traction_slip(run[f"wheel_speed_{wheel}"], radius, run["vx"])
            axes[1, 0].plot(run.time, slip, style, label=f"{label} {wheel}")
            axes[0, 1].plot(run.time, run[f"wheel_speed_{wheel}"] * radius * 3.6, style,
                            label=f"{label} {wheel}")
        acceleration = (run["vx"][-1] - run["vx"][0]) / run.time[-1]
        print(f"{label:>7}: {run['vx'][-1] * 3.6:5.1f} km/h after {run.time[-1]:.1f} s, "
              f"mean acceleration {acceleration:.2f} m/s²")
    tcs = runs["TCS"]
    for name in ("drive_torque_fl", "brake_torque_fl", "brake_torque_fr"):
        axes[1, 1].plot(tcs.time, tcs[name], label=name)
    label_time_axes(axes, ["speed [km/h]", "ωR [km/h]", "traction slip [-]", "torque [N m]"],
                    ["vehicle speed", "wheel circumferential speed", "traction slip, front",
                     "TCS torques"])
    axes[1, 0].set_ylim(-0.1, 1.05)
    fig.suptitle("Launch on split μ (0.2 left / 0.9 right), front drive")
    for path in save_figures({"tcs_launch.png": fig}, arguments.out):
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
