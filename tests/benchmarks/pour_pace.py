"""The generated trajectory and the person's own on the robot at another pour pace.

``sim.robot.retiming.POUR_PACE`` (4) makes every pour run at most 1/4 of the person's pace,
because the simulated granules need that long to flow out and land; it is most of why a
pouring execution takes 2.5-3.1x the recording (``time_scale`` in robot-success). This runs
robot-success's lab deduction of each setting (seed 0, 8 training demonstrations) in its first
new environments with ``retime``'s ``slow_pace`` set to ``PACE`` and prints, per environment,
one JSON line: success and reason of the generated trajectory and of the person's own, and
each execution's time over the person's recording::

    PYTHONPATH=$PWD .venv/bin/python tests/benchmarks/pour_pace.py 2 \\
        --settings pour-2-same pour-4-arbitrary --environments 5
"""

from __future__ import annotations

import argparse
import functools
import json

import numpy as np

import sim.task.replay as replay
from deduction import ordered_trajectory
from experiments.demos import setting_demos, setting_seed, task_of
from experiments.execution import execute_generated, intended_targets
from experiments.robot_success import timed_deduce
from experiments.tasks import derived_seed
from sim.robot.retiming import retime


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("pace", type=float, help="slow_pace of the pours (>= 1; default 4)")
    parser.add_argument("--settings", nargs="+", default=["pour-2-same", "pour-4-arbitrary"])
    parser.add_argument("--environments", type=int, default=5)
    parser.add_argument("--profile", default="lab")
    args = parser.parse_args()
    replay.retime = functools.partial(retime, slow_pace=args.pace)  # commanded_joints' call
    for setting in args.settings:
        task = task_of(setting)
        train = setting_demos(setting, 8, setting_seed(0, setting), profile=args.profile)
        result, _ = timed_deduce(train)
        humans = setting_demos(setting, args.environments,
                               derived_seed(0, "new environments", setting), args.profile)
        for index, human in enumerate(humans):
            targets = intended_targets(task, human)
            done = ordered_trajectory(result, dict(human.objects), human.poses[0],
                                      human.poses[-1])
            generated = execute_generated(
                task, dict(human.objects), done.poses, human.rate, targets,
                np.random.default_rng([index, 1]),
                delicate=done.delicate, on_background=done.on_background,
                profile=args.profile)
            own = execute_generated(task, dict(human.objects), np.asarray(human.poses),
                                    human.rate, targets, np.random.default_rng([index, 2]),
                                    profile=args.profile)
            recording = (len(human.poses) - 1) / human.rate

            def over(outcome: dict, recording: float = recording) -> float | None:
                seconds = outcome.get("execution", {}).get("duration_s")
                return None if seconds is None else round(seconds / recording, 3)

            print(json.dumps({"pace": args.pace, "setting": setting, "environment": index,
                              "generated": generated["success"],
                              "generated_reason": generated["reason"],
                              "generated_over_recording": over(generated),
                              "own": own["success"], "own_reason": own["reason"],
                              "own_over_recording": over(own)}), flush=True)


if __name__ == "__main__":
    main()
