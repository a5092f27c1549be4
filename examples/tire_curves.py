"""Tyre curves of every model: F_y–α, F_x–κ and M_z–α at μ ∈ {0.2, 0.35, 0.6, 0.9}, the
combined-slip family F_x/F_y for α ∈ {0, 2, 5, 10}° and the F_x–F_y diagram, saved as PNG.

Run:  python examples/tire_curves.py --out out/ [--quick]
"""

from __future__ import annotations

import argparse

from vdc.plots.tires import write_tire_figures
from vdc.tires import default_models

QUICK_MODELS = 3
"""Models drawn with --quick: the first of the catalogue (the lecture's Magic Formula first)."""


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--out", default="out", help="output folder")
    parser.add_argument("--load", type=float, default=4000.0, help="normal load Fz [N]")
    parser.add_argument("--quick", action="store_true",
                        help=f"the first {QUICK_MODELS} models only (tests)")
    arguments = parser.parse_args()
    models = default_models()
    if arguments.quick:
        models = dict(list(models.items())[:QUICK_MODELS])
    for path in write_tire_figures(arguments.out, load=arguments.load, models=models):
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
