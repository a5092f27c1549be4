"""Figures of tyre characteristics: the lecture's μ families, the aligning moment, the
combined-slip curves and the F_x–F_y diagram, one panel per model.

Slips run both ways (braking and driving, left and right). Every panel has the same force
range, ±1.3 μ_max F_z, so that the models compare at one glance; a model whose force leaves it
(the linear tyre, which never saturates) is clipped there and says so in its title. Uses
matplotlib's object API (``Figure`` + Agg canvas), so it works headless and never opens a
window.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

from vdc.plots.figures import save_figures
from vdc.tires import TireModel, default_models

__all__ = [
    "FRICTION_LEVELS",
    "SLIP_ANGLES_DEG",
    "plot_aligning_moment",
    "plot_combined_slip",
    "plot_friction_ellipse",
    "plot_friction_families",
    "write_tire_figures",
]

FRICTION_LEVELS = (0.2, 0.35, 0.6, 0.9)
"""Ice, packed snow, wet and dry asphalt (lecture slide 11)."""
SLIP_ANGLES_DEG = (0.0, 2.0, 5.0, 10.0)
"""Slip angles of the combined-slip family (lecture slide 20) [deg]."""
FORCE_RANGE = 1.3
"""Panels show forces up to this multiple of μ_max F_z."""
KN = 1e-3
"""kN per N."""


def _clip_forces(axis, name: str, limit: float, largest: float,
                 lower: float | None = None) -> None:
    """Hold ``axis`` at ``lower`` (default −``limit``) to ``limit`` [kN] and say so in the
    title when the model leaves it."""
    axis.set_ylim(-limit if lower is None else lower, limit)
    axis.set_title(f"{name} (clipped: no saturation)" if largest > limit else name)


def _model_grid(count: int, columns: int = 4):
    """A figure with one panel per model, ``columns`` panels wide: (figure, axes)."""
    rows = -(-count // columns)
    figure = Figure(figsize=(16, 3.2 * rows))
    # fixed margins: the constrained-layout solver took 2 of the 2.4 s a 13-panel figure
    # needed to be written
    figure.subplots_adjust(left=0.05, right=0.99, bottom=0.06, top=0.93, wspace=0.28,
                           hspace=0.42)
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
    slip = np.radians(np.linspace(-20.0, 20.0, 401)) if lateral else np.linspace(-1.0, 1.0, 401)
    limit = FORCE_RANGE * max(friction_levels) * load * KN
    figure, axes = _model_grid(len(models))
    for ax, (name, model) in zip(axes, models.items(), strict=True):
        largest = 0.0
        for mu in friction_levels:
            if lateral:
                force = np.asarray(model.forces(0.0 * slip, slip, load, mu=mu).Fy) * KN
                ax.plot(np.degrees(slip), force, label=f"μ = {mu}")
            else:
                force = np.asarray(model.forces(slip, 0.0 * slip, load, mu=mu).Fx) * KN
                ax.plot(slip, force, label=f"μ = {mu}")
            largest = max(largest, float(np.max(np.abs(force))))
        _clip_forces(ax, name, limit, largest)
        ax.set_xlabel("slip angle α [deg]" if lateral else "longitudinal slip κ [-]")
        ax.set_ylabel("lateral force F_y [kN]" if lateral else "longitudinal force F_x [kN]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="lower right" if lateral else "upper left", fontsize="small")
    kind = "Lateral force F_y(α)" if lateral else "Longitudinal force F_x(κ)"
    figure.suptitle(f"{kind} at F_z = {load:.0f} N for road friction μ")
    return figure


def plot_aligning_moment(
    models: Mapping[str, TireModel],
    load: float = 4000.0,
    friction_levels: Sequence[float] = FRICTION_LEVELS,
) -> Figure:
    """Aligning moment M_z(α) for each μ, per model (negative for positive α: it turns the
    wheel back toward its travel).

    Parameters
    ----------
    models
        Display name → tyre model.
    load
        Normal load F_z [N].
    friction_levels
        Road friction coefficients μ [-].
    """
    slip = np.radians(np.linspace(-20.0, 20.0, 401))
    figure, axes = _model_grid(len(models))
    for ax, (name, model) in zip(axes, models.items(), strict=True):
        for mu in friction_levels:
            moment = np.asarray(model.forces(0.0 * slip, slip, load, mu=mu).Mz)
            ax.plot(np.degrees(slip), moment, label=f"μ = {mu}")
        ax.set_title(name)
        ax.set_xlabel("slip angle α [deg]")
        ax.set_ylabel("aligning moment M_z [N m]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize="small")
    figure.suptitle(f"Aligning moment M_z(α) at F_z = {load:.0f} N for road friction μ")
    return figure


def plot_friction_ellipse(
    models: Mapping[str, TireModel],
    load: float = 4000.0,
    mu: float = 0.9,
    slip_angles_deg: Sequence[float] = SLIP_ANGLES_DEG[1:],
) -> Figure:
    """The F_x–F_y diagram: for each slip angle, the force as κ runs from −1 (locked) to +1
    (spinning), with the friction circle μ F_z, per model.

    Parameters
    ----------
    models
        Display name → tyre model.
    load
        Normal load F_z [N].
    mu
        Road friction μ [-].
    slip_angles_deg
        Slip angles α [deg], each drawn on both sides (±α).
    """
    kappa = np.linspace(-1.0, 1.0, 401)
    circle = np.linspace(0.0, 2 * np.pi, 181)
    radius = mu * load * KN
    limit = FORCE_RANGE * radius
    figure, axes = _model_grid(len(models))
    for ax, (name, model) in zip(axes, models.items(), strict=True):
        largest = 0.0
        for colour, angle in enumerate(slip_angles_deg):
            for side in (1.0, -1.0):
                alpha = side * np.radians(angle) + 0.0 * kappa
                result = model.forces(kappa, alpha, load, mu=mu)
                fx, fy = np.asarray(result.Fx) * KN, np.asarray(result.Fy) * KN
                ax.plot(fx, fy, color=f"C{colour}",
                        label=f"α = ±{angle:g}°" if side > 0 else None)
                largest = max(largest, float(np.max(np.hypot(fx, fy))))
        ax.plot(radius * np.cos(circle), radius * np.sin(circle), "k--", linewidth=0.8,
                label="μ F_z")
        ax.set_xlim(-limit, limit)
        _clip_forces(ax, name, limit, largest)
        ax.set_aspect("equal")
        ax.set_xlabel("longitudinal force F_x [kN]")
        ax.set_ylabel("lateral force F_y [kN]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize="small", loc="center")
    figure.suptitle(f"F_x–F_y diagram at F_z = {load:.0f} N, μ = {mu}: κ from −1 to +1")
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
    limit = FORCE_RANGE * mu * load * KN
    figure, axes = _model_grid(len(models))
    colours = [f"C{i}" for i in range(len(slip_angles_deg))]
    for ax, (name, model) in zip(axes, models.items(), strict=True):
        largest = 0.0
        for colour, angle in zip(colours, slip_angles_deg, strict=True):
            alpha = np.radians(angle) + 0.0 * kappa
            result = model.forces(kappa, alpha, load, mu=mu)
            braking, lateral = -np.asarray(result.Fx) * KN, np.asarray(result.Fy) * KN
            ax.plot(-kappa, braking, color=colour, label=f"α = {angle:g}°")
            ax.plot(-kappa, lateral, color=colour, linestyle="--")
            largest = max(largest, float(np.max(np.abs(braking))),
                          float(np.max(np.abs(lateral))))
        _clip_forces(ax, name, limit, largest, lower=0.0)
        ax.set_xlabel("braking slip λ = −κ [-]")
        ax.set_ylabel("−F_x (solid), F_y (dashed) [kN]")
        ax.grid(True, alpha=0.3)
    axes[0].legend(fontsize="small")
    figure.suptitle(f"Combined slip while braking at F_z = {load:.0f} N, μ = {mu}")
    return figure


def write_tire_figures(out_dir: str | Path, load: float = 4000.0,
                       models: Mapping[str, TireModel] | None = None) -> list[Path]:
    """Write the lateral, longitudinal, aligning-moment, combined-slip and F_x–F_y figures of
    every model as PNGs.

    Parameters
    ----------
    out_dir
        Folder to write to (created if missing).
    load
        Normal load F_z [N].
    models : mapping of str to TireModel, optional
        The models by display name (default: every model of the catalogue,
        :func:`vdc.tires.catalog.default_models`).

    Returns
    -------
    The paths written.
    """
    models = default_models() if models is None else dict(models)
    figures = {
        "tire_lateral.png": plot_friction_families(models, "lateral", load),
        "tire_longitudinal.png": plot_friction_families(models, "longitudinal", load),
        "tire_aligning_moment.png": plot_aligning_moment(models, load),
        "tire_combined.png": plot_combined_slip(models, load),
        "tire_friction_ellipse.png": plot_friction_ellipse(models, load),
    }
    return save_figures(figures, out_dir, dpi=90)
