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
from deduction.magnitudes import rests_look_scalar_last
from deduction.recordings import with_tool_offset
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


OFFSET = np.array([0.0, 0.0, -0.12, 1.0, 0.0, 0.0, 0.0])  # tool 12 cm below the sensor
SENSOR = np.array([0.0, 0.0, 0.12, 1.0, 0.0, 0.0, 0.0])  # the sensor in the tool's frame


def scalar_last(demo: Demonstration) -> Demonstration:
    """The recording as a file written x, y, z, w would be read (w, x, y, z expected)."""
    poses = np.array(demo.poses)
    poses[:, 3:] = poses[:, [4, 5, 6, 3]]
    return Demonstration(poses, demo.objects, demo.rate)


def through_offset(demo: Demonstration, swap: bool) -> Demonstration:
    """The tool poses as the command line makes them from a sensor 12 cm above the tool
    (--tool-offset), the sensor's file written scalar-last when ``swap``."""
    sensor = with_tool_offset(demo, SENSOR)
    return with_tool_offset(scalar_last(sensor) if swap else sensor, OFFSET)


def rests(demos: list[Demonstration]) -> np.ndarray:
    return np.array([np.asarray(d.poses)[k, 3:] for d in demos for k in (0, -1)])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--sets", type=int, default=3)
    parser.add_argument("--demos", type=int, default=4)
    args = parser.parse_args()
    print("| task | people | E*/L as recorded | scalar-last | via a tool offset | scalar-last "
          "via the offset | flagged right | flagged swapped |")
    print("|---|---|---|---|---|---|---|---|")
    for task in ("pouring", "coffee", "jam"):
        for profile in ("tidy", "lab"):
            rng = np.random.default_rng(28)
            errors: dict[str, list[float]] = {k: [] for k in ("right", "swapped", "offset",
                                                                   "offset swapped")}
            false_alarms = catches = 0
            for _ in range(args.sets):
                demos = recordings(task, profile, rng, args.demos)
                turned = [scalar_last(d) for d in demos]
                errors["right"].append(deduce(demos).error)
                errors["swapped"].append(deduce(turned).error)
                errors["offset"].append(deduce([through_offset(d, False) for d in demos]).error)
                errors["offset swapped"].append(
                    deduce([through_offset(d, True) for d in demos]).error)
                false_alarms += rests_look_scalar_last(rests(demos))
                catches += rests_look_scalar_last(rests(turned))
            cells = " | ".join(f"{min(v):.3f}-{max(v):.3f}" for v in errors.values())
            print(f"| {task} | {profile} | {cells} | {false_alarms}/{args.sets} sets | "
                  f"{catches}/{args.sets} sets |", flush=True)


if __name__ == "__main__":
    main()
