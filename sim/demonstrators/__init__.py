"""Virtual human demonstrators: what the dissertation's FASTRAK recorded, in simulation.

Each task module scripts a person doing the task once (minimum-jerk reaches through via
points, each at its own pace, with tremor), records it as the Polhemus FASTRAK would (30 Hz,
Table 4.1 accuracy and latency) and labels every sample with the action it belongs to.

Python API (every function takes its randomness only from ``rng``)::

    pouring(targets=("B", "C"), order="same" | "arbitrary", count=18, rng=rng)
    coffee(task=1 | 2, count=22, rng=rng)
    jam(count=10, rng=rng)
    redundant(mix="1+0" | "1+1" | "2+1" | "2+2", count=8, rng=rng)   # Table 4.5
    sample_environment("pouring" | "coffee" | "jam", rng)            # a fresh table
    actions(demo)               # [("pour", "C"), ("pour", "B")]
    ground_truth_segments(demo) # the labels as deduction Segments (jars C-E -> background)
    sim.demonstrators.feasibility.robot_demand(demo, task)  # reach, limits, slow-down, clearance
    sim.demonstrators.plotting.plot_demonstration(demo, "out.png")  # Figs. 4.6, 4.11, 4.18

Labels: ``pour:<B..E>`` (pouring; in coffee ``pour:B`` is emptying the spoon into cup B),
``scoop:<C|D|E>`` and ``stir:B`` (coffee), ``scoop:jar`` and ``spread:toast`` (jam).

Command line: ``python -m sim.demonstrators --help``.
"""

from __future__ import annotations

import numpy as np

from sim.demonstrators.coffee import (
    TASK_SCOOPS,
    CoffeeEnvironment,
    coffee,
    sample_coffee_environment,
)
from sim.demonstrators.jam import JamEnvironment, jam, sample_jam_environment
from sim.demonstrators.labels import actions, deduction_object, ground_truth_segments, label_runs
from sim.demonstrators.pouring import (
    ORDERS,
    PouringEnvironment,
    choose_order,
    pouring,
    sample_pouring_environment,
)
from sim.demonstrators.redundant import REDUNDANT_MIXES, redundant

Environment = PouringEnvironment | CoffeeEnvironment | JamEnvironment


def sample_environment(task: str, rng: np.random.Generator) -> Environment:
    """A fresh placement of the objects of ``task`` ("pouring", "coffee" or "jam").

    The result has ``objects`` (the demonstration objects' poses, for ``deduction.generate``)
    and ``rest_pose`` (the held tool's pose where it is picked up and put back, shape (7,)).
    """
    samplers = {"pouring": sample_pouring_environment, "coffee": sample_coffee_environment,
                "jam": sample_jam_environment}
    if task not in samplers:
        raise ValueError(f"unknown task {task!r}; the tasks are {', '.join(samplers)}")
    return samplers[task](rng)


__all__ = [
    "ORDERS",
    "REDUNDANT_MIXES",
    "TASK_SCOOPS",
    "CoffeeEnvironment",
    "Environment",
    "JamEnvironment",
    "PouringEnvironment",
    "actions",
    "choose_order",
    "coffee",
    "deduction_object",
    "ground_truth_segments",
    "jam",
    "label_runs",
    "pouring",
    "redundant",
    "sample_coffee_environment",
    "sample_environment",
    "sample_jam_environment",
    "sample_pouring_environment",
]
