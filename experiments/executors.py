"""Where tasks run: in this process, in a local process pool (the default), or on Ray.

Every executor calls the same ``experiments.tasks.run_task`` on the same pickled ``Task``, and
every task carries its own seed, so results do not depend on the executor, the number of
workers or the order in which tasks finish.
"""

from __future__ import annotations

import multiprocessing
import os
from collections.abc import Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from typing import Protocol

from experiments.tasks import Task, TaskResult, run_task
from sim import extras

DEFAULT_WORKERS = 2  # this machine has 2 cores but about one core of throughput (measured)


class Executor(Protocol):
    """Runs tasks and yields their results as they finish."""

    name: str

    def map(self, tasks: Sequence[Task], *, serial: bool = False) -> Iterator[TaskResult]:
        """Results of ``tasks`` in completion order; ``serial`` runs one at a time."""
        ...

    def close(self) -> None:
        """Release workers."""
        ...


class LocalExecutor:
    """A process pool of at most ``workers`` processes; one worker runs in this process.

    Parameters
    ----------
    workers : int
        Number of worker processes; 1 runs the tasks inline (no pickling, easiest to debug).
    """

    name = "local"

    def __init__(self, workers: int = DEFAULT_WORKERS) -> None:
        if workers < 1:
            raise ValueError(f"workers must be at least 1; got {workers}")
        self.workers = workers

    def map(self, tasks: Sequence[Task], *, serial: bool = False) -> Iterator[TaskResult]:
        workers = 1 if serial else min(self.workers, len(tasks))
        if workers <= 1:
            for task in tasks:
                yield run_task(task)
            return
        # spawn: a fresh interpreter per worker, safe with numba and MuJoCo state.
        context = multiprocessing.get_context("spawn")
        with ProcessPoolExecutor(max_workers=workers, mp_context=context) as pool:
            pending: set[Future[TaskResult]] = {pool.submit(run_task, t) for t in tasks}
            try:
                while pending:
                    done, pending = wait(pending, return_when=FIRST_COMPLETED)
                    for future in done:
                        yield future.result()
            finally:
                for future in pending:
                    future.cancel()

    def close(self) -> None:
        pass


class RayExecutor:
    """Runs tasks as Ray remote functions, on a cluster at ``address`` or a local instance.

    Parameters
    ----------
    address : str or None
        A Ray cluster address (``"ray://host:10001"`` or ``"auto"``); None starts a local
        instance with ``num_cpus`` CPUs.
    num_cpus : int or None
        CPUs of a local instance (ignored when connecting to a cluster).

    Notes
    -----
    The workers must be able to import this project (install it on the cluster nodes, or pass
    ``runtime_env={"working_dir": ...}`` when connecting). ``ray`` is the optional extra
    ``distributed`` of pyproject.toml.
    """

    name = "ray"

    def __init__(self, address: str | None = None, num_cpus: int | None = None) -> None:
        extras.require("distributed", "--executor ray")
        import ray

        self._ray = ray
        self._started_here = not ray.is_initialized()
        if self._started_here:
            # Let workers find the project even when it is not installed on them.
            runtime_env = {"env_vars": {"PYTHONPATH": os.pathsep.join(
                [_project_root(), os.environ.get("PYTHONPATH", "")]).strip(os.pathsep)}}
            kwargs = {"address": address, "runtime_env": runtime_env,
                      "include_dashboard": False, "log_to_driver": False}
            if address is None:
                kwargs["num_cpus"] = num_cpus or DEFAULT_WORKERS
            ray.init(**kwargs)
        self._remote = ray.remote(run_task)

    def map(self, tasks: Sequence[Task], *, serial: bool = False) -> Iterator[TaskResult]:
        ray = self._ray
        if serial:
            for task in tasks:
                yield ray.get(self._remote.remote(task))
            return
        pending = [self._remote.remote(task) for task in tasks]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            for ref in done:
                yield ray.get(ref)

    def close(self) -> None:
        if self._started_here and self._ray.is_initialized():
            self._ray.shutdown()


def _project_root() -> str:
    return os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def make_executor(name: str, *, workers: int = DEFAULT_WORKERS,
                  address: str | None = None) -> LocalExecutor | RayExecutor:
    """The executor called ``name`` ("local" or "ray")."""
    if name == "local":
        return LocalExecutor(workers)
    if name == "ray":
        return RayExecutor(address, num_cpus=workers)
    raise ValueError(f"unknown executor {name!r}; use 'local' or 'ray'")
