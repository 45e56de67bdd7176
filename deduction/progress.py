"""What a deduction will cost before it starts, and word of its progress while it runs.

The cost model was fitted on ``tests/benchmarks/bench_deduction.py`` (synthetic 4-cup pouring,
CPU seconds of one worker on this 2-core machine): each validating demonstration ``V`` costs
about ``SECONDS_PER_UNIT · S · (R - 1) · L_V^LENGTH_EXPONENT + MOVE_SECONDS · L_V³`` seconds.
The similar function's passes and the dynamic program scale with the number of training
demonstrations and of objects, and the pruning keeps their growth in ``L`` below the unpruned
``L³``; the move tables of ``V`` cost ``L³`` alone (they dominate for few, long
demonstrations: R = 2, L ~ 1900 took 65 CPU s, 2.3 GB). Real recordings whose
demonstrations differ more than the synthetic ones prune less: read the estimate as an order of
magnitude.
"""

from __future__ import annotations

import sys
import threading
from collections.abc import Callable, Sequence

SECONDS_PER_UNIT = 1.4e-8  # s per (object, training demonstration, L_V^2.5), one core, fitted
LENGTH_EXPONENT = 2.5  # fitted over L = 120 .. 600 (bench_deduction.py: L^2.53 in CPU time)
MOVE_SECONDS = 1.4e-9  # s per L_V^3: the move tables (0.3 s at L = 600)
BAR_AFTER_SECONDS = 5.0  # progress=None shows a bar on an interactive stderr past this estimate

Progress = Callable[[int, int], None]  # (steps done, steps in all)


def estimated_seconds(lengths: Sequence[int], n_objects: int, workers: int = 1) -> float:
    """Expected wall time of :func:`deduction.deduce`, seconds (an order of magnitude).

    Parameters
    ----------
    lengths : sequence of int
        ``L`` of every demonstration (samples), R of them.
    n_objects : int
        ``S``, objects including the background.
    workers : int
        Validations run at once; on a machine with a core per worker the time divides by it.
    """
    count = len(lengths)
    total = sum(
        SECONDS_PER_UNIT * n_objects * (count - 1) * float(length) ** LENGTH_EXPONENT
        + MOVE_SECONDS * float(length) ** 3
        for length in lengths
    )
    return total / max(1, min(workers, count))


class Tracker:
    """Counts steps from any thread and passes them to a callback or a tqdm bar.

    Parameters
    ----------
    total : int
        Steps in all.
    progress : callable, bool or None
        A callable gets ``(done, total)`` after every step; True shows a tqdm bar on stderr;
        None shows one only when stderr is interactive and ``estimate`` exceeds
        ``BAR_AFTER_SECONDS``; False says nothing.
    estimate : float
        Expected seconds (shown on the bar).
    """

    def __init__(self, total: int, progress: Progress | bool | None, estimate: float) -> None:
        self.total = total
        self.done = 0
        self._lock = threading.Lock()
        self._callback: Progress | None = None
        self._bar = None
        if callable(progress):
            self._callback = progress
        elif progress or (
            progress is None and estimate > BAR_AFTER_SECONDS and _interactive_stderr()
        ):
            from tqdm import tqdm

            self._bar = tqdm(total=total, desc=f"deduce (~{estimate:.0f} s expected)",
                             unit="step", file=sys.stderr)  # fmt: skip

    def step(self, count: int = 1) -> None:
        """``count`` more steps are done."""
        with self._lock:
            self.done = min(self.total, self.done + count)
            done = self.done
            if self._bar is not None:
                self._bar.update(done - self._bar.n)
            if self._callback is not None:  # under the lock: calls arrive in order
                self._callback(done, self.total)

    def finish(self) -> None:
        """Every step is done (also those a second coarse pass did not count)."""
        if self.done < self.total:
            self.step(self.total - self.done)
        if self._bar is not None:
            self._bar.close()


def _interactive_stderr() -> bool:
    try:
        return sys.stderr.isatty()
    except (AttributeError, ValueError):
        return False


class CompileTimer:
    """Seconds numba spends compiling (or loading cached machine code) inside a ``with`` block.

    The first deduction in a process compiles the kernels (seconds on a fresh machine, less
    from numba's cache): a time reported for the search subtracts :attr:`seconds`. Counted
    through numba's ``numba:compile`` events, the outermost of nested compilations only.
    """

    def __init__(self) -> None:
        self.seconds = 0.0
        self._timer = None

    def _add(self, seconds: float) -> None:
        self.seconds += seconds

    def __enter__(self) -> CompileTimer:
        from numba.core.event import install_timer

        self._timer = install_timer("numba:compile", self._add)
        self._timer.__enter__()
        return self

    def __exit__(self, *exc_info) -> None:
        self._timer.__exit__(*exc_info)
