"""Tests of deduction.parallel: threads and executors give the local result, in input order."""

from __future__ import annotations

import multiprocessing
from concurrent.futures import Future, ProcessPoolExecutor

import numpy as np
import pytest
from demo_factory import pouring_demonstrations, random_demonstrations

from deduction import deduce
from deduction.parallel import default_workers, in_worker_process


def _same(a, b) -> None:
    assert a.scores == b.scores
    assert a.validating_index == b.validating_index
    assert a.motion_indices == b.motion_indices
    assert a.events == b.events


class ReversedExecutor:
    """Runs every task at submission but completes the futures last-submitted first."""

    def __init__(self) -> None:
        self.shared: list[object] = []
        self._futures: list[tuple[Future, object]] = []

    def share(self, value):
        self.shared.append(value)
        return value

    def submit(self, fn, /, *args):
        future: Future = Future()
        self._futures.append((future, fn(*args)))
        if len(self._futures) == len(self.shared[0].scaled_poses):
            for waiting, value in reversed(self._futures):
                waiting.set_result(value)
        return future


def test_two_threads_give_the_single_thread_result():
    demos = pouring_demonstrations(np.random.default_rng(4), 4, ("B", "C"))
    _same(deduce(demos, workers=2), deduce(demos, workers=1))


def test_a_process_pool_gives_the_local_result():
    demos = random_demonstrations(np.random.default_rng(6), 3, (9, 12), names=("B",))
    with ProcessPoolExecutor(2, mp_context=multiprocessing.get_context("spawn")) as pool:
        _same(deduce(demos, executor=pool), deduce(demos, workers=1))


def test_ties_go_to_the_earlier_demonstration_whatever_the_completion_order():
    demo = random_demonstrations(np.random.default_rng(8), 1, (12, 12), names=("B",))[0]
    executor = ReversedExecutor()
    result = deduce([demo, demo, demo], executor=executor)
    assert len(executor.shared) == 1  # the prepared input is shared once, not per task
    assert result.scores[0] == result.scores[1] == result.scores[2]
    assert result.validating_index == 0
    _same(result, deduce([demo, demo, demo], workers=1))


def test_default_is_one_thread_in_a_pool_worker_and_for_short_deductions():
    assert default_workers(8, 0.01) == 1
    assert default_workers(1, 100.0) == 1
    assert not in_worker_process()
    context = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(1, mp_context=context) as pool:
        assert pool.submit(in_worker_process).result() is True
        assert pool.submit(default_workers, 8, 100.0).result() == 1


def test_default_is_two_threads_only_with_idle_cores(monkeypatch, tmp_path):
    import deduction.parallel as parallel

    monkeypatch.setattr(parallel, "available_cores", lambda: 2)
    monkeypatch.setattr(parallel, "PROC_STAT", str(tmp_path / "missing"))  # the load average
    monkeypatch.setattr(parallel.os, "getloadavg", lambda: (0.1, 0.1, 0.1))
    assert parallel.default_workers(8, 100.0) == 2
    assert parallel.default_workers(8, 0.1) == 1  # too short to pay
    monkeypatch.setattr(parallel.os, "getloadavg", lambda: (4.0, 4.0, 4.0))
    assert parallel.default_workers(8, 100.0) == 1


def _proc_stat(path, idle: tuple[int, int], busy: tuple[int, int], steal: int = 0) -> None:
    """A /proc/stat of two CPUs: per CPU user nice system idle iowait irq softirq steal."""
    lines = ["cpu  0 0 0 0 0 0 0 0 0 0"]
    for cpu in range(2):
        lines.append(f"cpu{cpu} {busy[cpu]} 0 0 {idle[cpu]} 0 0 0 {steal} 0 0")
    path.write_text("\n".join(lines + ["intr 1 2 3", "ctxt 4"]) + "\n")


def test_idle_cores_watch_the_cpus_not_the_load_average(monkeypatch, tmp_path):
    import deduction.parallel as parallel

    stat = tmp_path / "stat"
    monkeypatch.setattr(parallel, "PROC_STAT", str(stat))
    monkeypatch.setattr(parallel, "available_cores", lambda: 2)
    monkeypatch.setattr(parallel.os, "sched_getaffinity", lambda pid: {0, 1})
    monkeypatch.setattr(parallel.os, "getloadavg", lambda: (1.0, 1.0, 1.0))  # our own load
    samples = iter([((100, 100), (50, 50)), ((110, 110), (50, 50)),  # both idle: 2 threads
                    ((100, 100), (50, 50)), ((110, 100), (50, 60)),  # one busy: 1
                    ((100, 100), (50, 50)), ((105, 105), (50, 50))])
    monkeypatch.setattr(parallel.time, "sleep", lambda seconds: _proc_stat(stat, *next(samples)))
    for expected in (2, 1):
        _proc_stat(stat, *next(samples))
        assert parallel.default_workers(8, 100.0) == expected
    _proc_stat(stat, *next(samples))
    assert parallel.idle_cores() == pytest.approx(2.0)
    _proc_stat(stat, (100, 100), (50, 50))  # stolen time is busy time
    monkeypatch.setattr(parallel.time, "sleep",
                        lambda seconds: _proc_stat(stat, (105, 105), (50, 50), steal=5))
    assert parallel.idle_cores() == pytest.approx(1.0)
    monkeypatch.setattr(parallel.os, "sched_getaffinity", lambda pid: {1})  # only CPU 1 counts
    monkeypatch.setattr(parallel, "available_cores", lambda: 1)
    _proc_stat(stat, (100, 100), (50, 50))
    monkeypatch.setattr(parallel.time, "sleep",
                        lambda seconds: _proc_stat(stat, (100, 110), (60, 50)))
    assert parallel.idle_cores() == pytest.approx(1.0)


def test_bad_worker_count_is_refused():
    demos = random_demonstrations(np.random.default_rng(1), 2, (8, 9), names=("B",))
    with pytest.raises(ValueError, match="at least 1"):
        deduce(demos, workers=0)
