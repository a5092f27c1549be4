"""The standard ride figure: the road against its ISO 8608 class, comfort and road holding.

Four panels: the spatial PSD of the road under the front-left wheel over the ISO 8608 class
band (its mean line and the class limits, half and double it); the PSD of the body's heave
acceleration, raw and weighted by ISO 2631-1 W_k, with the W_k-weighted RMS; the suspension
travel of every corner; the dynamic tyre force of every corner. PSDs are Welch estimates
(Hann windows, 50 % overlap) over the whole run.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from vdc.maneuvers.roads import ISO8608_BAND, iso8608_psd
from vdc.metrics.ride import iso2631_wk_response, weighted_rms_acceleration
from vdc.plots.axes import draw_signal, draw_wheels, for_drawing, quantity_label

__all__ = ["ride_figure"]

CORNERS = ("fl", "fr", "rl", "rr", "front", "rear", "")
"""Corner suffixes of the ride plants (quarter car: none)."""
DYNAMIC_RANGE = 1e-6
"""The acceleration PSD is drawn down to this fraction of its peak."""
WELCH_SEGMENTS = 8
"""Segments of the Welch estimate (a longer run resolves lower frequencies)."""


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
    shown = for_drawing(run)
    _corner_lines(travel, shown, "suspension_travel", corners)
    travel.set_ylabel(quantity_label("suspension_travel", "suspension travel"))
    _corner_lines(holding, shown, "dynamic_tire_force", corners)
    holding.set_ylabel(quantity_label("dynamic_tire_force", "dynamic tyre force"))
    for axis in (travel, holding):
        axis.set_xlabel("time [s]")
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


def _corner_lines(axis, run, base: str, corners) -> None:
    if corners == [""]:  # the quarter car: one corner, no suffix
        draw_signal(axis, run, base, color="black")
    else:
        draw_wheels(axis, run, base, corners)
