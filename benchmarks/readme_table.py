"""The README's performance table: a selection of the last full benchmark run's rows, written
between the README's ``<!-- benchmark-table -->`` markers from ``results/results.json``, so that
the README never quotes figures of an older run (a test compares the two).

``run_all.py`` rewrites it after every full run (not after ``--quick`` or ``--only``).

Run:  python benchmarks/readme_table.py   (rewrites the README from the last results.json)
"""

from __future__ import annotations

import json
from pathlib import Path

from report import Row, markdown_table, rows_from_json

HERE = Path(__file__).resolve().parent
README = HERE.parent / "README.md"
RESULTS = HERE / "results" / "results.json"
START, END = "<!-- benchmark-table -->", "<!-- /benchmark-table -->"
SELECTION = (
    ("PlanarVehicle + MF, 1 ms RK4, 10 s", "C-loop limit"),
    ("PlanarVehicle + MF, 1 ms RK4, 10 s", "open loop, compiled"),
    ("PlanarVehicle + MF, 1 ms RK4, 10 s", "closed loop 100 Hz, compiled"),
    ("open loop at equal accuracy, PlanarVehicle + MF, 10 s sine steer + braking",
     "RK4 1 ms, guarded"),
    ("open loop at equal accuracy, PlanarVehicle + MF, 10 s sine steer + braking",
     "ETDRK4 10 ms (default), guarded"),
    ("LQR ESC 100 Hz, 270 deg sine with dwell", "fused, compiled"),
    ("LQR ESC 100 Hz, 270 deg sine with dwell", "numeric (Python controller), compiled"),
    ("rule-based ABS 1 kHz, stop 100 to 15 km/h", "fused, compiled"),
    ("ABS on sensors, 80 km/h to standstill on mu 0.6, per simulated second",
     "on sensors and the speed estimate, fused, compiled"),
    ("ESC on estimates, FMVSS 126 series (25 runs) on mu 0.5, per series",
     "on sensors and estimates, fused"),
    ("sweep of abs_dry, 1 worker, per run", "engine: the stop fused and compiled, one plant"),
    ("sweep of abs_dry, 1 worker, per run", "sweep over road.mu (200 runs)"),
    ("1000 ABS stops x 3 s, 1 kHz, 2 cores",
     "fused compiled, batch on 2 threads (median of 3 rounds)"),
    ("1000 ABS stops x 3 s, 1 kHz, 2 cores",
     "fused compiled, batch on 2 threads, against plain-Python RK4"),
    ("linear MPC, N = 20, per step", "vdc LinearMPC, condensed (OSQP)"),
    ("nonlinear MPC, N = 20, per solve", "RTI, compiled (qrqp)"),
    ("nonlinear MPC, N = 20, per solve", "IPOPT, compiled"),
    ("active suspension, quarter car, per controller step",
     "MPC with preview, N = 30 (OSQP, condensed)"),
    ("command line: import time before it answers", "vdc --help"),
    ("command line: import time before it answers", "vdc scenarios"),
)
"""(benchmark, case) of the rows the README shows; a case matches with its ``(p99 …)`` or
``(worst gap …)``."""


def _matches(row: Row, group: str, case: str) -> bool:
    return row.group == group and (row.case == case or row.case.startswith(f"{case} (p99")
                                   or row.case.startswith(f"{case} (worst gap"))


def selected(rows: list[Row]) -> list[Row]:
    """The rows of :data:`SELECTION`, in its order (a case the run did not measure, such as a
    compiled one on a machine without a compiler, is left out)."""
    return [row for group, case in SELECTION for row in rows if _matches(row, group, case)]


def block(results: dict) -> str:
    """The README's text between the markers, for a ``results.json`` content."""
    rows = selected(rows_from_json(results["rows"]))
    return (f"From the last full run ({results['date']}, Python {results['python']}, "
            f"{results['machine']}; a selection, `benchmarks/results/results.md` has every "
            f"row):\n\n{markdown_table(rows)}")


def rewrite(readme: Path = README, results: Path = RESULTS) -> None:
    """Write :func:`block` of ``results`` between the markers of ``readme``."""
    text = readme.read_text(encoding="utf-8")
    if START not in text or END not in text:
        raise SystemExit(f"{readme} has no {START} … {END} block")
    head, _, rest = text.partition(START)
    _, _, tail = rest.partition(END)
    content = block(json.loads(results.read_text(encoding="utf-8")))
    readme.write_text(f"{head}{START}\n{content}{END}{tail}", encoding="utf-8")


if __name__ == "__main__":
    rewrite()
