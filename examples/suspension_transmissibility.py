"""Ride analysis: quarter-car transmissibility (body acceleration, suspension travel and tyre
deflection per unit road displacement) for three damper settings, and the full car's heave,
roll, pitch and wheel-hop modes with their transmissibilities. Saves two PNGs and prints the
full-car mode table.

Run:  python examples/suspension_transmissibility.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse
import dataclasses
from pathlib import Path

import control
import numpy as np
from matplotlib.figure import Figure

import linear_models as lm
from vdc.conventions import WHEELS
from vdc.params import FullCarParams, QuarterCarParams, preset
from vdc.plots.figures import save_figures

DAMPING_FACTORS = (0.5, 1.0, 2.0)
QUARTER_CHANNELS = (
    ("body_acceleration", "body acceleration / road [(m/s²)/m]"),
    ("suspension_travel", "suspension travel / road [m/m]"),
    ("tire_deflection", "tyre deflection / road [m/m]"),
)
# Road patterns that excite one full-car motion: sign of each wheel's road input.
FULL_CAR_PATTERNS = {
    "heave": ({"fl": 1, "fr": 1, "rl": 1, "rr": 1}, "heave_acceleration", "[(m/s²)/m]"),
    "roll": ({"fl": 1, "fr": -1, "rl": 1, "rr": -1}, "roll_acceleration", "[(rad/s²)/m]"),
    "pitch": ({"fl": -1, "fr": -1, "rl": 1, "rr": 1}, "pitch_acceleration", "[(rad/s²)/m]"),
}


def _magnitude(model: control.StateSpace, output: str, input_: str, omega: np.ndarray):
    return np.ravel(control.frequency_response(model[output, input_], omega).magnitude)


def quarter_car_figure(params: QuarterCarParams, frequencies_hz: np.ndarray) -> Figure:
    """Transmissibilities of the quarter car for soft, nominal and hard damping."""
    figure = Figure(figsize=(13, 4.5), layout="constrained")
    axes = figure.subplots(1, 3)
    omega = 2 * np.pi * frequencies_hz
    for factor in DAMPING_FACTORS:
        model = lm.quarter_car(dataclasses.replace(params, damping=factor * params.damping))
        for axis, (output, label) in zip(axes, QUARTER_CHANNELS, strict=True):
            axis.loglog(frequencies_hz, _magnitude(model, output, "road_displacement", omega),
                        label=f"c_s × {factor:g}")
            axis.set_title(label.split(" [")[0])
            axis.set_ylabel(label)
    for axis in axes:
        for frequency, name in ((params.body_frequency, "body"),
                                (params.wheel_hop_frequency, "wheel hop")):
            axis.axvline(frequency, color="grey", linestyle=":", linewidth=0.8)
            axis.annotate(name, (frequency, 0.02), xycoords=("data", "axes fraction"),
                          rotation=90, fontsize=8, color="grey")
        axis.set_xlabel("frequency [Hz]")
        axis.grid(True, which="both", alpha=0.3)
    axes[0].legend()
    figure.suptitle("Quarter car: road displacement input")
    return figure


def full_car_modes(model: control.StateSpace, params: FullCarParams) -> list[dict]:
    """Natural frequency, damping ratio and dominant coordinate of each full-car mode.

    A mode is named after the generalised coordinate with the largest share of its kinetic
    energy, |v_i|² M_ii, where v is the position part of the eigenvector; a wheel mode after
    its axle and whether the two wheels move together (hop) or against each other (tramp).
    """
    vehicle = params.vehicle
    corner_masses = [params.front.unsprung_mass] * 2 + [params.rear.unsprung_mass] * 2
    masses = np.array([vehicle.sprung_mass, vehicle.roll_inertia, vehicle.pitch_inertia,
                       *corner_masses])
    coordinates = list(model.state_labels[: len(masses)])
    eigenvalues, eigenvectors = np.linalg.eig(np.asarray(model.A))
    modes = []
    for eigenvalue, vector in zip(eigenvalues, eigenvectors.T, strict=True):
        if eigenvalue.imag <= 0:  # one of each conjugate pair (all modes are underdamped)
            continue
        energy = np.abs(vector[: len(masses)]) ** 2 * masses
        name = coordinates[int(np.argmax(energy))]
        if name.startswith("wheel_displacement_"):
            name = _wheel_mode_name(dict(zip(coordinates, vector, strict=False)),
                                    dict(zip(coordinates, energy, strict=True)))
        modes.append({
            "mode": name,
            "frequency_hz": abs(eigenvalue) / (2 * np.pi),
            "damping_ratio": -eigenvalue.real / abs(eigenvalue),
        })
    return sorted(modes, key=lambda mode: mode["frequency_hz"])


def _wheel_mode_name(shape: dict[str, complex], energy: dict[str, float]) -> str:
    def axle_energy(left: str, right: str) -> float:
        return energy[f"wheel_displacement_{left}"] + energy[f"wheel_displacement_{right}"]

    front = axle_energy("fl", "fr") > axle_energy("rl", "rr")
    left, right = (f"wheel_displacement_{w}" for w in (("fl", "fr") if front else ("rl", "rr")))
    together = (shape[left] * np.conj(shape[right])).real > 0
    return f"{'front' if front else 'rear'} {'wheel hop' if together else 'axle tramp'}"


def full_car_figure(params: FullCarParams, frequencies_hz: np.ndarray) -> Figure:
    """Full-car body transmissibilities for heave, roll and pitch road patterns, and modes."""
    model = lm.full_car(params)
    figure = Figure(figsize=(13, 4.5), layout="constrained")
    response_axis, mode_axis = figure.subplots(1, 2)
    omega = 2 * np.pi * frequencies_hz
    for motion, (signs, output, unit) in FULL_CAR_PATTERNS.items():
        total = sum(
            signs[wheel] * np.ravel(control.frequency_response(
                model[output, f"road_displacement_{wheel}"], omega).complex)
            for wheel in WHEELS
        )
        response_axis.loglog(frequencies_hz, np.abs(total), label=f"{motion} {unit}")
    response_axis.set_title("full car: body response to heave/roll/pitch road patterns")
    response_axis.set_xlabel("frequency [Hz]")
    response_axis.set_ylabel("body acceleration / road [(m/s²)/m, (rad/s²)/m]")
    response_axis.grid(True, which="both", alpha=0.3)
    response_axis.legend()
    modes = full_car_modes(model, params)
    labels = [mode["mode"].replace("_angle", "") for mode in modes]
    bars = mode_axis.bar(labels, [mode["frequency_hz"] for mode in modes])
    for bar, mode in zip(bars, modes, strict=True):
        mode_axis.annotate(f"ζ={mode['damping_ratio']:.2f}", (bar.get_x() + bar.get_width() / 2,
                           bar.get_height()), ha="center", va="bottom", fontsize=8)
    mode_axis.set_ylabel("natural frequency [Hz]")
    mode_axis.set_title("full-car modes (dominant coordinate, damping ratio)")
    mode_axis.tick_params(axis="x", rotation=30)
    return figure


def mode_table(params: FullCarParams) -> str:
    """The full-car modes as a text table."""
    rows = [f"{'mode':<22}{'f [Hz]':>8}{'zeta':>8}"]
    for mode in full_car_modes(lm.full_car(params), params):
        rows.append(f"{mode['mode']:<22}{mode['frequency_hz']:>8.2f}{mode['damping_ratio']:>8.3f}")
    return "\n".join(rows)


def main(argv: list[str] | None = None) -> list[Path]:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder")
    parser.add_argument("--quick", action="store_true", help="fewer points (for tests)")
    arguments = parser.parse_args(argv)
    frequencies = np.geomspace(0.1, 50.0, 40 if arguments.quick else 500)
    full = preset("passenger_full_car")
    figures = {
        "quarter_car_transmissibility.png": quarter_car_figure(
            preset("passenger_quarter_car"), frequencies),
        "full_car_modes.png": full_car_figure(full, frequencies),
    }
    paths = save_figures(figures, arguments.out, dpi=110)
    print(mode_table(full))
    for path in paths:
        print(f"wrote {path}")
    return paths


if __name__ == "__main__":
    main()
