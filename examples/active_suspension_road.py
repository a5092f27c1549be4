"""Active and semi-active suspension on the quarter car: the transmissibility of each
controller, and the comfort–road-holding trade-off over a sweep of the H2 (LQR) weights, each
checked on the nonlinear plant over ISO 8608 class C at 72 km/h. Saves two PNGs and prints a
table of W_k RMS, RMS travel and dynamic tyre load (predicted by the linear design where it
exists, measured on the nonlinear plant).

Run:  python examples/active_suspension_road.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse

import control
import numpy as np
from matplotlib.figure import Figure

from controllers.ride.h2_suspension import DEFAULT_WEIGHTS, h2_suspension
from controllers.ride.hook_damping import groundhook, skyhook
from linear_models.road_noise import (
    iso8608_velocity_intensity,
    quarter_car_road_velocity,
    stationary_rms,
    wk_weighting,
)
from vdc import simulate
from vdc.maneuvers.roads import iso8608_profile, wheel_road_inputs
from vdc.metrics import rms, weighted_rms_acceleration
from vdc.params import QuarterCarParams
from vdc.plants import QuarterCar
from vdc.plots.figures import save_figures

SPEED = 20.0  # [m/s]
ROAD_CLASS = "C"
CHANNELS = (("body_acceleration", "body acceleration / road [(m/s²)/m]"),
            ("suspension_travel", "suspension travel / road [m/m]"),
            ("dynamic_tire_force", "dynamic tyre force / road [N/m]"))


def hook_loop(params: QuarterCarParams, sky: float, ground: float, relative: float):
    """The closed loop of an active hook law, u = −c_sky ż_s + c_gnd ż_u + (c_s − c_rel) v,
    on the road-velocity model (linear: a state feedback on the velocities)."""
    model = quarter_car_road_velocity(params)
    gain = np.array([[0.0, 0.0, sky - (params.damping - relative),
                      -ground + (params.damping - relative)]])
    return _closed(model, gain)


def _closed(model, gain):
    a, b = np.asarray(model.A), np.asarray(model.B)
    c, d = np.asarray(model.C), np.asarray(model.D)
    return control.ss(a - b[:, [1]] @ gain, b[:, [0]], np.vstack([c - d[:, [1]] @ gain, -gain]),
                      np.zeros((c.shape[0] + 1, 1)), inputs=["road_velocity"],
                      outputs=[*model.output_labels, "actuator_force"])


def linear_loops(params: QuarterCarParams) -> dict:
    """Closed loops (road velocity in) of the controllers that are linear."""
    return {
        "passive": hook_loop(params, params.damping, params.damping, 0.0),
        "skyhook (active)": hook_loop(params, 2500.0, 0.0, 300.0),
        "groundhook (active)": hook_loop(params, 0.0, 500.0, 2000.0),
        "H2": h2_suspension(params).closed_loop(),
        "H2, W_k comfort": h2_suspension(params, comfort="wk").closed_loop(),
    }


def transmissibility_figure(loops: dict, frequencies: np.ndarray) -> Figure:
    """|output / road displacement| = |output / road velocity| · ω of each closed loop."""
    figure = Figure(figsize=(14, 4.5), layout="constrained")
    axes = figure.subplots(1, 3)
    omega = 2 * np.pi * frequencies
    for name, loop in loops.items():
        for axis, (output, label) in zip(axes, CHANNELS, strict=True):
            response = control.frequency_response(loop[output, "road_velocity"], omega)
            axis.loglog(frequencies, np.ravel(response.magnitude) * omega, label=name)
            axis.set_title(label.split(" [")[0])
            axis.set_ylabel(label)
    for axis in axes:
        axis.set_xlabel("frequency [Hz]")
        axis.grid(True, which="both", alpha=0.3)
    axes[0].legend(fontsize="small")
    figure.suptitle("Quarter car: transmissibility of each controller (linear loops)")
    return figure


def tradeoff(params: QuarterCarParams, weights: np.ndarray) -> list[tuple[float, float]]:
    """(W_k RMS, dynamic tyre load ratio) predicted for the H2 design at each tyre weight."""
    static = (params.sprung_mass + params.unsprung_mass) * 9.81
    points = []
    for weight in weights:
        design = h2_suspension(params, weights={**DEFAULT_WEIGHTS, "tire_deflection": weight})
        values = design.predicted_rms(ROAD_CLASS, SPEED)
        points.append((values["body_acceleration_wk"], values["dynamic_tire_force"] / static))
    return points


def _predicted(loop, static: float) -> tuple[float, float, float]:
    intensity = iso8608_velocity_intensity(ROAD_CLASS, SPEED)
    values = stationary_rms(wk_weighting(loop) if "body_acceleration_wk" not in
                            loop.output_labels else loop, {"road_velocity": intensity})
    return (values["body_acceleration_wk"], values["suspension_travel"],
            values["dynamic_tire_force"] / static)


def measured(params: QuarterCarParams, duration: float) -> dict:
    """Each controller on the nonlinear quarter car over one class C road (seed 3)."""
    road = iso8608_profile(ROAD_CLASS, length=SPEED * duration + 100.0, seed=3)
    inputs = wheel_road_inputs(road, SPEED, 0.0, corners=("",))
    plant = QuarterCar(params=params)
    static = (params.sprung_mass + params.unsprung_mass) * 9.81
    controllers = {
        "passive": {},
        "skyhook (active)": {"c": skyhook(passive_damping=params.damping)},
        "skyhook (semi-active)": {"c": skyhook(mode="continuous", damper_bandwidth=30.0,
                                               passive_damping=params.damping)},
        "skyhook (on/off)": {"c": skyhook(mode="on_off", damper_bandwidth=30.0,
                                          passive_damping=params.damping)},
        "groundhook (active)": {"c": groundhook(passive_damping=params.damping)},
        "H2": h2_suspension(params).controllers(),
        "H2, W_k comfort": h2_suspension(params, comfort="wk").controllers(dt=0.0005),
    }
    results = {}
    for name, chosen in controllers.items():
        step = 0.0005 if "W_k" in name else 0.001
        run = simulate(plant, chosen or None, inputs, duration, plant_dt=step)
        settled = run.time >= 5.0
        results[name] = (weighted_rms_acceleration(run.time, run["body_acceleration"]),
                         rms(run["suspension_travel"][settled]),
                         rms(run["dynamic_tire_force"][settled]) / static)
    return results


def tradeoff_figure(points, loops, results, static: float) -> Figure:
    figure = Figure(figsize=(8, 6), layout="constrained")
    axis = figure.subplots()
    wk, load = zip(*points, strict=True)
    axis.plot(load, wk, "-", color="C0", label="H2, sweep of the tyre-deflection weight "
                                                "(predicted)")
    for index, (name, loop) in enumerate(loops.items()):
        comfort, _, holding = _predicted(loop, static)
        axis.plot(holding, comfort, "o", color=f"C{index + 1}", label=f"{name} (predicted)")
        if name in results:
            axis.plot(results[name][2], results[name][0], "x", color=f"C{index + 1}",
                      markersize=9, label=f"{name} (nonlinear plant)")
    for name in ("skyhook (semi-active)", "skyhook (on/off)"):
        axis.plot(results[name][2], results[name][0], "s", markersize=7,
                  label=f"{name} (nonlinear plant)")
    axis.set_xlabel("road holding: RMS dynamic tyre load / static load, less is better [-]")
    axis.set_ylabel("comfort: W_k-weighted RMS body acceleration, less is better [m/s²]")
    axis.set_title(f"Comfort against road holding, ISO 8608 class {ROAD_CLASS} at "
                   f"{SPEED * 3.6:.0f} km/h")
    axis.grid(True, alpha=0.3)
    axis.legend(fontsize="x-small")
    return figure


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out")
    parser.add_argument("--quick", action="store_true", help="shorter road, fewer points")
    arguments = parser.parse_args()
    params = QuarterCarParams()
    static = (params.sprung_mass + params.unsprung_mass) * 9.81
    loops = linear_loops(params)
    weights = np.logspace(3, 6, 8 if arguments.quick else 25)
    results = measured(params, 20.0 if arguments.quick else 60.0)
    paths = save_figures({
        "suspension_transmissibility_controllers.png": transmissibility_figure(
            loops, np.logspace(-1, 1.7, 300)),
        "suspension_tradeoff.png": tradeoff_figure(tradeoff(params, weights), loops, results,
                                                   static),
    }, arguments.out)
    print(f"{'controller':24s} {'W_k RMS':>9s} {'predicted':>9s} {'travel':>8s} "
          f"{'tyre load':>9s}")
    for name, (comfort, travel, holding) in results.items():
        predicted = f"{_predicted(loops[name], static)[0]:9.3f}" if name in loops else " " * 9
        print(f"{name:24s} {comfort:9.3f} {predicted} {travel * 1000:6.1f}mm {holding:9.3f}")
    for path in paths:
        print(path)


if __name__ == "__main__":
    main()
