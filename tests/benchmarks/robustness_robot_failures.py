"""Why the generated trajectories of robustness's field points fail on the robot.

``python -m experiments run robustness`` keeps only success or failure of each robot run;
this reruns the chosen points' repetitions (the same tasks, seeds and people) and prints, per
repetition, whether the intention was found and, per robot run, the scorer's reason and the
lift of each move (``sim.world.clearance``)::

    .venv/bin/python tests/benchmarks/robustness_robot_failures.py            # zero field
    .venv/bin/python tests/benchmarks/robustness_robot_failures.py gradient-0.1/ field_rms-0.01/

A point is named by its task keys' prefix (``experiments.robustness.point_key``).
"""

from __future__ import annotations

import argparse
from typing import Any

import experiments.execution as execution
from experiments.robustness import RobustnessConfig, make_tasks


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("points", nargs="*", default=["gradient-0/", "field_rms-0/"],
                        help="task key prefixes (default: the two zero-field points)")
    args = parser.parse_args()
    tasks = [t for t in make_tasks(RobustnessConfig()) if t.key.startswith(tuple(args.points))]
    if not tasks:
        parser.error(f"no robustness task starts with {args.points}")
    runs: list[dict[str, Any]] = []
    executed = execution.execute_generated

    def recorded(*positional: Any, **named: Any) -> dict[str, Any]:
        outcome = executed(*positional, **named)
        runs.append(outcome)
        return outcome

    execution.execute_generated = recorded  # robustness imports it at call time
    failures = total = 0
    for task in tasks:
        runs.clear()
        value = task.resolve()(dict(task.params), task.rng())
        print(f"{task.key}: intention found {value['found']} ({' '.join(value['order'])})")
        for outcome in runs:
            total += 1
            failures += not outcome["success"]
            lifts = outcome.get("execution", {}).get("move_lifts_m")
            print(f"    {'OK  ' if outcome['success'] else 'FAIL'} "
                  f"{outcome.get('reason', '') or '-'}; move lifts {lifts} m")
    print(f"{total - failures}/{total} robot runs succeed")


if __name__ == "__main__":
    main()
