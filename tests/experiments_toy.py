"""A toy experiment for the tests of the experiments machinery (no simulator, no deduction).

Each task draws from its own generator; a task can be told to fail while a marker file
exists, to simulate an interrupted run.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from experiments.outcome import Outcome, Table
from experiments.registry import UNCHECKED, Experiment, register
from experiments.tasks import Task

NAME = "toy-draws"


@dataclass(frozen=True)
class ToyConfig:
    """``count`` tasks, each drawing ``draws`` normal numbers."""

    seed: int = 7
    count: int = 5
    draws: int = 4
    fail_marker: str = ""  # a path: task 3 fails while this file exists


def make_tasks(config: ToyConfig) -> list[Task]:
    return [Task(NAME, f"task-{i}", "experiments_toy:draw",
                 {"index": i, "draws": config.draws, "fail_marker": config.fail_marker},
                 config.seed) for i in range(config.count)]


def draw(params: dict[str, Any], rng: np.random.Generator) -> dict[str, Any]:
    if params["index"] == 3 and params["fail_marker"] and Path(params["fail_marker"]).exists():
        raise RuntimeError("interrupted on purpose")
    values = rng.normal(size=params["draws"])
    return {"index": params["index"], "values": values, "sum": float(values.sum())}


def reduce(config: ToyConfig, results: Mapping[str, Any]) -> Outcome:
    import matplotlib.pyplot as plt

    records = [{"task": key, "sum": results[key]["sum"], "seconds": 0.0}
               for key in sorted(results)]
    figure, ax = plt.subplots()
    ax.plot([r["sum"] for r in records])
    return Outcome(Table.from_records(records), {"sums": figure}, "toy notes",
                   {"total": sum(r["sum"] for r in records)})


TOY = Experiment(NAME, "toy draws for the machinery tests", ToyConfig(), ToyConfig(count=3),
                 make_tasks, reduce, frozenset({"toy"}), tolerances={"seconds": UNCHECKED})


def ensure_registered() -> Experiment:
    """Register the toy experiment once per process."""
    from experiments import catalog, registry

    catalog.names()  # register the catalog first, as the CLI does
    if NAME not in registry.registered():
        register(TOY)
    return TOY
