"""Saving matplotlib figures: one place for the folder, the file names and the resolution.

Library code builds figures with matplotlib's object API (``Figure``, no pyplot), so nothing
ever opens a window; this writes them.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import numpy as np
from matplotlib.figure import Figure

__all__ = ["label_time_axes", "save_figures"]


def label_time_axes(axes, ylabels, titles=None) -> None:
    """Y label (with its unit: ``"speed [km/h]"``), title, time label, light grid and a small
    legend on each axis of a time-series grid.

    Parameters
    ----------
    axes : sequence of matplotlib.axes.Axes
        The axes of the grid.
    ylabels : sequence of str
        The y labels.
    titles : sequence of str, optional
        The titles.
    """
    titles = titles if titles is not None else [None] * len(ylabels)
    for axis, ylabel, title in zip(np.ravel(axes), ylabels, titles, strict=True):
        axis.set_ylabel(ylabel)
        if title:
            axis.set_title(title)
        axis.set_xlabel("time [s]")
        axis.grid(True, alpha=0.3)
        if axis.get_legend_handles_labels()[0]:
            axis.legend(fontsize="small")


def save_figures(figures: Mapping[str, Figure], out_dir: str | Path, dpi: int = 100) -> list[Path]:
    """Write each figure to ``out_dir/<name>`` (the folder is created if missing).

    Parameters
    ----------
    figures
        File name (with its extension, e.g. ``"bode.png"``) to figure.
    out_dir
        Output folder.
    dpi
        Resolution [dots per inch].

    Returns
    -------
    The paths written, in the order of ``figures``.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for name, figure in figures.items():
        path = out / name
        figure.savefig(path, dpi=dpi)
        paths.append(path)
    return paths
