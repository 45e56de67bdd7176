"""Diagnosis: the robot replaying people's own trajectories, one line per demonstration.

robot-success's control row (``human_trajectory_successes``) says how often the simulated
RV-2A succeeds with a person's own recording; this script says why it fails where it does:
per demonstration the scores (shares, spills, coffee's scoops, jam's coverage), the uniform
slow-down, the peak joint speeds against Table 4.2 and the tracking error::

    .venv/bin/python tests/benchmarks/robot_own_replays.py pour-4-same --count 10
    .venv/bin/python tests/benchmarks/robot_own_replays.py coffee-2 --count 6 --profile lab

The demonstrations are robot-success's people in its new environments (``setting_demos``
with the seed ``derived_seed(0, "new environments", setting)``, 10 of them), so a line here is
the control run robot-success makes of that person. A pouring run
is about 11-20 s of granule physics; ``--workers 2`` runs two at once.
"""

from __future__ import annotations

import argparse
from concurrent.futures import ProcessPoolExecutor

import numpy as np


def replay(setting: str, count: int, index: int, profile: str) -> str:
    """One line on the robot replaying demonstration ``index`` of ``setting``."""
    from experiments.demos import setting_demos, task_of
    from experiments.execution import execute_generated, intended_targets
    from experiments.tasks import derived_seed

    task = task_of(setting)
    seed = derived_seed(0, "new environments", setting)  # robot-success's test people
    demo = setting_demos(setting, count, seed, profile)[index]
    outcome = execute_generated(task, dict(demo.objects), np.asarray(demo.poses), demo.rate,
                                intended_targets(task, demo), np.random.default_rng(index),
                                profile=profile)
    execution = outcome.get("execution", {})
    verdict = "ok  " if outcome["success"] else "FAIL"
    return (f"{setting} #{index:2d} {verdict} slow-down {execution.get('time_scale', 0):.2f} "
            f"| {outcome['reason'] or 'ok'} | "
            f"{'; '.join(execution.get('speed_violations', [])) or 'speeds within limits'}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("setting", help="pour-<2|3|4>-<same|arbitrary>, coffee-1, coffee-2, jam")
    parser.add_argument("--count", type=int, default=10)
    parser.add_argument("--demos", type=int, default=10,
                        help="size of the set drawn (robot-success: 10 environments)")
    parser.add_argument("--profile", default="lab", choices=("lab", "tidy", "stress"))
    parser.add_argument("--workers", type=int, default=2)
    args = parser.parse_args()
    with ProcessPoolExecutor(args.workers) as pool:
        lines = [pool.submit(replay, args.setting, args.demos, i, args.profile)
                 for i in range(args.count)]
        for line in lines:
            print(line.result(), flush=True)


if __name__ == "__main__":
    main()
