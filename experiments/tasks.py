"""Units of work: pure, picklable, each with its own seed.

A task names a module-level function by its import path (so it pickles to any process or Ray
worker), carries JSON-able parameters, and derives its random generator from the experiment's
seed and its own key through ``numpy.random.SeedSequence``: adding or removing a task never
changes the random numbers of another, and the same task gives the same result wherever it
runs.
"""

from __future__ import annotations

import hashlib
import importlib
import json
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

TaskFunction = Callable[[dict[str, Any], np.random.Generator], Any]


def key_words(*parts: object) -> tuple[int, ...]:
    """Four 32-bit words from the SHA-256 of ``parts`` joined by "/": a stable spawn key."""
    digest = hashlib.sha256("/".join(str(p) for p in parts).encode()).digest()
    return tuple(int.from_bytes(digest[i : i + 4], "little") for i in range(0, 16, 4))


def derived_seed(seed: int, *parts: object) -> int:
    """A 63-bit seed for a named sub-stream of ``seed`` (e.g. one setting's demonstrations)."""
    sequence = np.random.SeedSequence(entropy=seed, spawn_key=key_words(*parts))
    return int(sequence.generate_state(2, np.uint32).astype(np.uint64) @ [1, 2**32]) >> 1


@dataclass(frozen=True, eq=False)
class Task:
    """One independent unit of work of an experiment.

    Parameters
    ----------
    experiment : str
        Name of the experiment it belongs to.
    key : str
        Unique within the experiment, readable (``"pour-2-same/rep-3"``); the results are
        keyed by it.
    function : str
        ``"module:function"``; called as ``function(params, rng)``.
    params : dict
        JSON-able parameters (numbers, strings, lists, dicts).
    seed : int
        The experiment's seed; the task's generator is derived from it and ``key``.
    """

    experiment: str
    key: str
    function: str
    params: dict[str, Any] = field(default_factory=dict)
    seed: int = 0

    def __post_init__(self) -> None:
        if ":" not in self.function:
            raise ValueError(f"task {self.key!r}: function must be 'module:name', got "
                             f"{self.function!r}")
        try:
            json.dumps(self.params, sort_keys=True, allow_nan=False)
        except (TypeError, ValueError) as error:
            raise ValueError(f"task {self.key!r}: params must be JSON-able ({error})") from None

    @property
    def digest(self) -> str:
        """SHA-256 of everything that determines the result: the resume cache key."""
        text = json.dumps(
            [self.experiment, self.key, self.function, self.params, self.seed], sort_keys=True
        )
        return hashlib.sha256(text.encode()).hexdigest()[:32]

    def rng(self) -> np.random.Generator:
        """The task's own generator: SeedSequence(seed, spawn_key=words of the key)."""
        return np.random.default_rng(
            np.random.SeedSequence(entropy=self.seed, spawn_key=key_words(self.experiment,
                                                                          self.key))
        )

    def resolve(self) -> TaskFunction:
        """Import the task function."""
        module_name, _, attribute = self.function.partition(":")
        module = importlib.import_module(module_name)
        try:
            return getattr(module, attribute)
        except AttributeError:
            raise ValueError(f"task {self.key!r}: {module_name} has no {attribute!r}") from None


@dataclass(frozen=True)
class TaskResult:
    """What a task returned, and the wall time it took in seconds."""

    key: str
    digest: str
    value: Any
    seconds: float


def run_task(task: Task) -> TaskResult:
    """Run one task in this process (what every executor calls, locally or on Ray)."""
    function = task.resolve()
    began = time.perf_counter()
    value = function(dict(task.params), task.rng())
    return TaskResult(task.key, task.digest, value, time.perf_counter() - began)
