"""Running the validations: one by one, on threads of this process, or on an executor.

Every demonstration's validation is an independent search over the same preprocessed input,
which is computed once and shared (threads share it in memory; an executor with a ``share``
method, such as :class:`deduction.distributed.RayExecutor`, stores it once for all tasks).
Results are put back in input order whatever order they finish in, so ties between
validations go to the earlier demonstration, as docs/method.md says.
"""

from __future__ import annotations

import multiprocessing
import os
import sys
import time
from collections.abc import Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ThreadPoolExecutor, wait
from typing import Any, Protocol

from deduction.preprocess import Prepared
from deduction.progress import Tracker
from deduction.validation import ValidationResult, steps_per_validation, validate

MAX_DEFAULT_WORKERS = 2  # the machines this was measured on have 2 cores
MIN_PARALLEL_SECONDS = 0.5  # below this estimate threads are not worth starting


class ValidationExecutor(Protocol):
    """What ``deduce(executor=...)`` needs: ``concurrent.futures.Executor.submit``.

    An executor may also have ``share(value) -> handle``: the prepared input is then passed to
    every task as that handle (e.g. a Ray object reference stored once), not copied per task.
    """

    def submit(self, fn: Any, /, *args: Any) -> Future:  # pragma: no cover - a protocol
        ...


def in_worker_process() -> bool:
    """True inside a multiprocessing pool worker or a Ray task or actor."""
    if multiprocessing.parent_process() is not None:
        return True
    ray = sys.modules.get("ray")
    if ray is None:
        return False
    try:
        if not ray.is_initialized():
            return False
        context = ray.get_runtime_context()
        return context.worker.mode == ray.WORKER_MODE
    except Exception:  # noqa: BLE001 - any Ray without these attributes is not a worker
        return False


def available_cores() -> int:
    """CPUs this process may run on."""
    try:
        return len(os.sched_getaffinity(0))
    except AttributeError:  # not Linux
        return os.cpu_count() or 1


CPU_SAMPLE_SECONDS = 0.05  # s: how long idle_cores watches /proc/stat (10 jiffies on 2 CPUs)
PROC_STAT = "/proc/stat"


def _cpu_jiffies() -> tuple[int, int] | None:
    """(idle, total) jiffies since boot of the CPUs this process may run on, from
    /proc/stat (idle includes iowait; total includes the time the hypervisor stole); None
    where there is no such file (not Linux)."""
    try:
        allowed = os.sched_getaffinity(0)
        with open(PROC_STAT, encoding="ascii") as stat:
            lines = stat.read().splitlines()
    except (AttributeError, OSError):
        return None
    idle = total = 0
    for line in lines:
        name, *fields = line.split()
        if not name.startswith("cpu") or name == "cpu" or int(name[3:]) not in allowed:
            continue
        jiffies = [int(field) for field in fields[:8]]  # user .. steal (guest is in user)
        idle += jiffies[3] + jiffies[4]
        total += sum(jiffies)
    return (idle, total) if total else None


def idle_cores() -> float:
    """Cores idle right now: their idle share over CPU_SAMPLE_SECONDS times their number.

    The caller sleeps while it watches, so its own work does not count: the 1-minute load
    average counts it (a benchmark or a loop of deductions sees a load of about 1 from
    itself and would never start the second thread). Time the hypervisor steals counts as
    busy. Where /proc/stat is missing: cores minus the 1-minute load average; where that is
    missing too, every core.
    """
    before = _cpu_jiffies()
    if before is not None:
        time.sleep(CPU_SAMPLE_SECONDS)
        after = _cpu_jiffies()
        if after is not None and after[1] > before[1]:
            share = (after[0] - before[0]) / (after[1] - before[1])
            return available_cores() * share
    try:
        load = os.getloadavg()[0]
    except (AttributeError, OSError):  # not available: assume an idle machine
        load = 0.0
    return available_cores() - load


def default_workers(count: int, estimate: float) -> int:
    """Threads for ``count`` validations expected to take ``estimate`` seconds on one core.

    One inside a worker process (the pool already fills the cores), for short deductions, and
    when no core is idle (a second thread then only competes: on the shared 2-core machine two
    threads gave 1.7-1.9x when it was quiet and 0.7-0.9x under a load of 5-15); otherwise one
    per idle core, at most ``MAX_DEFAULT_WORKERS``.
    """
    if in_worker_process() or estimate < MIN_PARALLEL_SECONDS:
        return 1
    idle = int(idle_cores() + 0.5)
    return max(1, min(count, idle, available_cores(), MAX_DEFAULT_WORKERS))


def run_validations(
    prepared: Prepared,
    workers: int,
    executor: ValidationExecutor | None,
    tracker: Tracker,
) -> list[ValidationResult]:
    """The result of every demonstration as ``V``, in input order."""
    count = len(prepared.scaled_poses)
    indices = range(count)
    if executor is not None:
        return _on_executor(prepared, executor, tracker)
    if workers == 1:
        return [validate(prepared, index, tracker.step) for index in indices]
    with ThreadPoolExecutor(max_workers=workers) as pool:
        futures = [pool.submit(validate, prepared, index, tracker.step) for index in indices]
        return [future.result() for future in futures]


def _on_executor(
    prepared: Prepared, executor: ValidationExecutor, tracker: Tracker
) -> list[ValidationResult]:
    share = getattr(executor, "share", None)
    shared = share(prepared) if callable(share) else prepared
    count = len(prepared.scaled_poses)
    futures: dict[Future, int] = {executor.submit(validate, shared, i): i for i in range(count)}
    results: list[ValidationResult | None] = [None] * count
    pending = set(futures)
    steps = steps_per_validation(len(prepared.names))
    try:
        while pending:
            done, pending = wait(pending, return_when=FIRST_COMPLETED)
            for future in done:
                results[futures[future]] = future.result()
                tracker.step(steps)
    finally:
        for future in pending:
            future.cancel()
    return _complete(results)


def _complete(results: Sequence[ValidationResult | None]) -> list[ValidationResult]:
    missing = [i for i, r in enumerate(results) if r is None]
    if missing:
        raise RuntimeError(f"validations {missing} returned no result")
    return list(results)  # type: ignore[arg-type]
