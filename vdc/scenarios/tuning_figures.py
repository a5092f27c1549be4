"""Figures of a tuning: the convergence, the tuned against the original run per case, and a
trade-off front."""

from __future__ import annotations

import numpy as np
from matplotlib.figure import Figure

__all__ = ["comparison_figure", "convergence_figure", "front_figure"]


def _case_label(case: dict) -> str:
    return ", ".join(f"{k.rsplit('.', 1)[-1]} = {v:g}" if isinstance(v, float)
                     else f"{k.rsplit('.', 1)[-1]} = {v}" for k, v in case.items()) or "as given"


def convergence_figure(result, unit: str) -> Figure:
    """The best feasible objective after each generation, and every candidate's.

    Parameters
    ----------
    result : TuneResult
        The search's outcome.
    unit : str
        The objective's unit.
    """
    figure = Figure(figsize=(8, 4.5), layout="constrained")
    axis = figure.subplots()
    history = result.history[result.history["generation"] >= 0]  # the search, not shipped
    feasible = history[history["feasible"]]
    axis.plot(feasible["generation"], feasible["objective"], "o", color="tab:gray",
              alpha=0.4, label="feasible candidates")
    infeasible = history[~history["feasible"]]
    axis.plot(infeasible["generation"], infeasible["objective"], "x", color="tab:orange",
              alpha=0.6, label="infeasible candidates (a requirement or bound failed)")
    generations = np.arange(len(result.convergence))  # 0: the initial population
    axis.plot(generations, result.convergence, "-", color="tab:blue", linewidth=2,
              drawstyle="steps-post", label="best so far")
    axis.set_xticks(generations)
    axis.axhline(result.baseline["objective"], color="tab:red", linestyle="--",
                 label="as shipped")
    axis.set_xlabel("generation (0: the initial population) [-]")
    axis.set_ylabel(f"{result.objective_metric} [{unit}]")
    verdict = "" if result.improved else " (no candidate beats the shipped setting)"
    axis.set_title(f"Tuning {result.scenario}: convergence{verdict}")
    axis.grid(True, alpha=0.3)
    axis.legend(fontsize="small")
    return figure


def comparison_figure(result, unit: str) -> Figure:
    """The objective metric on every case, as shipped and tuned.

    Parameters
    ----------
    result : TuneResult
        The search's outcome.
    unit : str
        The objective's unit.
    """
    figure = Figure(figsize=(8, 4.5), layout="constrained")
    axis = figure.subplots()
    positions = np.arange(len(result.cases))
    metric = result.objective_metric
    original = [case.get(metric, np.nan) for case in result.baseline["per_case"]]
    tuned = [case.get(metric, np.nan) for case in result.per_case]
    axis.bar(positions - 0.2, original, 0.4, label="as shipped", color="tab:red", alpha=0.7)
    label = "tuned" if result.improved else "best candidate (not better than shipped)"
    axis.bar(positions + 0.2, tuned, 0.4, label=label, color="tab:blue", alpha=0.7)
    axis.set_xticks(positions, [_case_label(c) for c in result.cases], fontsize="small")
    axis.set_xlabel("case [-]")
    axis.set_ylabel(f"{metric} [{unit}]")
    axis.set_title(f"Tuning {result.scenario}: {'tuned' if result.improved else 'best candidate'}"
                   f" against as shipped")
    axis.grid(True, axis="y", alpha=0.3)
    axis.legend(fontsize="small")
    return figure


def front_figure(front, units: tuple[str, str], points: dict | None = None) -> Figure:
    """Every sample and the front of two objectives; ``points``: name → (x, y) to compare.

    Parameters
    ----------
    front : ParetoFront
        The front.
    units : tuple of str
        The objectives' units.
    points : dict, optional
        Name → (x, y) to compare.
    """
    x, y = front.objectives
    figure = Figure(figsize=(8, 5.5), layout="constrained")
    axis = figure.subplots()
    samples = front.samples
    axis.plot(samples[x], samples[y], "o", color="tab:gray", alpha=0.4, label="samples")
    best = front.front
    axis.plot(best[x], best[y], "o-", color="tab:blue", label="front (no sample beats both)")
    for index, (name, (px, py)) in enumerate((points or {}).items()):
        axis.plot(px, py, "s", markersize=8, color=f"C{index + 1}", label=name)
    axis.set_xlabel(f"{x} [{units[0]}]")
    axis.set_ylabel(f"{y} [{units[1]}]")
    axis.set_title("Trade-off front")
    axis.grid(True, alpha=0.3)
    axis.legend(fontsize="small")
    return figure
