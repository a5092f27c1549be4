"""The benchmarks' one timing rule: the median wall time of repeated runs (shared, noisy
machines: a median resists the outliers a mean would take in)."""

from __future__ import annotations

import statistics
import time


def median_seconds(function, repeats: int) -> float:
    """Median wall time of ``repeats`` calls of ``function()`` [s]."""
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)
