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
not in the deduced intention; the amounts each target received are reported relative to the
person's (the strict scoring of ``sim.task.scoring`` is absolute).

Beyond the dissertation (issue 12), each environment also runs a random allowed order of
``V*``'s events other than ``V*``'s (where the learned precedence allows one) and the planned
shortest order (``deduction.plan_order``), with ``motions`` (``"by-position"``: the k-th
action does ``V*``'s k-th action's motions, as the people tilt further at each pour). Every
order is verified from the physics (``experiments.orders``), and every success rate has its
Wilson 95 % interval.
"""

from __future__ import annotations

import functools
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from deduction.console import with_progress
from experiments import demos
from experiments.analysis import derived_order, expected_derived_order
from experiments.demos import COFFEE_FIXED_JARS, setting_demos, setting_seed, task_of
from experiments.execution import execute_generated, intended_targets
from experiments.orders import (
    amounts,
    arrival_order,
    expected_targets,
    random_other_order,
    rate_cell,
    relative_amounts,
)
from experiments.outcome import Outcome, Table
from experiments.protocol import timed_deduce
from experiments.registry import UNCHECKED, Experiment, register
from experiments.tasks import Task, derived_seed
from sim.envs.evaluate import wilson_interval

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
    environments: int = 20
    settings: tuple[str, ...] = _ALL_SETTINGS
    baseline: bool = True
    spec_moves: bool = False  # eq. 3.3's joins unlifted (the faithful form; 0/90 in 2a7705f)
    orders: bool = True
    motions: str = "by-position"
    own_motions: bool = True  # the random order also with each event's own motions (control)
    joins: str = "own"  # deduction.generate's joins (docs/method.md, deviation 11)
    other_joins: str | None = "cubic"  # V*'s order also with these joins, reported beside
    profile: str | None = None  # the people (sim.demonstrators.profiles); None: the default


def make_tasks(config: RobotConfig, name: str = NAME) -> list[Task]:
    """One task per setting: one deduction, then every new environment."""
    return [Task(name, setting, "experiments.robot_success:execute_setting",
                 {"setting": setting,
                  "training": config.jam_training if setting == "jam" else config.training,
                  "environments": config.environments,
                  "demo_seed": setting_seed(config.seed, setting),
                  "environment_seed": derived_seed(config.seed, "new environments", setting),
                  "baseline": config.baseline, "spec_moves": config.spec_moves,
                  "orders": config.orders, "motions": config.motions,
                  "own_motions": config.own_motions, "joins": config.joins,
                  "other_joins": config.other_joins, "profile": config.profile},
                 config.seed)
            for setting in config.settings]


def _run_order(task: str, result: Any, human: Any, targets: list[str] | None,
               order: tuple[int, ...] | None, motions: str, rng: np.random.Generator,
               delicate_lifted: bool = True, joins: str = "own", profile: str | None = None
               ) -> dict[str, Any]:
    """Generate in ``order`` (None: V*'s) with ``joins``, execute, and verify the order from
    the physics."""
    from deduction import ordered_trajectory

    done = ordered_trajectory(result, dict(human.objects), human.poses[0], human.poses[-1],
                              order, True, motions, joins)
    record = execute_generated(task, dict(human.objects), done.poses, human.rate, targets,
                               rng, delicate=done.delicate if delicate_lifted else None,
                               on_background=done.on_background, profile=profile)
    if task == "pouring":
        expected = expected_targets(done.segments, targets or ())
    elif task == "coffee":
        expected = list(targets or ())
    else:
        expected = ["jar", "toast"]
    observed = arrival_order(task, record, targets)
    record.update(order=list(done.order), expected_order=expected, observed_order=observed,
                  order_verified=observed == expected, path_length_m=done.path_length,
                  duration_s=float(record.get("execution", {}).get(
                      "duration_s", (len(done.poses) - 1) / human.rate)),
                  largest_step_m=largest_step(done.poses))
    return record


def largest_step(poses: np.ndarray) -> float:
    """The tool's largest position step between two samples, metres."""
    return float(np.linalg.norm(np.diff(np.asarray(poses)[:, :3], axis=0), axis=1).max())


def execute_setting(params: dict[str, Any], rng: np.random.Generator) -> dict[str, Any]:
    """Deduce once, then generate and execute in every new environment of one setting: V*'s
    order, a random allowed other order and the planned order, and the person's trajectory."""
    from deduction import plan_order

    setting, task = params["setting"], task_of(params["setting"])
    background = COFFEE_FIXED_JARS if task == "coffee" else ()
    profile = params.get("profile")
    people = {} if profile is None else {"profile": profile}
    run_order = functools.partial(_run_order, profile=profile)
    training = setting_demos(setting, params["training"], params["demo_seed"], **people)
    result, seconds = timed_deduce(training)
    labels = training[result.validating_index].labels
    order = derived_order(result.events, labels)
    precedence = result.precedence
    motions = params.get("motions", "own")
    joins = params.get("joins", "own")
    runs = []
    humans = setting_demos(setting, params["environments"], params["environment_seed"], **people)
    for environment, human in enumerate(with_progress(humans, desc=setting,
                                                        enabled=len(humans) >= 3)):
        targets = intended_targets(task, human)
        record = run_order(task, result, human, targets, None, motions, rng, joins=joins)
        record["human_order"] = list(expected_derived_order(human.labels, background))
        if params.get("orders", False):
            other = random_other_order(result, rng)
            record["random"] = (None if other is None else
                                run_order(task, result, human, targets, other, motions, rng,
                                           joins=joins))
            if other is not None and params.get("own_motions") and motions != "own":
                record["random_own"] = run_order(task, result, human, targets, other, "own",
                                                  rng, joins=joins)
            plan = plan_order(result, dict(human.objects), human.poses[0], human.poses[-1],
                              motions)
            record["planned_differs"] = plan.order != tuple(range(len(result.events)))
            record["planned"] = (run_order(task, result, human, targets, plan.order, motions,
                                            rng, joins=joins) if record["planned_differs"] else
                                 {k: v for k, v in record.items() if k != "random"})
        if params.get("other_joins"):
            other_joins = run_order(task, result, human, targets, None, motions, rng,
                                     joins=params["other_joins"])
            record["other_joins_success"] = bool(other_joins["success"])
            record["other_joins_reason"] = other_joins["reason"]
        if params.get("spec_moves", False):
            literal = run_order(task, result, human, targets, None, motions, rng,
                                 delicate_lifted=False, joins="faithful")
            record["spec_moves_success"] = bool(literal["success"])
            record["spec_moves_reason"] = literal["reason"]
        if params["baseline"]:
            # the person's run draws its granules' start jitter from a stream of its own, so
            # a change to the generated runs (which share ``rng``) never moves the control
            own = np.random.default_rng(derived_seed(params["environment_seed"],
                                                     "the person's own on the robot", environment))
            control = execute_generated(task, dict(human.objects), np.array(human.poses),
                                        human.rate, targets, own, profile=profile)
            control["observed_order"] = arrival_order(task, control, targets)
            control["duration_s"] = float(control.get("execution", {}).get(
                "duration_s", (len(human.poses) - 1) / human.rate))
            control["largest_step_m"] = largest_step(human.poses)
            record["human_trajectory_success"] = bool(control["success"])
            record["human_trajectory_reason"] = control["reason"]
            record["person"] = control
        runs.append(record)
    return {"setting": setting, "task": task, "order": list(order),
            "correct": order == expected_derived_order(labels, background),
            "deduce_seconds": seconds, "precedence": str(precedence),
            "relations": [list(pair) for pair in precedence.relations],
            "together": [list(pair) for pair in precedence.together],
            "allowed_orders": sum(1 for _ in precedence.allowed_orders()), "runs": runs}


def _mean(values: list[float]) -> float | None:
    return float(np.mean(values)) if values else None


def _variant(runs: list[dict[str, Any]], key: str | None) -> list[dict[str, Any]]:
    """The records of one order of every run: V*'s (None), "random", "planned", "person"."""
    if key is None:
        return runs
    return [r[key] for r in runs if r.get(key) is not None]


def _amount_rows(setting: str, task: str, runs: list[dict[str, Any]]) -> list[str]:
    """Markdown rows: mean amounts per vessel (or kind, or coverage) of each order."""
    rows = []
    for label, key in (("person", "person"), ("V*", None), ("random", "random"),
                       ("random, own motions", "random_own"), ("planned", "planned")):
        records = _variant(runs, key)
        if not records:
            continue
        per = [amounts(task, r) for r in records if "reason" in r]
        names = sorted({n for a in per for n in a})
        cells = ", ".join(f"{n} {np.mean([a.get(n, 0.0) for a in per]):.3g}" for n in names)
        pairs = [(run if key is None else run.get(key), run.get("person")) for run in runs]
        relative = [relative_amounts(task, r, person, r.get("expected_order") or intended(r))
                    for r, person in pairs if r is not None and person is not None]
        relative = [x for x in relative if x is not None]
        ratio = f"; least target share of the person's {np.mean(relative):.2f}" if (
            relative and key != "person") else ""
        rows.append(f"| {setting} | {label} | {len(per)} | {cells}{ratio} |")
    return rows


def intended(record: dict[str, Any]) -> list[str]:
    """The targets a record was scored against (pouring ``targets``, coffee ``plan``)."""
    return list(record.get("targets") or record.get("plan") or [])


def reduce(config: RobotConfig, results: Mapping[str, Any]) -> Outcome:
    """Success rates per setting and order with Wilson intervals, order verification, path
    lengths and times, amounts beside the person's, and the reasons of the failures."""
    records, amount_rows = [], []
    for setting in config.settings:
        outcome = results[setting]
        runs = outcome["runs"]
        successes = sum(bool(r["success"]) for r in runs)
        rate = successes / len(runs) if runs else 0.0
        low, high = wilson_interval(successes, len(runs))
        reasons = [r["reason"] for r in runs if not r["success"]]
        controls = [r["human_trajectory_success"] for r in runs if "human_trajectory_success" in r]
        literal = [r["spec_moves_success"] for r in runs if "spec_moves_success" in r]
        record: dict[str, Any] = {
            "setting": setting, "derived_order": " ".join(outcome["order"]),
            "intention_found": outcome["correct"], "executions": len(runs),
            "successes": successes, "success_rate": rate, "success_ci_low": low,
            "success_ci_high": high, "meets_target": rate >= TARGET_RATE,
            "order_verified": _count(runs, "order_verified"),
        }
        if config.orders:
            allowed = outcome.get("allowed_orders", 1)
            random_runs, planned = _variant(runs, "random"), _variant(runs, "planned")
            differs = [r for r in runs if r.get("planned_differs")]
            record.update({
                "precedence": " ".join(f"{a}<{b}" for a, b in outcome.get("relations", []))
                or "none",
                "allowed_orders": allowed,
                "random_order": (rate_cell(sum(bool(r["success"]) for r in random_runs),
                                           len(random_runs))
                                 if random_runs else "n/a: only V*'s order allowed"),
                "random_order_verified": (_count(random_runs, "order_verified")
                                          if random_runs else None),
                "random_order_own_motions": (
                    rate_cell(sum(bool(r["success"]) for r in own), len(own))
                    if (own := _variant(runs, "random_own")) else "n/a"),
                "random_own_largest_share": _mean([_largest_share(r) for r in own
                                                   if _largest_share(r) is not None]),
                "planned_order": rate_cell(sum(bool(r["success"]) for r in planned),
                                           len(planned)),
                "planned_differs": len(differs),
                "planned_order_verified": _count(planned, "order_verified"),
                "path_m_vstar": _mean([r["path_length_m"] for r in runs if "path_length_m" in r]),
                "path_m_planned": _mean([r["path_length_m"] for r in planned
                                         if "path_length_m" in r]),
                "time_s_vstar": _mean([r["duration_s"] for r in runs if "duration_s" in r]),
                "time_s_planned": _mean([r["duration_s"] for r in planned if "duration_s" in r]),
            })
            amount_rows += _amount_rows(setting, outcome.get("task", "pouring"), runs)
        others = [r["other_joins_success"] for r in runs if "other_joins_success" in r]
        persons = [r["person"] for r in runs if "person" in r]
        record.update({
            "other_joins_successes": sum(others) if others else None,
            "largest_step_m": max((r.get("largest_step_m", float("nan")) for r in runs),
                                  default=None),
            "person_largest_step_m": max((p.get("largest_step_m", float("nan"))
                                          for p in persons), default=None),
            "duration_ratio_max": max((r["duration_s"] / r["person"]["duration_s"]
                                       for r in runs if "person" in r and "duration_s" in r
                                       and r["person"].get("duration_s")), default=None),
            "time_scale_max": max((r["execution"]["time_scale"] for r in runs
                                   if "time_scale" in r.get("execution", {})), default=None),
            "spec_moves_successes": sum(literal) if literal else None,
            "human_trajectory_successes": sum(controls) if controls else None,
            "human_trajectory": rate_cell(sum(controls), len(controls)) if controls else "n/a",
            "first_failure": reasons[0] if reasons else "",
        })
        records.append(record)
    below = [r for r in records if not r["meets_target"]]
    notes = [f"Target: at least {TARGET_RATE:.0%} success in every setting, scored strictly "
             "(sim.task.scoring: pouring >= 80 % of the granules in the targets, each target "
             ">= 5 %, the others <= 2 %, <= 5 % spilled; coffee every scoop arrives in B in "
             "order, >= 3 of its 5 grains, and a stir inside B; jam a dip, then >= 20 % of the "
             "toast covered). Each execution is the trajectory generated for a new environment "
             "(a fresh demonstration's objects and tool rest poses), run by the simulated "
             "RV-2A and scored from the physics against that setting's ground-truth "
             "intention. The generated trajectory's move motions are lifted over the props in "
             "their way (sim.world.clearance; delicate motions unchanged). "
             f"Generated with joins={config.joins!r} (docs/method.md, deviation 11); "
             f"other_joins_successes: V*'s order with joins={config.other_joins!r}. "
             "largest_step_m: the generated trajectory's largest one-sample tool step (the "
             "largest over the environments), person_largest_step_m the person's; "
             "duration_ratio_max: the largest execution time of the generated trajectory over "
             "the person's own (both timed by TOPP-RA, sim.robot.retiming); time_scale_max: the "
             "largest execution time of the generated trajectory over its own length at the "
             "recording's rate (what the timing adds, apart from what V* did). "
             "spec_moves_successes: eq. 3.3's joins, unlifted. human_trajectory_successes: the "
             "robot executing the person's own "
             "trajectory in the same environments (control). Rates in parentheses: Wilson 95 % "
             "intervals (success_ci_low/high for V*'s order)."]
    if config.orders:
        notes.append(
            "\nOrders (issue 12): precedence = the learned constraints (event indices of V*; "
            "transitive reduction), allowed_orders = how many orders of V*'s events it "
            "allows. random_order: a random allowed order other than V*'s per environment "
            "(n/a where only V*'s is allowed); planned_order: the allowed order with the "
            f"shortest tool path (deduction.plan_order; equal to V*'s in all but "
            "planned_differs environments, where it ran as its own trajectory). Reordered "
            f"trajectories use motions={config.motions!r}; random_order_own_motions runs the "
            "same random orders with each event's own motions (motions='own'): the people "
            "tilt further at each pour and empty A at the last, so there the deepest tilt can "
            "come first and empty A into one vessel (random_own_largest_share: the mean "
            "largest share one vessel got). *_verified: runs whose order the "
            "physics confirms (the first granule's arrival in each target, coffee's "
            "spoonfuls' arrivals in B, jam's dip before the spread). path_m / time_s: mean "
            "tool path length and execution time (timed by TOPP-RA under the joint limits) "
            "of V*'s and of the planned order.")
        notes.append("\n| setting | trajectory | runs | mean amounts |\n|---|---|---|---|")
        notes.append("\n".join(amount_rows))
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


def _largest_share(record: dict[str, Any]) -> float | None:
    """The largest share of A's granules one vessel received (pouring), else None."""
    received, total = record.get("received"), record.get("granules")
    return max(received.values()) / total if received and total else None


def _count(records: list[dict[str, Any]], key: str) -> int:
    return sum(bool(r.get(key)) for r in records)


register(Experiment(
    name=NAME,
    summary="generated trajectories executed by the simulated RV-2A: success per setting",
    full=RobotConfig(),
    quick=RobotConfig(training=3, jam_training=3, environments=1,
                      settings=("pour-2-arbitrary",), baseline=True, spec_moves=False),
    make_tasks=make_tasks,
    reduce=reduce,
    tags=frozenset({"robot", "deduction", "table"}),
    tolerances={"deduce_seconds": UNCHECKED},
))

# The same on the tidy people (their tracker is Table 4.1's without a field, their motions vary
# far less): issue 27 asks for the generated trajectory against the person's own on both.
TIDY_NAME = f"{NAME}-tidy"


def make_tidy_tasks(config: RobotConfig) -> list[Task]:
    """The tasks of :data:`TIDY_NAME` (robot-success's settings, seeds and sizes)."""
    return make_tasks(config, TIDY_NAME)


register(Experiment(
    name=TIDY_NAME,
    summary="the same on the tidy people (robot-success's settings and environments)",
    full=RobotConfig(profile="tidy"),
    quick=RobotConfig(training=3, jam_training=3, environments=1,
                      settings=("pour-2-arbitrary",), baseline=True, spec_moves=False,
                      profile="tidy"),
    make_tasks=make_tidy_tasks,
    reduce=reduce,
    tags=frozenset({"robot", "deduction", "table"}),
    tolerances={"deduce_seconds": UNCHECKED},
))
