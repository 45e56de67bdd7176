"""The sample times of a CSV demonstration: checked for a constant rate, the rate recovered."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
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


@dataclass(frozen=True)
class Jitter:
    """How uneven a recording's sample times are.

    Attributes
    ----------
    period : float
        Median interval between samples, s.
    largest : float
        Largest deviation of an interval from ``period``, s.
    spread : float
        Standard deviation of the intervals, s.
    """

    period: float
    largest: float
    spread: float

    @property
    def constant(self) -> bool:
        """Within :data:`RATE_TOLERANCE` of one constant rate."""
        return self.largest <= RATE_TOLERANCE * self.period

    def describe(self) -> str:
        """``"jitter up to 2.1 ms (sd 1.2 ms) around 8.33 ms (120 Hz)"``."""
        return (f"jitter up to {self.largest * 1e3:.3g} ms (sd {self.spread * 1e3:.3g} ms) "
                f"around {self.period * 1e3:.3g} ms ({1 / self.period:.4g} Hz)")


def jitter(times: np.ndarray) -> Jitter:
    """The :class:`Jitter` of increasing sample times (L,), s."""
    intervals = np.diff(np.asarray(times, dtype=np.float64))
    period = float(np.median(intervals))
    return Jitter(period, float(np.abs(intervals - period).max()), float(intervals.std()))


def check_times(times: np.ndarray, lines: Sequence[int], path: Path,
                constant: bool = True) -> None:
    """Refuse sample times that are not finite, not increasing, or (``constant``) not at a
    constant rate; the message of uneven times names the fix (resampling)."""
    bad = np.flatnonzero(~np.isfinite(times))
    if bad.size:
        raise DemonstrationFileError(f"{path}: line {lines[bad[0]]}: time t is {times[bad[0]]}")
    intervals = np.diff(times)
    back = np.flatnonzero(intervals <= 0)
    if not constant and back.size:
        k = int(back[0])
        raise DemonstrationFileError(
            f"{path}: line {lines[k + 1]}: time t = {times[k + 1]:.6g} s is not after the "
            f"previous sample's {times[k]:.6g} s; sample times must increase")
    if not constant:
        return
    period = float(np.median(intervals))
    deviation = np.abs(intervals - period)
    if not period > 0 or deviation.max() > RATE_TOLERANCE * period:
        worst = int(np.argmax(deviation)) if period > 0 else int(np.argmin(intervals))
        raise DemonstrationFileError(
            f"{path}: sample times are not at a constant rate (line {lines[worst + 1]}: "
            f"interval {intervals[worst]:.6g} s against the median {period:.6g} s); to "
            "interpolate them onto a uniform grid pass --resample HZ (python -m deduction "
            "deduce) or use deduction.io.load_recording_csv and deduction.recordings.resampled"
        )
