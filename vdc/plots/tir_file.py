"""The standard figures of a Magic Formula ``.tir`` tyre, in the file's TNO ISO-W axes.

Three figures, as tyre engineers read them (Pacejka 2012, figs. 4.13–4.20):

- pure slip: F_x(κ), F_y(α) and M_z(α) at four loads (F_z0 × 0.5, 1, 1.5, 2, within the file's
  FZMAX) at zero camber, and the same three at F_z0 for three cambers (0 and ± the smaller of
  3° and the file's camber range);
- combined slip: F_x(κ) for a family of slip angles, F_y(α) for a family of slips, and the
  F_x–F_y diagram (κ swept from −1 to 1 at each slip angle: the friction ellipse);
- moments: the overturning moment M_x(α) and the rolling resistance moment M_y(κ) at the loads.

Slip angles are plotted in degrees over ±15°, κ over [−1, 1] (within the file's ranges).
ISO-W: a positive slip angle gives a negative lateral force, a positive aligning moment.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
from matplotlib.figure import Figure
from matplotlib.ticker import FuncFormatter

from vdc.plots.figures import save_figures
from vdc.tires.mf_tire import MagicFormulaTire

__all__ = ["LOAD_FACTORS", "plot_combined_slip", "plot_moments", "plot_pure_slip",
           "write_tir_figures"]

LOAD_FACTORS = (0.5, 1.0, 1.5, 2.0)
"""Loads of the families, as multiples of the file's nominal load F_z0 [-]."""
SLIP_ANGLE_LIMIT_DEG = 15.0
"""Half-range of the slip-angle axes [deg]."""
CAMBER_DEG = 3.0
"""Camber of the camber family (within the file's range) [deg]."""
COMBINED_SLIP_ANGLES_DEG = (0.0, 2.0, 4.0, 8.0)
"""Slip angles of the combined-slip families [deg]."""
COMBINED_SLIPS = (0.0, -0.05, -0.1, -0.2)
"""Longitudinal slips of the F_y(α) family under braking [-]."""
POINTS = 241
"""Points per curve."""


_kilo = FuncFormatter(lambda value, _position: f"{value / 1000:g}")
"""Tick labels in thousands (forces in kN on axes computed in N)."""


def _loads(tire: MagicFormulaTire) -> list[float]:
    c = tire.coefficients
    loads = [factor * c["FNOMIN"] for factor in LOAD_FACTORS]
    return [load for load in loads if load <= c["FZMAX"]] or [min(c["FNOMIN"], c["FZMAX"])]


def _slip_axes(tire: MagicFormulaTire):
    c = tire.coefficients
    kappa = np.linspace(max(-1.0, c["KPUMIN"]), min(1.0, c["KPUMAX"]), POINTS)
    limit = min(np.radians(SLIP_ANGLE_LIMIT_DEG), c["ALPMAX"], -c["ALPMIN"])
    return kappa, np.linspace(-limit, limit, POINTS)


def _cambers(tire: MagicFormulaTire) -> list[float]:
    c = tire.coefficients
    size = min(np.radians(CAMBER_DEG), c["CAMMAX"], -c["CAMMIN"])
    return [0.0, size, -size] if size > 0 else [0.0]


def _label_axes(ax, xlabel: str, ylabel: str) -> None:
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.grid(True, alpha=0.3)
    ax.axhline(0.0, color="0.6", linewidth=0.6)
    ax.axvline(0.0, color="0.6", linewidth=0.6)


def _no_moment(ax, name: str) -> None:
    ax.text(0.5, 0.5, f"{name}: the file gives no\nUNLOADED_RADIUS", ha="center",
            va="center", transform=ax.transAxes)
    ax.set_axis_off()


def _title(tire: MagicFormulaTire) -> str:
    return f"{Path(tire.coefficients.source).name} (MF {tire.version}, ISO-W axes)"


def plot_pure_slip(tire: MagicFormulaTire) -> Figure:
    """F_x(κ), F_y(α), M_z(α): at four loads (top row) and three cambers at F_z0 (bottom).

    Parameters
    ----------
    tire : MagicFormulaTire
        The tyre.
    """
    kappa, alpha = _slip_axes(tire)
    zero_k, zero_a = 0.0 * kappa, 0.0 * alpha
    figure = Figure(figsize=(15, 8.5), layout="constrained")
    axes = figure.subplots(2, 3)
    families = [(f"F_z = {load:.0f} N", load, 0.0) for load in _loads(tire)]
    cambers = [(f"γ = {np.degrees(g):+.1f}°", tire.coefficients["FNOMIN"], g)
               for g in _cambers(tire)]
    for row, family in zip(axes, (families, cambers), strict=True):
        for label, load, gamma in family:
            longitudinal = tire.evaluate(kappa, zero_k, load, gamma)
            lateral = tire.evaluate(zero_a, alpha, load, gamma)
            row[0].plot(kappa, longitudinal["Fx"], label=label)
            row[1].plot(np.degrees(alpha), lateral["Fy"], label=label)
            if tire.has_moments:
                row[2].plot(np.degrees(alpha), lateral["Mz"], label=label)
        _label_axes(row[0], "longitudinal slip κ [-]", "F_x [kN]")
        _label_axes(row[1], "slip angle α [deg]", "F_y [kN]")
        for ax in row[:2]:
            ax.yaxis.set_major_formatter(_kilo)
            ax.legend(fontsize="small")
        if tire.has_moments:
            _label_axes(row[2], "slip angle α [deg]", "M_z [N m]")
            row[2].legend(fontsize="small")
        else:
            _no_moment(row[2], "M_z")
    axes[0, 0].set_title("pure longitudinal slip")
    axes[0, 1].set_title("pure lateral slip")
    axes[0, 2].set_title("aligning moment")
    figure.suptitle(f"{_title(tire)}: pure slip at four loads (top) and three cambers at "
                    f"F_z0 = {tire.coefficients['FNOMIN']:.0f} N (bottom)")
    return figure


def plot_combined_slip(tire: MagicFormulaTire) -> Figure:
    """F_x(κ) per slip angle, F_y(α) per braking slip, and the F_x–F_y diagram, at F_z0.

    Parameters
    ----------
    tire : MagicFormulaTire
        The tyre.
    """
    kappa, alpha = _slip_axes(tire)
    load = tire.coefficients["FNOMIN"]
    figure = Figure(figsize=(15, 4.8), layout="constrained")
    ax_x, ax_y, ax_xy = figure.subplots(1, 3)
    for angle in COMBINED_SLIP_ANGLES_DEG:
        result = tire.evaluate(kappa, np.radians(angle) + 0.0 * kappa, load)
        ax_x.plot(kappa, result["Fx"], label=f"α = {angle:g}°")
        ax_xy.plot(result["Fx"], result["Fy"], label=f"α = {angle:g}°")
    for slip in COMBINED_SLIPS:
        result = tire.evaluate(slip + 0.0 * alpha, alpha, load)
        ax_y.plot(np.degrees(alpha), result["Fy"], label=f"κ = {slip:g}")
    _label_axes(ax_x, "longitudinal slip κ [-]", "F_x [kN]")
    _label_axes(ax_y, "slip angle α [deg]", "F_y [kN]")
    _label_axes(ax_xy, "F_x [kN]", "F_y [kN]")
    ax_xy.xaxis.set_major_formatter(_kilo)
    ax_xy.set_aspect("equal", adjustable="datalim")
    for ax in (ax_x, ax_y, ax_xy):
        ax.yaxis.set_major_formatter(_kilo)
        ax.legend(fontsize="small")
    ax_x.set_title("F_x(κ) at slip angles α")
    ax_y.set_title("F_y(α) at braking slips κ")
    ax_xy.set_title("F_x–F_y, κ swept from −1 to 1")
    figure.suptitle(f"{_title(tire)}: combined slip at F_z0 = {load:.0f} N")
    return figure


def plot_moments(tire: MagicFormulaTire) -> Figure:
    """Overturning moment M_x(α) and rolling resistance moment M_y(κ) at four loads.

    Parameters
    ----------
    tire : MagicFormulaTire
        The tyre.
    """
    kappa, alpha = _slip_axes(tire)
    figure = Figure(figsize=(11, 4.5), layout="constrained")
    ax_mx, ax_my = figure.subplots(1, 2)
    if not tire.has_moments:
        _no_moment(ax_mx, "M_x")
        _no_moment(ax_my, "M_y")
    else:
        for load in _loads(tire):
            ax_mx.plot(np.degrees(alpha), tire.evaluate(0.0 * alpha, alpha, load)["Mx"],
                       label=f"F_z = {load:.0f} N")
            ax_my.plot(kappa, tire.evaluate(kappa, 0.0 * kappa, load)["My"],
                       label=f"F_z = {load:.0f} N")
        _label_axes(ax_mx, "slip angle α [deg]", "M_x [N m]")
        _label_axes(ax_my, "longitudinal slip κ [-]", "M_y [N m]")
        ax_mx.legend(fontsize="small")
        ax_my.legend(fontsize="small")
        ax_mx.set_title("overturning moment")
        ax_my.set_title(f"rolling resistance moment at V_x = {tire.coefficients['LONGVL']:g} m/s")
    figure.suptitle(f"{_title(tire)}: moments")
    return figure


def write_tir_figures(tire: MagicFormulaTire, out_dir: str | Path) -> list[Path]:
    """Write the pure-slip, combined-slip and moment figures of ``tire`` as PNGs named after
    its file (``<stem>_pure_slip.png``, ``<stem>_combined_slip.png``, ``<stem>_moments.png``).

    Parameters
    ----------
    tire : MagicFormulaTire
        The tyre.
    out_dir : str or path
        The folder to write into.
    """
    stem = Path(tire.coefficients.source).stem
    figures = {
        f"{stem}_pure_slip.png": plot_pure_slip(tire),
        f"{stem}_combined_slip.png": plot_combined_slip(tire),
        f"{stem}_moments.png": plot_moments(tire),
    }
    return save_figures(figures, out_dir, dpi=90)
