"""Figures of tyre characteristics: the lecture's μ families and combined-slip curves.

Uses matplotlib's object API (``Figure`` + Agg canvas), so it works headless and never opens
a window.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from vdc.figures import save_figures
from vdc.tires import TireModel, default_models

__all__ = [
    "FRICTION_LEVELS",
    "SLIP_ANGLES_DEG",
    "plot_combined_slip",
    "plot_friction_families",
    "write_tire_figures",
]

FRICTION_LEVELS = (0.2, 0.35, 0.6, 0.9)
"""Ice, packed snow, wet and dry asphalt (lecture slide 11)."""
SLIP_ANGLES_DEG = (0.0, 2.0, 5.0, 10.0)
"""Slip angles of the combined-slip family (lecture slide 20) [deg]."""


def _model_grid(count: int, columns: int = 4):
    """A figure with one panel per model, ``columns`` panels wide: (figure, axes)."""
    rows = -(-count // columns)
    figure = Figure(figsize=(16, 3.2 * rows), layout="constrained")
    axes = figure.subplots(rows, columns, squeeze=False).ravel()
    for unused in axes[count:]:
        unused.set_axis_off()
    return figure, axes[:count]


def plot_friction_families(
    models: Mapping[str, TireModel],
    direction: str,
    load: float = 4000.0,
    friction_levels: Sequence[float] = FRICTION_LEVELS,
) -> Figure:
    """F_y–α (``direction="lateral"``) or F_x–κ (``"longitudinal"``) for each μ, per model.

    Parameters
    ----------
    models
        Display name → tyre model.
    direction
        ``"lateral"`` or ``"longitudinal"``.
    load
        Normal load F_z [N].
    friction_levels
        Road friction coefficients μ [-].
    """
    lateral = direction == "lateral"
    slip = np.radians(np.linspace(0.0, 20.0, 201)) if lateral else np.linspace(-1.0, 1.0, 401)
    figure, axes = _model_grid(len(models))
    for ax, (name, model) in zip(axes, models.items(), strict=True):
        for mu in friction_levels:
            if lateral:
                force = model.forces(0.0 * slip, slip, load, mu=mu).Fy
                ax.plot(np.degrees(slip), force, label=f"μ = {mu}")
            else:
                force = model.forces(slip, 0.0 * slip, load, mu=mu).Fx
                ax.plot(slip, force, label=f"μ = {mu}")
        ax.set_title(name)
        ax.set_xlabel("slip angle α [deg]" if lateral else "longitudinal slip κ [-]")
        ax.set_ylabel("F_y [N]" if lateral else "F_x [N]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="lower right" if lateral else "upper left", fontsize="small")
    kind = "Lateral force F_y(α)" if lateral else "Longitudinal force F_x(κ)"
    figure.suptitle(f"{kind} at F_z = {load:.0f} N for road friction μ")
    return figure


def plot_combined_slip(
    models: Mapping[str, TireModel],
    load: float = 4000.0,
    mu: float = 0.9,
    slip_angles_deg: Sequence[float] = SLIP_ANGLES_DEG,
) -> Figure:
    """Combined slip: F_x (solid) and F_y (dashed) against braking κ for several α, per model.

    Parameters
    ----------
    models
        Display name → tyre model.
    load
        Normal load F_z [N].
    mu
        Road friction μ [-].
    slip_angles_deg
        Slip angles α [deg] of the family.
    """
    kappa = np.linspace(-1.0, 0.0, 201)
    figure, axes = _model_grid(len(models))
    colours = [f"C{i}" for i in range(len(slip_angles_deg))]
    for ax, (name, model) in zip(axes, models.items(), strict=True):
        for colour, angle in zip(colours, slip_angles_deg, strict=True):
            alpha = np.radians(angle) + 0.0 * kappa
            result = model.forces(kappa, alpha, load, mu=mu)
            ax.plot(-kappa, -np.asarray(result.Fx), color=colour, label=f"α = {angle:g}°")
            ax.plot(-kappa, result.Fy, color=colour, linestyle="--")
        ax.set_title(name)
        ax.set_xlabel("braking slip λ = −κ [-]")
        ax.set_ylabel("−F_x (solid), F_y (dashed) [N]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize="small")
    figure.suptitle(f"Combined slip while braking at F_z = {load:.0f} N, μ = {mu}")
    return figure


def write_tire_figures(out_dir: str | Path, load: float = 4000.0) -> list[Path]:
    """Write the lateral, longitudinal and combined-slip figures of every model as PNGs.

    Parameters
    ----------
    out_dir
        Folder to write to (created if missing).
    load
        Normal load F_z [N].

    Returns
    -------
    The paths written.
    """
    models = default_models()
    figures = {
        "tire_lateral.png": plot_friction_families(models, "lateral", load),
        "tire_longitudinal.png": plot_friction_families(models, "longitudinal", load),
        "tire_combined.png": plot_combined_slip(models, load),
    }
    return save_figures(figures, out_dir, dpi=90)
