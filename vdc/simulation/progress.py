"""Progress bars on standard error for long runs, drawn by tqdm.

Quiet when standard error is not a terminal (CI logs, pipes), so a log never fills with
redraws.
"""

from __future__ import annotations

from tqdm.auto import tqdm

__all__ = ["ProgressBar"]


class ProgressBar:
    """A bar over ``total`` (simulated seconds, runs, ...) that is told how much is done.

    Parameters
    ----------
    total
        The amount at completion, in ``unit``.
    enabled
        ``False``: draws nothing. ``True``: draws when standard error is a terminal.
    label, unit
        Text before the bar and the unit of ``total``.
    """

    def __init__(self, total: float, enabled: bool = True, label: str = "simulate",
                 unit: str = "s") -> None:
        self._bar = tqdm(total=total, desc=label, unit=unit, leave=False,
                         disable=None if enabled else True,
                         bar_format="{l_bar}{bar}| {n:.1f}/{total:.1f} {unit} [{elapsed}]")

    def update(self, done: float) -> None:
        """Move the bar to ``done`` out of ``total``.

        Parameters
        ----------
        done : float
            Work done.
        """
        self._bar.update(done - self._bar.n)

    def close(self) -> None:
        """Remove the bar."""
        self._bar.close()
