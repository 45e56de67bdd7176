"""Do the environments' ``max_episode_steps`` fit a lab person's task at the robot's slow-down?

For each task, many lab people demonstrate (4-cup pouring in both orders, coffee tasks 1 and
2, jam); the longest recordings are mapped through the tracker's field map and turned into
RV-2A commands as robot-success does (``sim.task.replay.commanded_joints``: uniformly slower,
at most MAX_SLOWDOWN times, then locally slower near the wrist singularity), and the
commanded time plus the settling holds is printed beside ``max_episode_steps``. The bound of
the longest recording (its time x MAX_SLOWDOWN + settling) is printed too: a recording fits
for certain when that bound does and its local slow-down is small.

    .venv/bin/python tests/benchmarks/episode_fit.py [--longest 10]
"""

from __future__ import annotations

import argparse

import numpy as np

from experiments import demos
from sim.demonstrators.profiles import profile_of
from sim.demonstrators.tracker import world_from_tracker
from sim.envs import COFFEE_ID, ENVIRONMENTS, FRUIT_JAM_ID, POURING_ID
from sim.robot import grasps
from sim.robot.resampling import COMMAND_RATE
from sim.robot.rv2a import HOME
from sim.task import replay

_SETTLE = replay.SETTLE_BEFORE + replay.SETTLE_AFTER  # s


def people() -> dict[str, tuple[str, list]]:
    """The lab people of each environment, from fixed seeds (300 pouring, 120 coffee, 150
    jam)."""
    return {
        POURING_ID: ("pouring", [d for seed, order in ((1004, "same"), (1009, "arbitrary"))
                                 for d in demos.pouring(4, order, 150, seed)]),
        COFFEE_ID: ("coffee", [d for task in (1, 2) for d in demos.coffee(task, 60, 2000 + task)]),
        FRUIT_JAM_ID: ("jam", list(demos.jam(150, 3000))),
    }


def commanded_seconds(task: str, demonstration) -> tuple[float, float]:
    """The RV-2A's commanded time of a person's own trajectory (s) and its uniform factor."""
    poses = world_from_tracker(np.asarray(demonstration.poses), profile_of("lab"))
    joints, scale = replay.commanded_joints(poses, demonstration.rate,
                                            grasps.held_tool(task).tool_in_flange, HOME, True)
    return joints.duration, scale


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--longest", type=int, default=10,
                        help="recordings per task turned into commands (the longest)")
    args = parser.parse_args()
    if args.longest < 1:
        parser.error(f"--longest must be at least 1; got {args.longest}")
    for env_id, (task, recorded) in people().items():
        limit = ENVIRONMENTS[env_id][1] / COMMAND_RATE
        durations = np.array([d.duration for d in recorded])
        worst = 0.0
        print(f"{env_id}: max_episode_steps {ENVIRONMENTS[env_id][1]} = {limit:.1f} s")
        for index in np.argsort(durations)[::-1][:args.longest]:
            seconds, scale = commanded_seconds(task, recorded[index])
            stretch = seconds - scale * recorded[index].duration
            worst = max(worst, seconds + _SETTLE)
            print(f"  person {index}: recorded {recorded[index].duration:.1f} s, x{scale:.2f}, "
                  f"commanded {seconds:.1f} s (local slow-down {stretch:+.2f} s)")
        bound = durations.max() * replay.MAX_SLOWDOWN + _SETTLE
        print(f"  {len(recorded)} people, longest recorded {durations.max():.1f} s (bound at "
              f"x{replay.MAX_SLOWDOWN:g}: {bound:.1f} s); longest commanded of the "
              f"{args.longest}: {worst:.1f} s with settling: "
              f"{'fits' if worst <= limit else 'DOES NOT FIT'}")


if __name__ == "__main__":
    main()
