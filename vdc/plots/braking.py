"""The standard braking figure: what an ABS engineer reads first.

Four panels against time: the vehicle speed with every wheel's circumferential speed ωR
(a wheel that locks drops away from the speed), each wheel's braking slip against its target
(the slip controller's published ``braking_slip_reference_<w>``, else the tyre's peak slip),
the brake pressure in bar (or the brake torque where the plant has no hydraulics), and the
deceleration with the mean fully developed deceleration (UN R13-H) where the run stops.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
from matplotlib.figure import Figure

from vdc.conventions import WHEELS
from vdc.errors import MetricError
from vdc.metrics.braking import mean_fully_developed_deceleration, speed_signal
from vdc.plots.axes import WHEEL_STYLES, draw_signal, draw_wheels, for_drawing, quantity_label

__all__ = ["braking_figure"]

KMH = 3.6
"""km/h per m/s."""
HANDBACK_SPEED = 12 / KMH
"""[m/s] the slip controllers' hand-back speed (their default ``min_speed``)."""
SLIP_MARGIN = 1.7
"""The slip panel reaches this factor above the largest slip of the regulated interval (the
legend sits in the rest)."""


def braking_figure(run, wheel_radius: float, *, peak_slip: float | Mapping | None = None,
                   road_mu: float | Mapping | None = None, title: str = "",
                   handback_speed: float = HANDBACK_SPEED) -> Figure:
    """Speed and ωR, slip against target, pressure, deceleration of a braking run.

    The slip panel is scaled to the regulated interval — from the brake's start while the
    vehicle is faster than ``handback_speed`` — so that the ABS cycling of a few percent is
    seen; the rest (below the hand-back speed the wheels may lock) is shaded, and a slip beyond
    the scale runs off the panel.

    Parameters
    ----------
    run : SimResult
        Of a vehicle with ``wheel_speed_<w>`` and ``braking_slip_<w>`` (PlanarVehicle).
    wheel_radius : float
        R [m], for the circumferential speeds ωR.
    peak_slip : float or mapping of str to float, optional
        The tyre's peak braking slip λ* [-], one for every wheel or each wheel's own (on a
        split road), drawn where no controller publishes a target.
    road_mu : float or mapping of str to float, optional
        The friction μ [-] that peak slip is for (named in the legend), likewise.
    title : str
        The figure's title.
    handback_speed : float
        [m/s] below which the slip controllers hand the brakes back to the driver.
    """
    try:
        mfdd = mean_fully_developed_deceleration(run)
    except MetricError:
        mfdd = None
    run = for_drawing(run)
    wheels = [w for w in WHEELS if f"wheel_speed_{w}" in run]
    figure = Figure(figsize=(12, 7.5), layout="constrained")
    (speeds, slips), (pressures, deceleration) = figure.subplots(2, 2, sharex=True)
    speed = speed_signal(run)
    draw_signal(speeds, run, speed, color="black", linewidth=2.0, label=f"{speed} (vehicle)")
    for wheel in wheels:
        speeds.plot(run.time, run[f"wheel_speed_{wheel}"] * wheel_radius * KMH,
                    linestyle=WHEEL_STYLES[wheel], linewidth=1.0, label=f"ωR {wheel}")
    speeds.set_ylabel("speed, ωR [km/h]")
    draw_wheels(slips, run, "braking_slip", wheels)
    references = [f"braking_slip_reference_{w}" for w in wheels]
    if any(name in run for name in references):
        for name in (n for n in references if n in run):
            draw_signal(slips, run, name, color="tab:red", linestyle="--", linewidth=0.8,
                        label="target" if name == references[0] else None)
    elif peak_slip is not None:
        _peak_slip_lines(slips, wheels, peak_slip, road_mu)
    peaks = () if peak_slip is None else _per_wheel(peak_slip, wheels).values()
    _regulated_interval(slips, run, wheels, speed, handback_speed, peaks)
    slips.set_ylabel(quantity_label("braking_slip", "braking slip λ"))
    if any(f"brake_pressure_{w}" in run for w in wheels):
        draw_wheels(pressures, run, "brake_pressure", wheels)
        pressures.set_ylabel(quantity_label("brake_pressure", "brake pressure"))
    else:
        draw_wheels(pressures, run, "brake_torque", wheels)
        pressures.set_ylabel(quantity_label("brake_torque", "brake torque"))
    deceleration.plot(run.time, -run["longitudinal_acceleration"], color="black",
                      linewidth=1.0, label="−a_x")
    if mfdd is not None:
        deceleration.axhline(mfdd, color="tab:blue", linestyle="--", linewidth=1.0,
                             label=f"MFDD {mfdd:.2f} m/s²")
    deceleration.set_ylabel("deceleration −a_x [m/s²]")
    for axis in (speeds, slips, pressures, deceleration):
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize="small", loc="best", ncol=2)
    slips.legend(fontsize="x-small", loc="upper left", ncol=3)
    for axis in (pressures, deceleration):
        axis.set_xlabel("time [s]")
    figure.suptitle(title or "Braking")
    return figure


def _per_wheel(value, wheels) -> dict:
    return {w: value[w] for w in wheels if w in value} if isinstance(value, Mapping) else \
        dict.fromkeys(wheels, value)


def _peak_slip_lines(axis, wheels, peak_slip, road_mu) -> None:
    """Each wheel's peak slip (one line where all wheels share it), in the wheel's colour."""
    peaks, frictions = _per_wheel(peak_slip, wheels), _per_wheel(road_mu, wheels)

    def on(wheel: str) -> str:
        mu = frictions.get(wheel)
        return f" at μ = {mu:g}" if mu is not None else ""

    if len(set(peaks.values())) == 1 and len(set(frictions.values())) == 1:
        wheel, peak = next(iter(peaks.items()))
        axis.axhline(peak, color="tab:red", linestyle="--", linewidth=1.0,
                     label=f"tyre's peak slip{on(wheel)}: {peak:.3f}")
        return
    colours = {line.get_label(): line.get_color() for line in axis.lines}
    for wheel, peak in peaks.items():
        axis.axhline(peak, color=colours.get(wheel, "tab:red"), linestyle="--",
                     linewidth=1.0, label=f"peak slip {wheel}{on(wheel)}: {peak:.3f}")


def _regulated_interval(axis, run, wheels, speed: str, handback_speed: float,
                        peaks) -> None:
    """Scale the slip panel to the slips and targets from the brake's start while faster than
    the hand-back speed, and to the ``peaks`` drawn; shade the rest of the run."""
    start = float(run.info.get("brake_start", 0.0) or 0.0)
    regulated = (run.time >= start) & (run[speed] > handback_speed)
    names = [f"{base}_{w}" for base in ("braking_slip", "braking_slip_reference")
             for w in wheels]
    slips = [run[name][regulated] for name in names if name in run]
    largest = max([float(np.max(s)) for s in slips if s.size] + list(peaks) or [1.0])
    axis.set_ylim(-0.02 * SLIP_MARGIN * max(largest, 0.05),
                  min(1.05, SLIP_MARGIN * max(largest, 0.05)))
    below = run.time[run[speed] <= handback_speed]
    if below.size and regulated.any():
        axis.axvspan(float(below[0]), float(run.time[-1]), color="0.85", alpha=0.6,
                     linewidth=0, label=f"below {handback_speed * KMH:.0f} km/h: handed "
                                        "back")
