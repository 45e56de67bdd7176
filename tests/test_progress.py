"""Tests of deduction.progress: the cost estimate and the progress reports of deduce."""

from __future__ import annotations

import io

import numpy as np
import pytest
from demo_factory import random_demonstrations

from deduction import deduce
from deduction.progress import LENGTH_EXPONENT, MOVE_SECONDS, Tracker, estimated_seconds
from deduction.validation import steps_per_validation


def test_estimate_grows_with_length_count_and_objects_and_divides_by_workers():
    base = estimated_seconds([600] * 8, 5)
    moves = 8 * MOVE_SECONDS * 600.0**3
    assert estimated_seconds([1200] * 8, 5) == pytest.approx(
        (base - moves) * 2**LENGTH_EXPONENT + 8 * moves
    )
    assert estimated_seconds([600] * 16, 5) == pytest.approx(
        (base - moves) * 16 * 15 / (8 * 7) + 2 * moves
    )
    assert estimated_seconds([600] * 8, 10) == pytest.approx(2 * base - moves)
    assert estimated_seconds([600] * 8, 5, workers=2) == pytest.approx(base / 2)
    assert 5 < base < 600  # 20 s at 30 Hz, R = 8: tens of seconds on one core


@pytest.mark.parametrize("workers", [1, 2])
def test_callback_counts_every_step_in_order(workers):
    demos = random_demonstrations(np.random.default_rng(3), 3, (9, 11), names=("B", "C"))
    calls: list[tuple[int, int]] = []
    deduce(demos, min_duration=0.2, workers=workers, progress=lambda d, t: calls.append((d, t)))
    total = 3 * steps_per_validation(3)  # B, C and the background
    assert calls[-1] == (total, total)
    assert [d for d, _ in calls] == sorted(d for d, _ in calls)
    assert {t for _, t in calls} == {total}


def test_bar_only_when_asked_or_interactive():
    out = io.StringIO()
    tracker = Tracker(4, False, 100.0)
    assert tracker._bar is None
    tracker = Tracker(4, None, 100.0)  # pytest's stderr is not a terminal
    assert tracker._bar is None
    tracker = Tracker(4, True, 1.0)
    assert tracker._bar is not None
    tracker._bar.fp = out
    tracker.step(2)
    tracker.finish()
    assert tracker.done == 4


def test_compile_timer_counts_a_compilation_and_not_a_call():
    from numba import njit

    from deduction.progress import CompileTimer

    @njit
    def twice(x):
        return 2 * x

    with CompileTimer() as first:
        assert twice(3) == 6
    with CompileTimer() as second:
        assert twice(4) == 8
    assert first.seconds > 0.01  # numba compiles on the first call
    assert second.seconds == 0.0
