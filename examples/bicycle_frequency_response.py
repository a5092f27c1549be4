"""Bicycle-model frequency and step analysis: Bode of r/δ and a_y/δ at 40, 80 and 120 km/h,
step responses against the steady-state gains, and the poles against speed for an
understeering and an oversteering car (crossing into the right half plane at the critical
speed). Saves three PNGs and prints a table of the steady-state handling numbers.

Run:  python examples/bicycle_frequency_response.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse
from pathlib import Path

import control
import numpy as np
from matplotlib.figure import Figure

import linear_models as lm
from vdc import cornering
from vdc.params import VehicleParams, preset
from vdc.plots.figures import save_figures

SPEEDS_KPH = (40.0, 80.0, 120.0)
KPH = 1 / 3.6  # [m/s per km/h]
CHANNELS = (("yaw_rate", "r/δ [1/s]"), ("lateral_acceleration", "a_y/δ [m/s² per rad]"))


def bode_figure(car: VehicleParams, frequencies_hz: np.ndarray) -> Figure:
    """Magnitude and phase of r/δ_f and a_y/δ_f at each speed of SPEEDS_KPH."""
    figure = Figure(figsize=(11, 7), layout="constrained")
    axes = figure.subplots(2, 2, sharex=True)
    for speed_kph in SPEEDS_KPH:
        model = lm.bicycle(car, speed_kph * KPH)
        for column, (output, label) in enumerate(CHANNELS):
            response = control.frequency_response(
                model[output, "steer_front"], 2 * np.pi * frequencies_hz
            )
            magnitude = np.ravel(response.magnitude)
            phase = np.degrees(np.unwrap(np.ravel(response.phase)))
            axes[0, column].semilogx(frequencies_hz, 20 * np.log10(magnitude),
                                     label=f"{speed_kph:.0f} km/h")
            axes[1, column].semilogx(frequencies_hz, phase)
            axes[0, column].set_title(label)
    for column in range(2):
        axes[0, column].set_ylabel("magnitude [dB]")
        axes[1, column].set_ylabel("phase [deg]")
        axes[1, column].set_xlabel("frequency [Hz]")
        for row in range(2):
            axes[row, column].grid(True, which="both", alpha=0.3)
    axes[0, 0].legend()
    figure.suptitle("Bicycle model, front road-wheel steer input")
    return figure


def step_figure(car: VehicleParams, duration: float, samples: int) -> Figure:
    """Unit-step responses of r and a_y with their closed-form steady states dashed."""
    figure = Figure(figsize=(11, 4.5), layout="constrained")
    axes = figure.subplots(1, 2)
    time = np.linspace(0.0, duration, samples)
    steady_state = {"yaw_rate": cornering.yaw_rate_gain,
                    "lateral_acceleration": cornering.lateral_acceleration_gain}
    for speed_kph in SPEEDS_KPH:
        speed = speed_kph * KPH
        model = lm.bicycle(car, speed)
        for axis, (output, label) in zip(axes, CHANNELS, strict=True):
            response = control.step_response(model[output, "steer_front"], T=time)
            line, = axis.plot(time, np.ravel(response.outputs), label=f"{speed_kph:.0f} km/h")
            axis.axhline(steady_state[output](car, speed), color=line.get_color(),
                         linestyle="--", linewidth=0.8)
            axis.set_title(f"step response {label.split(' [')[0]}")
            axis.set_ylabel(label)
            axis.set_xlabel("time [s]")
    for axis in axes:
        axis.grid(True, alpha=0.3)
    axes[0].legend()
    return figure


def pole_figure(cars: dict[str, VehicleParams], speeds: np.ndarray) -> Figure:
    """Pole locations against speed, and the largest real part against speed."""
    figure = Figure(figsize=(11, 4.5), layout="constrained")
    locus, margin = figure.subplots(1, 2)
    for (label, car), marker in zip(cars.items(), ("o", "x"), strict=False):
        poles = np.array([np.linalg.eigvals(lm.bicycle(car, v).A) for v in speeds])
        scatter = locus.scatter(poles.real.ravel(), poles.imag.ravel(), s=10, label=label,
                                c=np.repeat(speeds / KPH, 2), cmap="viridis", marker=marker,
                                linewidths=0.6)
        margin.plot(speeds / KPH, poles.real.max(axis=1), label=label)
        critical = cornering.critical_speed(car)
        if np.isfinite(critical):
            margin.axvline(critical / KPH, color="red", linestyle="--", linewidth=0.8)
            margin.annotate(f"critical speed {critical / KPH:.0f} km/h",
                            (critical / KPH, 0.0), textcoords="offset points", xytext=(5, 10))
    figure.colorbar(scatter, ax=locus, label="speed [km/h]")
    locus.axvline(0.0, color="black", linewidth=0.8)
    locus.set_xlabel("real [1/s]")
    locus.set_ylabel("imaginary [rad/s]")
    locus.set_title("bicycle poles against speed")
    margin.axhline(0.0, color="black", linewidth=0.8)
    margin.set_xlabel("speed [km/h]")
    margin.set_ylabel("largest real part [1/s]")
    margin.set_title("stability margin")
    margin.set_ylim(-15.0, 2.0)
    for axis in (locus, margin):
        axis.grid(True, alpha=0.3)
        axis.legend()
    return figure


def handling_table(cars: dict[str, VehicleParams]) -> str:
    """The steady-state handling numbers of each car as a text table."""
    lines = [f"{'car':<18}{'K [deg/g]':>11}{'v_char [km/h]':>15}{'v_crit [km/h]':>15}"
             + "".join(f"{f'r/δ@{v:.0f}':>10}" for v in SPEEDS_KPH)]
    for label, car in cars.items():
        gains = []
        for speed_kph in SPEEDS_KPH:
            if speed_kph * KPH < cornering.critical_speed(car):
                gains.append(f"{cornering.yaw_rate_gain(car, speed_kph * KPH):>10.3f}")
            else:
                gains.append(f"{'unstable':>10}")
        lines.append(
            f"{label:<18}{cornering.understeer_gradient_deg_per_g(car):>11.3f}"
            f"{cornering.characteristic_speed(car) / KPH:>15.1f}"
            f"{cornering.critical_speed(car) / KPH:>15.1f}" + "".join(gains)
        )
    return "\n".join(lines)


def main(argv: list[str] | None = None) -> list[Path]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder")
    parser.add_argument("--quick", action="store_true", help="fewer points (for tests)")
    arguments = parser.parse_args(argv)
    points = 40 if arguments.quick else 400
    cars = {"midsize_sedan": preset("midsize_sedan"), "oversteer_sedan": preset("oversteer_sedan")}
    figures = {
        "bicycle_bode.png": bode_figure(cars["midsize_sedan"], np.geomspace(0.01, 10.0, points)),
        "bicycle_step.png": step_figure(cars["midsize_sedan"], 2.0, points),
        "bicycle_poles.png": pole_figure(cars, np.linspace(2.0, 200.0 * KPH, points)),
    }
    paths = save_figures(figures, arguments.out, dpi=110)
    print(handling_table(cars))
    for path in paths:
        print(f"wrote {path}")
    return paths


if __name__ == "__main__":
    main()
