"""One baselines split's deduction on the robot, traced: why a run of ``baselines`` fails.

Rebuilds the split of one task of the ``baselines`` (or ``baselines-tidy``) experiment exactly
as the experiment draws it (``experiments.baselines_splits.split_of``), fits the deduction on
its training people, generates for its first test person and executes the generation with its
moves lifted, as the experiment's "moves lifted" column does. Prints ``V*``, its events and
pieces, the widened pieces of the generation, the outcome and the execution's figures
(retiming, tracking, joint speeds, lifts), and for pouring every ``--every`` seconds vessel
A's tilt, position and speed with the granules in A, in the vessels and spilled (for coffee
the spoon's tilt and bowl, and where each spoonful's grains are).

    PYTHONPATH=$PWD .venv/bin/python tests/benchmarks/baselines_trace.py pour-2-same/rep-0 \
        --experiment baselines-tidy
"""

from __future__ import annotations

import argparse

import numpy as np
from robot_carry_trace import (  # this folder is on the path when run as a script
    print_coffee_trace,
    print_trace,
    trace_executions,
)

from baselines.interface import DeductionMethod
from experiments.baselines import BaselinesConfig, make_tasks, make_tidy_tasks
from experiments.baselines_splits import split_of
from experiments.execution import execute_generated, intended_targets


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("task", help="a task key of the experiment, e.g. pour-2-same/rep-0")
    parser.add_argument("--experiment", choices=("baselines", "baselines-tidy"),
                        default="baselines-tidy")
    parser.add_argument("--every", type=float, default=0.1, help="trace step, s")
    parser.add_argument("--seed", type=int, default=0, help="the granules' start jitter")
    args = parser.parse_args()
    tidy = args.experiment == "baselines-tidy"
    tasks = (make_tidy_tasks(BaselinesConfig(profile="tidy")) if tidy
             else make_tasks(BaselinesConfig()))
    keys = [task.key for task in tasks]
    if args.task not in keys:
        parser.error(f"no task {args.task!r} in {args.experiment}; tasks: {', '.join(keys)}")
    task = tasks[keys.index(args.task)]
    split = split_of(task.params, int(task.params["seed"]))
    method = DeductionMethod()
    model = method.fit(split["train"])
    human = split["test"][0]
    generation = method.generate(model, dict(human.objects), np.array(human.poses[0]),
                                 np.array(human.poses[-1]))
    print(f"V* = training demonstration {model.validating_index}; events",
          [(e.obj, e.start, e.end) for e in model.events])
    print("pieces", [(s.obj, s.start, s.end) for s in model.segments])
    print("generated: delicate (widened)", generation.delicate, "on the background",
          generation.on_background, f"{len(generation.poses)} samples")
    tracers = trace_executions(args.every)
    record = execute_generated(split["task"], dict(human.objects), generation.poses,
                               generation.rate, intended_targets(split["task"], human),
                               np.random.default_rng(args.seed),
                               delicate=list(generation.delicate),
                               on_background=list(generation.on_background),
                               profile=task.params.get("profile"))
    print("outcome:", "OK" if record["success"] else "FAIL", record["reason"])
    for name, value in record.get("execution", {}).items():
        print(f"  {name}: {value}")
    print("objects", {k: [round(float(x), 3) for x in v[:2]] for k, v in human.objects.items()})
    if split["task"] == "pouring":
        print_trace(tracers[-1].rows)
    elif split["task"] == "coffee":
        print_coffee_trace(tracers[-1].rows)


if __name__ == "__main__":
    main()
