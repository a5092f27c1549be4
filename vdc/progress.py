"""A dependency-free progress bar on standard error for long simulation runs."""

from __future__ import annotations

import sys
import time

__all__ = ["ProgressBar"]

REFRESH_INTERVAL = 0.2
"""[s] Wall-clock time between redraws."""
WIDTH = 30
"""Characters of the bar."""


class ProgressBar:
    """``[#####-----]  42 % 4.2/10.0 s`` redrawn in place; does nothing when disabled."""

    def __init__(self, total: float, enabled: bool = True, label: str = "simulate",
                 unit: str = "s") -> None:
        self.total, self.enabled, self.label, self.unit = float(total), enabled, label, unit
        self._last_draw = 0.0

    def update(self, done: float) -> None:
        """Redraw for ``done`` out of ``total`` (at most every REFRESH_INTERVAL)."""
        now = time.monotonic()
        if not self.enabled or (now - self._last_draw < REFRESH_INTERVAL and done < self.total):
            return
        self._last_draw = now
        fraction = min(1.0, done / self.total) if self.total > 0 else 1.0
        filled = round(WIDTH * fraction)
        sys.stderr.write(
            f"\r{self.label} [{'#' * filled}{'-' * (WIDTH - filled)}] {100 * fraction:3.0f} % "
            f"{done:.1f}/{self.total:.1f} {self.unit}"
        )
        sys.stderr.flush()

    def close(self) -> None:
        """End the line."""
        if self.enabled:
            sys.stderr.write("\n")
            sys.stderr.flush()
