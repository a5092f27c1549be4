"""A scenario's figures: its run's signals (units on the axes, requirement limits drawn) and,
for an FMVSS 126 series, the ratios and the displacement against the amplitude with the
standard's limits."""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from vdc.metrics import FMVSS126_DISPLACEMENT_LIMIT, FMVSS126_RATIO_LIMITS
from vdc.plots import standard_figures
from vdc.plots.figures import save_figures
from vdc.scenarios.result import ScenarioResult

__all__ = ["save_scenario_figures", "scenario_figures", "series_figure"]


def series_figure(series, title: str) -> Figure:
    """Yaw-rate ratios and lateral displacement over the amplitude, with the FMVSS 126 limits.

    Parameters
    ----------
    series : SeriesResult
        The FMVSS 126 series.
    title : str
        The figure's title.
    """
    amplitudes = np.asarray(series.amplitudes)
    figure = Figure(figsize=(9, 5.2), layout="constrained")
    ratios, displacement = figure.subplots(2, 1, sharex=True)
    for key, marker, at in (("ratio_at_1_00", "o", 1.00), ("ratio_at_1_75", "s", 1.75)):
        values = [getattr(r, key) for r in series.results]
        line, = ratios.plot(amplitudes, values, marker=marker, label=f"yaw-rate ratio at "
                            f"COS + {at:.2f} s")
        ratios.axhline(FMVSS126_RATIO_LIMITS[at], color=line.get_color(), linestyle="--",
                       label=f"limit {FMVSS126_RATIO_LIMITS[at]:g}")
    ratios.set_ylabel("yaw-rate ratio [-]")
    ratios.legend(fontsize="small")
    ratios.grid(True, alpha=0.3)
    required = np.array([series.responsive_required(a) for a in amplitudes])
    values = np.array([r.lateral_displacement for r in series.results])
    displacement.plot(amplitudes, values, marker="o", color="tab:gray", alpha=0.5,
                      label="lateral displacement at BOS + 1.07 s")
    displacement.plot(amplitudes[required], values[required], marker="o", linestyle="none",
                      color="tab:blue", label="runs from 5 A on (judged)")
    displacement.axhline(FMVSS126_DISPLACEMENT_LIMIT, color="tab:red", linestyle="--",
                         label=f"limit ≥ {FMVSS126_DISPLACEMENT_LIMIT:g} m")
    displacement.set_ylabel("lateral displacement [m]")
    displacement.set_xlabel("handwheel amplitude [deg]")
    displacement.legend(fontsize="small")
    displacement.grid(True, alpha=0.3)
    figure.suptitle(title)
    return figure


def scenario_figures(result: ScenarioResult) -> dict[str, Figure]:
    """File name → figure, for every run (and the series) of ``result``: the scenario's own
    signals, the standard figure of its manoeuvre family (:mod:`vdc.plots`) and the series.

    Parameters
    ----------
    result : ScenarioResult
        The scenario's result.
    """
    figures = {}
    for label, run in result.runs.items():
        signals = [s for s in result.plot_signals if s in run]
        if signals:
            figures[f"{result.name}_{label}.png"] = run.plot(
                signals, title=f"{result.name}: {label}", limits=result.signal_limits)
        standard = standard_figures(run, result.maneuver, title=f"{result.name}: {label}",
                                    **result.figure_options)
        for family, figure in standard.items():
            figures[f"{result.name}_{label}_{family}.png"] = figure
    if result.series is not None:
        figures[f"{result.name}_series.png"] = series_figure(
            result.series, f"{result.name}: FMVSS 126 series")
    return figures


def save_scenario_figures(result: ScenarioResult, out_dir: str | Path) -> list[Path]:
    """Write the figures of ``result`` to ``out_dir``; the paths written.

    Parameters
    ----------
    result : ScenarioResult
        The scenario's result.
    out_dir : str or path
        The folder.
    """
    return save_figures(scenario_figures(result), out_dir)
