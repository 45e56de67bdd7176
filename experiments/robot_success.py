"""Robot success (the dissertation's stage (b), shown there only qualitatively).

For every setting, the deduction runs on ``training`` demonstrations; then, in each of
``environments`` new environments (fresh demonstrations by the virtual person, whose object
poses and tool rest poses the robot is given), the generated trajectory is executed by the
simulated RV-2A and scored from the physics (``sim.task.replay.execute_and_score``) against the
ground-truth intention of that setting. Target: at least 90 % success in every setting.

The generated trajectory is executed with its move motions lifted over the props in their
way (``sim.world.clearance``: the delicate motions are left as generated; the Hermite moves of
eq. 3.3 know nothing of the other objects and ran the held vessel through them). With
``spec_moves`` the trajectory exactly as ``deduction.generate`` returns it is executed too,
and its successes are reported beside.

As a control (``baseline``), the robot also executes the person's own trajectory in the same
environment: when that fails too, the failure lies in the simulated execution or scoring,
not in the deduced intention.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np
from tqdm import tqdm

from experiments import demos
from experiments.analysis import derived_order, expected_derived_order
from experiments.demos import COFFEE_FIXED_JARS, setting_demos, setting_seed, task_of
from experiments.execution import execute_generated, intended_targets
from experiments.outcome import Outcome, Table
from experiments.protocol import generate_for, timed_deduce
from experiments.registry import UNCHECKED, Experiment, register
from experiments.tasks import Task, derived_seed

NAME = "robot-success"
TARGET_RATE = 0.9  # the target: at least 90 % in every setting
_ALL_SETTINGS = tuple(demos.SETTINGS)


@dataclass(frozen=True)
class RobotConfig:
    """``environments`` executions per setting of a deduction on ``training`` demonstrations
    (the jam setting uses ``jam_training``: its dissertation protocol has 10). ``baseline``
    also executes the person's own trajectories, ``spec_moves`` the generated trajectories
    without lifting their moves."""

    seed: int = 0
    training: int = 8
    jam_training: int = 10
    environments: int = 10
    settings: tuple[str, ...] = _ALL_SETTINGS
    baseline: bool = True
    spec_moves: bool = True


def make_tasks(config: RobotConfig) -> list[Task]:
    """One task per setting: one deduction, then every new environment."""
    return [Task(NAME, setting, "experiments.robot_success:execute_setting",
                 {"setting": setting,
                  "training": config.jam_training if setting == "jam" else config.training,
                  "environments": config.environments,
                  "demo_seed": setting_seed(config.seed, setting),
                  "environment_seed": derived_seed(config.seed, "new environments", setting),
                  "baseline": config.baseline, "spec_moves": config.spec_moves},
                 config.seed)
            for setting in config.settings]


def execute_setting(params: dict[str, Any], rng: np.random.Generator) -> dict[str, Any]:
    """Deduce once, then generate and execute in every new environment of one setting."""
    setting, task = params["setting"], task_of(params["setting"])
    background = COFFEE_FIXED_JARS if task == "coffee" else ()
    training = setting_demos(setting, params["training"], params["demo_seed"])
    result, seconds = timed_deduce(training)
    labels = training[result.validating_index].labels
    order = derived_order(result.events, labels)
    delicate = [(segment.start, segment.end) for segment in result.segments]
    runs = []
    humans = setting_demos(setting, params["environments"], params["environment_seed"])
    for human in tqdm(humans, desc=setting, leave=False, disable=len(humans) < 3):
        trajectory = generate_for(result, human)
        objects, targets = dict(human.objects), intended_targets(task, human)
        record = execute_generated(task, objects, trajectory, human.rate, targets, rng,
                                   delicate=delicate)
        record["human_order"] = list(expected_derived_order(human.labels, background))
        if params.get("spec_moves", False):
            literal = execute_generated(task, objects, trajectory, human.rate, targets, rng)
            record["spec_moves_success"] = bool(literal["success"])
            record["spec_moves_reason"] = literal["reason"]
        if params["baseline"]:
            control = execute_generated(task, objects, np.array(human.poses), human.rate,
                                        targets, rng)
            record["human_trajectory_success"] = bool(control["success"])
            record["human_trajectory_reason"] = control["reason"]
        runs.append(record)
    return {"setting": setting, "task": task, "order": list(order),
            "correct": order == expected_derived_order(labels, background),
            "deduce_seconds": seconds, "runs": runs}


def reduce(config: RobotConfig, results: Mapping[str, Any]) -> Outcome:
    """Success rate per setting, with the reasons of the failures."""
    records = []
    for setting in config.settings:
        outcome = results[setting]
        runs = outcome["runs"]
        successes = sum(bool(r["success"]) for r in runs)
        rate = successes / len(runs) if runs else 0.0
        reasons = [r["reason"] for r in runs if not r["success"]]
        controls = [r["human_trajectory_success"] for r in runs if "human_trajectory_success" in r]
        literal = [r["spec_moves_success"] for r in runs if "spec_moves_success" in r]
        records.append({
            "setting": setting, "derived_order": " ".join(outcome["order"]),
            "intention_found": outcome["correct"], "executions": len(runs),
            "successes": successes, "success_rate": rate,
            "meets_target": rate >= TARGET_RATE,
            "spec_moves_successes": sum(literal) if literal else None,
            "human_trajectory_successes": sum(controls) if controls else None,
            "first_failure": reasons[0] if reasons else "",
        })
    below = [r for r in records if not r["meets_target"]]
    notes = [f"Target: at least {TARGET_RATE:.0%} success in every setting. Each execution "
             "is the trajectory generated for a new environment (a fresh demonstration's "
             "objects and tool rest poses), run by the simulated RV-2A and scored from the "
             "physics against that setting's ground-truth intention. The generated "
             "trajectory's move motions are lifted over the props in their way "
             "(sim.world.clearance; delicate motions unchanged). spec_moves_successes: the same "
             "trajectories exactly as deduction.generate returns them (Hermite moves of "
             "eq. 3.3, which know nothing of the other objects: the held vessel or spoon runs "
             "through props standing between two delicate motions). "
             "human_trajectory_successes: the robot executing the person's own trajectory in "
             "the same environments (control): where it fails as well, the failure lies in the "
             "simulated execution or scoring, not in the deduction."]
    for record in below:
        runs = results[record["setting"]]["runs"]
        failures = [r["reason"] for r in runs if not r["success"]]
        control = record["human_trajectory_successes"]
        cause = ("the deduced intention is wrong "
                 f"({record['derived_order']}); " if not record["intention_found"] else "")
        if control is not None and control < len(runs) * TARGET_RATE:
            cause += (f"the robot also fails the person's own trajectory ({control}/"
                      f"{len(runs)} succeed): execution/scoring, not the deduction; ")
        elif control is not None and record["intention_found"]:
            cause += (f"the intention is right and the person's own trajectory succeeds "
                      f"({control}/{len(runs)}) in the same environments, so the generated "
                      "trajectory itself fails physically; ")
        notes.append(f"\n**{record['setting']}** below target ({record['successes']}/"
                     f"{record['executions']}): {cause}failures: " + " | ".join(failures[:5]))
    summary = {r["setting"]: f"{r['successes']}/{r['executions']}" for r in records}
    return Outcome(Table.from_records(records), {}, "\n".join(notes), summary)


register(Experiment(
    name=NAME,
    summary="generated trajectories executed by the simulated RV-2A: success per setting",
    full=RobotConfig(),
    quick=RobotConfig(training=3, jam_training=3, environments=1, settings=("pour-2-same",),
                      baseline=False, spec_moves=False),
    make_tasks=make_tasks,
    reduce=reduce,
    tags=frozenset({"robot", "deduction", "table"}),
    tolerances={"deduce_seconds": UNCHECKED},
))
