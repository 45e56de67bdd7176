"""The fruit-jam experiment of section 4.4: Fig. 4.18 (with Fig. 4.19).

Ten demonstrations (knife, jar and toast placed afresh each time) go into the deduction; the
derived intentions of all ten are plotted (height of the knife, Fig. 4.18). Then, as in 4.4,
the robot's trajectory is generated for new placements of jar and toast where a person also
does the task once (Fig. 4.19); we repeat that in ``new_environments`` placements and report
the DTW position error.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from experiments import demos
from experiments.demos import setting_seed
from experiments.outcome import Outcome, Table
from experiments.plots import generated_vs_human_figure, intentions_figure
from experiments.protocol import STRICT_NOTE, SplitResult, evaluate_split
from experiments.registry import UNCHECKED, Experiment, register
from experiments.tasks import Task, derived_seed

NAME = "fig-4.18"


@dataclass(frozen=True)
class JamConfig:
    """``training`` demonstrations deduced once; ``new_environments`` fresh ones compared."""

    seed: int = 0
    training: int = 10
    new_environments: int = 5


def make_tasks(config: JamConfig) -> list[Task]:
    """A single task: one deduction and its generations."""
    return [Task(NAME, "jam", "experiments.jam:jam_deduction",
                 {"training": config.training, "new_environments": config.new_environments,
                  "demo_seed": setting_seed(config.seed, "jam"),
                  "new_seed": derived_seed(config.seed, "jam new environments")}, config.seed)]


def _setting(params: Mapping[str, Any]) -> list:
    return (list(demos.jam(params["training"], params["demo_seed"]))
            + list(demos.jam(params["new_environments"], params["new_seed"])))


def jam_deduction(params: dict[str, Any], rng: np.random.Generator) -> SplitResult:
    """Deduce on the training demonstrations, compare in the new environments."""
    setting = _setting(params)
    training = tuple(range(params["training"]))
    tests = tuple(range(params["training"], len(setting)))
    return evaluate_split(setting, training, tests, match_order=False, keep_demos=True)


def reduce(config: JamConfig, results: Mapping[str, Any]) -> Outcome:
    """A one-row table (derived order, error) and Figs. 4.18 and 4.19."""
    split: SplitResult = results["jam"]
    record = {
        "training": config.training, "validating": split.validating + 1,
        "derived_order": " ".join(split.order), "intention_found": split.correct,
        "intention_found_strict": split.strict,
        "new_environments": len(split.errors),
        "error_m": split.mean_error if split.errors else None,
        "error_sd_m": float(np.std(split.errors)) if split.errors else None,
        "deduce_s": split.deduce_seconds,
        "dissertation_optimal_demonstration": 1,
    }
    figures = {"fig-4.18": intentions_figure(
        [d.demonstration() for d in split.kept_train], split.intentions, split.validating,
        "height",
        f"Fig. 4.18: derived intentions for the {config.training} fruit-jam demonstrations")}
    if split.example is not None and split.kept_test:
        figures["fig-4.19"] = generated_vs_human_figure(
            split.kept_test[0].demonstration(), split.example, split.segments,
            f"Fig. 4.19: fruit jam in a new environment: human (black) against generated "
            f"(DTW error {split.errors[0]:.3f} m)")
    notes = ("The dissertation shows this task as figures only: the jar (green) and toast "
             "(blue) delicate motions of every demonstration, demonstration 1 optimal, and "
             "the robot's trajectory against a person's in new placements. intention_found: "
             "the derived events covering actions of V* are the jar then the toast. "
             + STRICT_NOTE + " error_m: "
             "mean DTW position error (m) over the new environments.")
    summary = {"derived": record["derived_order"], "strict": record["intention_found_strict"],
               "error_m": record["error_m"]}
    return Outcome(Table.from_records([record]), figures, notes, summary)


register(Experiment(
    name=NAME,
    summary="fruit-jam task: derived intentions of ten demonstrations (Figs. 4.18, 4.19)",
    full=JamConfig(),
    quick=JamConfig(training=3, new_environments=1),
    make_tasks=make_tasks,
    reduce=reduce,
    tags=frozenset({"jam", "deduction", "figure"}),
    tolerances={"deduce_s": UNCHECKED},
))
