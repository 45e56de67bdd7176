"""The sample times of a CSV demonstration: checked for a constant rate, the rate recovered."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import numpy as np

from deduction.files.common import DemonstrationFileError

RATE_TOLERANCE = 1e-3  # relative spread of sample intervals accepted as one constant rate
MAX_RATE_DIGITS = 17  # significant digits that identify any float64
RATE_ULPS = 16  # float steps around the estimated rate searched for the one written


def rate_from_times(times: np.ndarray) -> float:
    """The rate of sample times ``t``: exactly the one they were written with when there is one.

    Files written here hold ``t = k / rate`` (``repr``). A float near ``(L - 1) / t_last`` that
    gives those floats back is the rate: the shortest decimal first (30, 29.97), then the
    floats within ``RATE_ULPS`` steps of the estimate (the one with the shortest ``repr``).
    Other files (hand-written, rounded or offset times) get ``(L - 1) / (t_last - t_0)``
    rounded to 6 decimals.
    """
    estimate = (len(times) - 1) / float(times[-1] - times[0])
    if times[0] != 0.0:
        return float(np.round(estimate, 6))
    steps = np.arange(len(times), dtype=np.float64)

    def gives_back(rate: float) -> bool:
        return rate > 0 and np.array_equal(steps / rate, times)

    for digits in range(1, MAX_RATE_DIGITS):
        candidate = float(f"{estimate:.{digits}g}")
        if gives_back(candidate):
            return candidate
    below = above = estimate
    candidates = [estimate]
    for _ in range(RATE_ULPS):
        below, above = float(np.nextafter(below, 0.0)), float(np.nextafter(above, np.inf))
        candidates += [below, above]
    found = [c for c in candidates if gives_back(c)]
    if found:
        return min(found, key=lambda c: len(repr(c)))
    return float(np.round(estimate, 6))


def check_times(times: np.ndarray, lines: Sequence[int], path: Path) -> None:
    """Refuse sample times that are not finite or not at a constant rate."""
    bad = np.flatnonzero(~np.isfinite(times))
    if bad.size:
        raise DemonstrationFileError(f"{path}: line {lines[bad[0]]}: time t is {times[bad[0]]}")
    intervals = np.diff(times)
    period = float(np.median(intervals))
    deviation = np.abs(intervals - period)
    if not period > 0 or deviation.max() > RATE_TOLERANCE * period:
        worst = int(np.argmax(deviation)) if period > 0 else int(np.argmin(intervals))
        raise DemonstrationFileError(
            f"{path}: sample times are not at a constant rate (line {lines[worst + 1]}: "
            f"interval {intervals[worst]:.6g} s against the median {period:.6g} s)"
        )
