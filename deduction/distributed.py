"""Validations as Ray tasks: ``deduce(demos, executor=RayExecutor(...))`` past one machine.

Each validating demonstration becomes one Ray task of one CPU; the preprocessed input is put in
Ray's object store once and every task reads it from there. The result is identical to the
local one: the same kernels run on the same input, and results are ordered by demonstration,
not by completion. ``ray`` is the optional extra ``distributed`` of pyproject.toml.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from concurrent.futures import Future
from typing import Any


class RayExecutor:
    """Submit functions as Ray tasks, on a cluster at ``address`` or on a local instance.

    Parameters
    ----------
    address : str or None
        A Ray cluster address (``"ray://host:10001"`` or ``"auto"``); None starts a local
        instance (when Ray is not initialised already).
    num_cpus : int or None
        CPUs of a local instance (ignored when connecting to a cluster).

    Notes
    -----
    The cluster's workers must be able to import ``deduction`` (install the project on the
    nodes); a local instance started here is given this project on ``PYTHONPATH``. Use it as a
    context manager, or call :meth:`close`, to shut down a Ray instance it started.
    """

    def __init__(self, address: str | None = None, num_cpus: int | None = None) -> None:
        try:
            import ray
        except ImportError as error:
            raise RuntimeError(
                "the Ray executor needs ray: pip install -e '.[distributed]'"
            ) from error
        self._ray = ray
        self._started_here = not ray.is_initialized()
        if self._started_here:
            root = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
            path = os.pathsep.join(p for p in (root, os.environ.get("PYTHONPATH", "")) if p)
            kwargs: dict[str, Any] = {
                "address": address,
                "runtime_env": {"env_vars": {"PYTHONPATH": path}},
                "include_dashboard": False,
                "log_to_driver": False,
            }
            if address is None and num_cpus is not None:
                kwargs["num_cpus"] = num_cpus
            ray.init(**kwargs)
        self._remotes: dict[Callable[..., Any], Any] = {}

    def share(self, value: Any) -> Any:
        """Store ``value`` once in the object store; tasks given the handle receive ``value``."""
        return self._ray.put(value)

    def submit(self, fn: Callable[..., Any], /, *args: Any) -> Future:
        """Run ``fn(*args)`` as a Ray task of one CPU; a ``concurrent.futures.Future``."""
        remote = self._remotes.get(fn)
        if remote is None:
            remote = self._remotes[fn] = self._ray.remote(num_cpus=1)(fn)
        return remote.remote(*args).future()

    def close(self) -> None:
        """Shut Ray down if this executor started it."""
        if self._started_here and self._ray.is_initialized():
            self._ray.shutdown()

    def __enter__(self) -> RayExecutor:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
