"""The standard ride figure: the road against its ISO 8608 class, comfort and road holding.

Four panels: the spatial PSD of the road under the front-left wheel over the ISO 8608 class
band (its mean line and the class limits, half and double it); the PSD of the body's heave
acceleration, raw and weighted by ISO 2631-1 W_k, with the W_k-weighted RMS; the suspension
travel of every corner; the dynamic tyre force of every corner. For a run longer than twice
:data:`TRACE_WINDOW` the last two are drawn over its last seconds, with the whole run's
distribution of each corner beside them (RMS, and the ±3σ band of the corner that spreads
most): a minute of four corners drawn whole is a solid band. PSDs are Welch estimates
(Hann windows, 50 % overlap) over the whole run.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from vdc.maneuvers.roads import ISO8608_BAND, iso8608_psd
from vdc.metrics.ride import iso2631_wk_response, weighted_rms_acceleration
from vdc.plots.axes import (
    WHEEL_STYLES,
    draw_signal,
    draw_wheels,
    for_drawing,
    quantity_label,
    scaled,
)
from vdc.signals import display_unit

__all__ = ["ride_figure"]

CORNERS = ("fl", "fr", "rl", "rr", "front", "rear", "")
"""Corner suffixes of the ride plants (quarter car: none)."""
DYNAMIC_RANGE = 1e-6
"""The acceleration PSD is drawn down to this fraction of its peak."""
WELCH_SEGMENTS = 8
"""Segments of the Welch estimate (a longer run resolves lower frequencies)."""
TRACE_WINDOW = 3.0
"""[s] of a long ride run drawn as a trace (a minute of 4 corners is a solid band); its whole
distribution is drawn beside it."""
HISTOGRAM_BINS = 60
"""Bins of the distribution beside a trace."""


def _corner_name(run, base: str) -> str | None:
    for corner in CORNERS:
        name = f"{base}_{corner}" if corner else base
        if name in run:
            return name
    return None


def _welch(values: np.ndarray, sampling: float) -> tuple[np.ndarray, np.ndarray]:
    import scipy.signal  # imported here: scipy.signal takes a second to import

    segment = max(16, len(values) // WELCH_SEGMENTS)
    return scipy.signal.welch(values - np.mean(values), fs=sampling, nperseg=segment)


def ride_figure(run, *, speed: float, road_class: str | None = None,
                title: str = "") -> Figure:
    """Road PSD against its class, heave-acceleration PSD and W_k RMS, travel, tyre force (a
    road of no class: road and acceleration against time).

    Parameters
    ----------
    run : SimResult
        Of a ride plant (``road_displacement_<c>``, ``heave_acceleration`` or
        ``body_acceleration``, ``suspension_travel_<c>``, ``dynamic_tire_force_<c>``).
    speed : float
        Forward speed v [m/s]: the road's spatial frequency is n = f / v.
    road_class : str, optional
        ISO 8608 class (A–H) the road was drawn from: its spectra are drawn against the class.
        ``None``: a road of no class (a bump, a pothole), whose road and body acceleration are
        drawn against time instead.
    title : str
    """
    dt = float(np.mean(np.diff(run.time)))
    figure = Figure(figsize=(12, 8), layout="constrained")
    long_run = road_class is not None and run.time[-1] - run.time[0] > 2 * TRACE_WINDOW
    if long_run:  # a trace of the last seconds, and the whole run's distribution beside it
        grid = figure.add_gridspec(2, 4, width_ratios=(4, 1, 4, 1))
        road, comfort = figure.add_subplot(grid[0, 0:2]), figure.add_subplot(grid[0, 2:4])
        travel, holding = figure.add_subplot(grid[1, 0]), figure.add_subplot(grid[1, 2])
        spreads = (figure.add_subplot(grid[1, 1], sharey=travel),
                   figure.add_subplot(grid[1, 3], sharey=holding))
    else:
        (road, comfort), (travel, holding) = figure.subplots(2, 2)
    road_name = _corner_name(run, "road_displacement")
    if road_class is None:  # a bump or a pothole: its time history says more than a PSD
        _event_panels(run, road, comfort, road_name)
    elif road_name is not None:
        frequency, psd = _welch(run[road_name], 1 / dt)
        spatial = frequency / speed
        keep = (spatial >= ISO8608_BAND[0]) & (spatial <= ISO8608_BAND[1])  # the road's band
        corner = road_name[len("road_displacement_"):] if road_name != "road_displacement" \
            else "the wheel"
        road.loglog(spatial[keep], psd[keep] * speed, color="black", linewidth=1.0,
                    label=f"road under {corner} (Welch)")
        road.set_xlim(*ISO8608_BAND)
        if road_class is not None:
            band = np.geomspace(*ISO8608_BAND, 50)
            mean = iso8608_psd(road_class, band)
            road.fill_between(band, mean / 2, mean * 2, color="tab:blue", alpha=0.2,
                              label=f"ISO 8608 class {road_class} limits")
            road.loglog(band, mean, color="tab:blue", linestyle="--", linewidth=1.0,
                        label=f"class {road_class} mean")
    acceleration = "heave_acceleration" if "heave_acceleration" in run else _corner_name(
        run, "body_acceleration")
    if road_class is None:
        pass
    elif acceleration is not None:
        frequency, psd = _welch(run[acceleration], 1 / dt)
        keep = frequency > 0
        weighted = psd * iso2631_wk_response(frequency) ** 2
        wk_rms = weighted_rms_acceleration(run.time, run[acceleration])
        comfort.loglog(frequency[keep], psd[keep], color="black", linewidth=1.0,
                       label=acceleration.replace("_", " "))
        comfort.loglog(frequency[keep], weighted[keep], color="tab:red", linewidth=1.0,
                       label=f"W_k weighted: RMS {wk_rms:.3f} m/s²")
        comfort.set_xlim(0.5, 80.0)
        comfort.set_ylim(bottom=float(np.max(psd[keep])) * DYNAMIC_RANGE)
    if road_class is not None:
        road.set_xlabel("spatial frequency n [cycle/m]")
        road.set_ylabel("road displacement PSD G_d [m³]")
        comfort.set_xlabel("frequency [Hz]")
        comfort.set_ylabel("acceleration PSD [(m/s²)²/Hz]")
    corners = [c for c in CORNERS if (f"suspension_travel_{c}" if c else "suspension_travel")
               in run]
    if long_run:
        last = run.since(run.time[-1] - TRACE_WINDOW)
        for axis, spread, base in zip((travel, holding), spreads,
                                      ("suspension_travel", "dynamic_tire_force"), strict=True):
            _trace_and_distribution(axis, spread, run, last, base, corners)
    else:
        shown = for_drawing(run)
        _corner_lines(travel, shown, "suspension_travel", corners)
        _corner_lines(holding, shown, "dynamic_tire_force", corners)
    travel.set_ylabel(quantity_label("suspension_travel", "suspension travel"))
    holding.set_ylabel(quantity_label("dynamic_tire_force", "dynamic tyre force"))
    window = f" (the last {TRACE_WINDOW:g} s of {run.time[-1] - run.time[0]:.0f} s)" \
        if long_run else ""
    for axis in (travel, holding):
        axis.set_xlabel(f"time{window} [s]")
    for axis in (road, comfort, travel, holding):
        axis.grid(True, alpha=0.3, which="both")
        if axis.get_legend_handles_labels()[0]:
            axis.legend(fontsize="small")
    figure.suptitle(title or f"Ride at {speed * 3.6:.0f} km/h")
    return figure


def _event_panels(run, road, comfort, road_name: str | None) -> None:
    """The road under each wheel and the body acceleration against time, for a road that is
    no ISO 8608 class (a bump, a pothole)."""
    shown = for_drawing(run)
    corners = [c for c in CORNERS if (f"road_displacement_{c}" if c else "road_displacement")
               in run]
    if road_name is not None:
        _corner_lines(road, shown, "road_displacement", corners)
    road.set_ylabel(quantity_label("road_displacement", "road under the wheel"))
    acceleration = "heave_acceleration" if "heave_acceleration" in run else _corner_name(
        run, "body_acceleration")
    if acceleration is not None:
        wk_rms = weighted_rms_acceleration(run.time, run[acceleration])
        comfort.plot(run.time, run[acceleration], color="black", linewidth=1.0,
                     label=f"{acceleration.replace('_', ' ')}; W_k RMS {wk_rms:.3f} m/s²")
        comfort.set_ylabel(quantity_label(acceleration, acceleration.replace("_", " ")))
    for axis in (road, comfort):
        axis.set_xlabel("time [s]")


def _trace_and_distribution(trace, spread, run, shown, base: str, corners) -> None:
    """The last seconds of each corner's signal (``shown``) on ``trace``, labelled with its
    RMS over the whole run; beside it on ``spread`` (same vertical axis) each corner's
    distribution over the whole run; on both the ±3σ band of the corner that spreads most."""
    widest = 0.0
    for corner in corners:
        name = f"{base}_{corner}" if corner else base
        values = scaled(run, name)
        unit, _ = display_unit(name, run.units.get(name))
        widest = max(widest, float(np.std(values)))
        rms = float(np.sqrt(np.mean(values ** 2)))
        style = {"linestyle": WHEEL_STYLES.get(corner, "-")}
        line = draw_signal(trace, shown, name, label=f"{corner + ': ' if corner else ''}RMS "
                           f"{rms:.3g} {unit}", **style, **({} if corner else
                                                             {"color": "black"}))
        spread.hist(values, bins=HISTOGRAM_BINS, density=True, histtype="step",
                    orientation="horizontal", color=line.get_color(), **style)
    for axis in (trace, spread):
        for sign in (-1.0, 1.0):
            axis.axhline(sign * 3 * widest, color="tab:red", linestyle="--", linewidth=0.8,
                         label="±3σ of the widest" if sign > 0 and axis is trace else None)
    spread.set_xlabel("distribution\nover the run")
    spread.set_xticks([])
    spread.tick_params(labelleft=False)


def _corner_lines(axis, run, base: str, corners) -> None:
    if corners == [""]:  # the quarter car: one corner, no suffix
        draw_signal(axis, run, base, color="black")
    else:
        draw_wheels(axis, run, base, corners)
