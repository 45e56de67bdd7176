"""The coffee-making experiments of section 4.3: Table 4.7 with Figs. 4.11 to 4.16.

Protocol (4.3): per task 22 demonstrations; 8 drawn at random for training, all the others
as test data; 5 repetitions; DTW position error (m). Jars C, D, E never move, so the deduction
sees them as one background object; cup B is the other object. Figs. 4.15 and 4.16 repeat the
protocol with 2 to 8 training demonstrations (error, and computation time: the tasks run one
at a time so the times are clean).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from experiments import demos
from experiments.demos import COFFEE_FIXED_JARS, setting_seed
from experiments.outcome import Outcome, Table
from experiments.paper import ILLEGIBLE, TABLE_4_7_ERROR_M
from experiments.plots import curves_figure, generated_vs_human_figure, intentions_figure
from experiments.protocol import (
    STRICT_NOTE,
    SplitResult,
    evaluate_split,
    random_split,
    setting_stats,
)
from experiments.registry import UNCHECKED, Experiment, register
from experiments.tasks import Task

NAME = "table-4.7"
_TABLE_SIZE = 8  # training demonstrations of Table 4.7


@dataclass(frozen=True)
class CoffeeConfig:
    """``repetitions`` random splits of ``count`` demonstrations per task at the table's
    training size (8), ``curve_repetitions`` at the other sizes of Figs. 4.15 and 4.16."""

    seed: int = 0
    count: int = 22
    tasks: tuple[int, ...] = (1, 2)
    train_sizes: tuple[int, ...] = (2, 3, 4, 5, 6, 7, 8)
    repetitions: int = 5
    curve_repetitions: int = 2
    max_tests: int | None = None

    def repetitions_at(self, size: int) -> int:
        """Repetitions at one training size."""
        return self.repetitions if size == _TABLE_SIZE else self.curve_repetitions


def split_key(task: int, size: int, repetition: int) -> str:
    """Task key of one split."""
    return f"coffee-{task}/train-{size}/rep-{repetition}"


def make_tasks(config: CoffeeConfig) -> list[Task]:
    """One task per coffee task, training size and repetition."""
    return [Task(NAME, split_key(task, size, rep), "experiments.coffee:coffee_split",
                 {"task": task, "count": config.count, "train_size": size,
                  "demo_seed": setting_seed(config.seed, f"coffee-{task}"),
                  "max_tests": config.max_tests, "keep_demos": rep == 0}, config.seed)
            for task in config.tasks for size in config.train_sizes
            for rep in range(config.repetitions_at(size))]


def coffee_split(params: dict[str, Any], rng: np.random.Generator) -> SplitResult:
    """Deduce on a random training set of one coffee task, test on all the others."""
    setting = demos.coffee(params["task"], params["count"], params["demo_seed"])
    train, rest = random_split(params["count"], params["train_size"], rng)
    return evaluate_split(setting, train, rest, match_order=False,
                          background_objects=COFFEE_FIXED_JARS, max_tests=params["max_tests"],
                          keep_demos=params["keep_demos"])


def reduce(config: CoffeeConfig, results: Mapping[str, Any]) -> Outcome:
    """Table 4.7 (8 training demonstrations) and Figs. 4.11 to 4.16."""
    table_size = _TABLE_SIZE if _TABLE_SIZE in config.train_sizes else config.train_sizes[-1]
    records, figures = [], {}
    error_curves, time_curves = {}, {}
    for task in config.tasks:
        by_size = {size: [results[split_key(task, size, r)]
                          for r in range(config.repetitions_at(size))]
                   for size in config.train_sizes}
        stats = setting_stats(by_size[table_size])
        paper = TABLE_4_7_ERROR_M[task]
        records.append({"task": task, "training": table_size, **stats,
                        "dissertation_error_m": ILLEGIBLE if paper is None else paper})
        curve = [setting_stats(by_size[s]) for s in config.train_sizes]
        error_curves[f"task {task}"] = ([np.nan if c["error_m"] is None else c["error_m"]
                                         for c in curve],
                                        [np.nan if c["error_sd_m"] is None else c["error_sd_m"]
                                         for c in curve])
        time_curves[f"task {task}"] = ([c["deduce_s"] for c in curve], [0.0] * len(curve))
        figures.update(_task_figures(config, task, by_size[table_size][0]))
    figures["fig-4.15"] = curves_figure(config.train_sizes, error_curves,
                                        "training demonstrations", "DTW position error (m)",
                                        "Fig. 4.15: coffee-making error against the number of "
                                        "training demonstrations")
    figures["fig-4.16"] = curves_figure(config.train_sizes, time_curves, "demonstrations",
                                        "computation time (s)", "Fig. 4.16: coffee-making "
                                        "deduction time against the number of demonstrations")
    notes = ("Protocol of section 4.3: random training sets, all other demonstrations as test "
             "data, DTW position error in metres. The jars C, D, E stand at fixed places, so "
             "the deduction names them 'background'; intention_found counts repetitions whose "
             "derived events are background, B, background, B, ... as the task's scoops and "
             "empties (then the stir in B). " + STRICT_NOTE + " The dissertation's Table 4.7 "
             "values are garbled in the source text: " + ILLEGIBLE + ".")
    summary = {f"task {r['task']}": f"error {r['error_m']} m, intention found "
               f"{r['intention_found']}/{r['repetitions']} (strict {r['intention_found_strict']})"
               for r in records}
    return Outcome(Table.from_records(records), figures, notes, summary)


def _task_figures(config: CoffeeConfig, task: int, split: SplitResult) -> dict[str, Any]:
    training = [d.demonstration() for d in split.kept_train]
    intentions, versus = ("fig-4.11", "fig-4.13") if task == 1 else ("fig-4.12", "fig-4.14")
    figures = {intentions: intentions_figure(
        training, split.intentions, split.train.index(split.validating), "height",
        f"Fig. {intentions[4:]}: derived intentions, coffee-making task {task}")}
    if split.example is not None and split.kept_test:
        human = split.kept_test[0].demonstration()
        figures[versus] = generated_vs_human_figure(
            human, split.example, split.segments,
            f"Fig. {versus[4:]}: coffee-making task {task}, new environment: human (black) "
            f"against generated (DTW error {split.errors[0]:.3f} m)",
            objects={**human.objects, **_fixed_jars()})
    return figures


def _fixed_jars() -> dict[str, tuple[float, float, float, float]]:
    """Where the jars C, D, E stand (sim/world/layout.py), for the XY panels."""
    from sim.world import layout

    return dict(layout.COFFEE_JAR_PLACES)


register(Experiment(
    name=NAME,
    summary="DTW error of generated coffee-making trajectories, two tasks (Figs. 4.11-4.16)",
    full=CoffeeConfig(),
    quick=CoffeeConfig(count=3, tasks=(1,), train_sizes=(2,), repetitions=1, curve_repetitions=1,
                       max_tests=1),
    make_tasks=make_tasks,
    reduce=reduce,
    tags=frozenset({"coffee", "deduction", "table", "timing"}),
    serial=True,
    tolerances={"deduce_s": UNCHECKED},
))
