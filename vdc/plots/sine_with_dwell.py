"""The standard sine-with-dwell figure: the FMVSS 126 instants and limits on the traces.

Three panels against time: the handwheel angle with the beginning of steer (BOS), the
completion of steer (COS) and the two judging instants COS + 1.00 s and COS + 1.75 s; the yaw
rate with the controller's reference (its published ``yaw_rate_reference``), the peak and the
ratio limits at the judging instants (35 % and 20 % of the peak), with ESC's intervention
shaded; the lateral displacement with the responsiveness limit 1.83 m at BOS + 1.07 s.
"""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

from vdc.metrics.handling import (
    FMVSS126_DISPLACEMENT_LIMIT,
    FMVSS126_DISPLACEMENT_TIME,
    FMVSS126_RATIO_LIMITS,
    sine_with_dwell_metrics,
)
from vdc.plots.axes import draw_signal, for_drawing, quantity_label
from vdc.signals import display_unit

__all__ = ["sine_with_dwell_figure"]


def sine_with_dwell_figure(run, test=None, *, title: str = "") -> Figure:
    """Handwheel, yaw rate against reference and limits, displacement of one FMVSS 126 run.

    Parameters
    ----------
    run : SimResult
        A sine-with-dwell run (``steer_front``, ``yaw_rate``, ``x_position``, ``y_position``).
    test : Maneuver, optional
        The manoeuvre (else the run's ``info`` gives BOS, COS and the steering ratio).
    title : str
    """
    info = {**run.info, **(getattr(test, "info", None) or {})}
    metrics = sine_with_dwell_metrics(run, test)
    bos, cos = info["beginning_of_steer"], info["completion_of_steer"]
    ratio = info.get("steering_ratio", 1.0)
    # the metric's peak is a sample of the run: its first local extreme after the reversal
    peak_time = run.time[int(np.flatnonzero(run["yaw_rate"] == metrics.peak_yaw_rate)[0])]
    run = for_drawing(run)
    figure = Figure(figsize=(11, 8.5), layout="constrained")
    handwheel, yaw, lateral = figure.subplots(3, 1, sharex=True)
    handwheel.plot(run.time, np.degrees(run["steer_front"]) * ratio, color="black",
                   linewidth=1.2, label=f"handwheel (δ_f × {ratio:g})")
    handwheel.set_ylabel("handwheel angle [deg]")
    instants = {"BOS": bos, "COS": cos, **{f"COS + {d:.2f} s": cos + d
                                           for d in FMVSS126_RATIO_LIMITS}}
    for axis in (handwheel, yaw, lateral):
        for instant in instants.values():
            axis.axvline(instant, color="tab:gray", linestyle=":", linewidth=0.8)
    top = handwheel.get_ylim()[1]
    for label, instant in instants.items():
        handwheel.annotate(label, (instant, top), fontsize=7, rotation=90, va="top",
                           ha="right", color="tab:gray")
    draw_signal(yaw, run, "yaw_rate", color="black", linewidth=1.4, label="yaw rate")
    if "yaw_rate_reference" in run:
        draw_signal(yaw, run, "yaw_rate_reference", color="tab:blue", linestyle="--",
                    label="reference")
    if "esc_active" in run:
        _shade(yaw, run.time, run["esc_active"] > 0.5, "ESC active")
    scale = display_unit("yaw_rate")[1]
    peak = metrics.peak_yaw_rate * scale
    yaw.plot([peak_time], [peak], "o", color="tab:red", label=f"peak {peak:.1f} deg/s")
    for delay, limit in FMVSS126_RATIO_LIMITS.items():
        yaw.plot([cos + delay], [limit * peak], marker="_", markersize=22, mew=2.5,
                 color="tab:red", linestyle="none",
                 label=f"limit {limit:.0%} of peak" if delay == min(FMVSS126_RATIO_LIMITS)
                 else f"limit {limit:.0%}")
    yaw.set_ylabel(quantity_label("yaw_rate"))
    yaw.set_title(f"ratios {metrics.ratio_at_1_00:.3f} at COS + 1.00 s, "
                  f"{metrics.ratio_at_1_75:.3f} at COS + 1.75 s: "
                  f"{'stable' if metrics.stable else 'NOT stable'}", fontsize="medium")
    lateral.plot(run.time, run["y_position"] * np.sign(info.get("amplitude_deg", 1.0)),
                 color="black", linewidth=1.2, label="lateral position toward the first steer")
    check = bos + FMVSS126_DISPLACEMENT_TIME
    lateral.plot([check], [metrics.lateral_displacement], "o", color="tab:blue",
                 label=f"{metrics.lateral_displacement:.2f} m at BOS + 1.07 s")
    lateral.axhline(FMVSS126_DISPLACEMENT_LIMIT, color="tab:red", linestyle="--",
                    linewidth=1.0, label=f"limit ≥ {FMVSS126_DISPLACEMENT_LIMIT:g} m")
    lateral.set_ylabel(quantity_label("y_position", "lateral displacement"))
    lateral.set_xlabel("time [s]")
    for axis in (handwheel, yaw, lateral):
        axis.grid(True, alpha=0.3)
        axis.legend(fontsize="small", loc="upper right", ncol=2)
    figure.suptitle(title or "Sine with dwell (FMVSS 126)")
    return figure


def _shade(axis, time, active, label: str) -> None:
    """Shade the spans of ``time`` where ``active`` holds (one legend entry)."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], active.astype(int), [0]])))
    for number, (start, end) in enumerate(zip(edges[::2], edges[1::2], strict=True)):
        axis.axvspan(time[start], time[min(end, len(time) - 1)], color="tab:orange",
                     alpha=0.15, label=label if number == 0 else None)
