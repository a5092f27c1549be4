"""The benchmarks' one timing rule: the median wall time of repeated runs (shared, noisy
machines: a median resists the outliers a mean would take in)."""

from __future__ import annotations

import statistics
import time
from collections.abc import Callable, Mapping


def median_seconds(function, repeats: int) -> float:
    """Median wall time of ``repeats`` calls of ``function()`` [s]."""
    samples = []
    for _ in range(repeats):
        start = time.perf_counter()
        function()
        samples.append(time.perf_counter() - start)
    return statistics.median(samples)


def interleaved_medians(functions: Mapping[str, Callable[[], object]],
                        repeats: int) -> dict[str, float]:
    """Median wall time [s] of each function, the functions called in turn ``repeats`` times
    (A B C A B C ...): a machine whose load drifts during the run moves every case alike, so
    their ratios hold better than when each case is timed in one go."""
    samples: dict[str, list[float]] = {name: [] for name in functions}
    for _ in range(repeats):
        for name, function in functions.items():
            start = time.perf_counter()
            function()
            samples[name].append(time.perf_counter() - start)
    return {name: statistics.median(values) for name, values in samples.items()}
