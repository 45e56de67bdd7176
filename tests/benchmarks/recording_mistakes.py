"""E*/L of the virtual people, and of the same recordings with the usual mistakes, and whether
the command line's checks (deduction/magnitudes.py) would flag them.

    PYTHONPATH=$PWD .venv/bin/python tests/benchmarks/recording_mistakes.py [--sets 3]

For each task (pouring 2 cups same order, coffee task 1, fruit jam) and people profile (tidy,
lab), ``--sets`` sets of 4 demonstrations: E*/L as recorded, E*/L with the quaternions written
scalar-last (x, y, z, w read as w, x, y, z), and the share of recordings that
``looks_scalar_last`` flags in each case (a false alarm on the right order; a catch on the
swapped one). The numbers back ``deduction.magnitudes.HIGH_ERROR`` and the docs.
"""

from __future__ import annotations

import argparse

import numpy as np

from deduction import Demonstration, deduce
from deduction.magnitudes import looks_scalar_last
from sim import demonstrators
from sim.demonstrators.coffee import coffee_demonstration
from sim.demonstrators.jam import jam_demonstration
from sim.demonstrators.pouring import pouring_demonstration


def recordings(task: str, profile: str, rng: np.random.Generator, count: int
               ) -> list[Demonstration]:
    shown = []
    for _ in range(count):
        table = demonstrators.sample_environment(task, rng)
        if task == "pouring":
            order = demonstrators.choose_order(table, ("B", "C"), "same", rng)
            shown.append(pouring_demonstration(table, order, rng, True, profile=profile))
        elif task == "coffee":
            shown.append(coffee_demonstration(table, demonstrators.TASK_SCOOPS[1], rng,
                                              profile=profile))
        else:
            shown.append(jam_demonstration(table, rng, profile=profile))
    return shown


def scalar_last(demo: Demonstration) -> Demonstration:
    """The recording as a file written x, y, z, w would be read (w, x, y, z expected)."""
    poses = np.array(demo.poses)
    poses[:, 3:] = poses[:, [4, 5, 6, 3]]
    return Demonstration(poses, demo.objects, demo.rate)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sets", type=int, default=3)
    parser.add_argument("--demos", type=int, default=4)
    args = parser.parse_args()
    print("| task | people | E*/L as recorded | E*/L scalar-last | flagged right | "
          "flagged swapped |")
    print("|---|---|---|---|---|---|")
    for task in ("pouring", "coffee", "jam"):
        for profile in ("tidy", "lab"):
            rng = np.random.default_rng(28)
            right, swapped, false_alarms, catches, total = [], [], 0, 0, 0
            for _ in range(args.sets):
                demos = recordings(task, profile, rng, args.demos)
                turned = [scalar_last(d) for d in demos]
                right.append(deduce(demos).error)
                swapped.append(deduce(turned).error)
                false_alarms += sum(looks_scalar_last(np.asarray(d.poses)[:, 3:]) for d in demos)
                catches += sum(looks_scalar_last(np.asarray(d.poses)[:, 3:]) for d in turned)
                total += len(demos)
            print(f"| {task} | {profile} | {min(right):.3f}-{max(right):.3f} | "
                  f"{min(swapped):.3f}-{max(swapped):.3f} | {false_alarms}/{total} | "
                  f"{catches}/{total} |", flush=True)


if __name__ == "__main__":
    main()
