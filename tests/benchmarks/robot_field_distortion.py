"""Diagnosis: how much of the generated pours' failure on the robot is the tracker's field?

The `lab` people are recorded through a tracker whose field distortion (``LAB_DISTORTION``,
2.9 cm RMS per axis, wavelength 0.6 m; the knob that brings Table 4.4 into its band) moves
the recorded tool poses but not the objects. A person's own trajectory is mapped back exactly
(``world_from_tracker``) before the robot runs it. A generated one is the validating person's
delicate motions moved by the objects' displacement, so it carries the field of the validating
person's places into the new ones: the map at the new places removes a different error.

This script runs one split of Table 4.4 twice, with the `lab` people as they are and with the
very same people without the field (``distortion = 0``; every other draw is the same), deduces
on the training demonstrations, and executes the generated trajectory (moves lifted, as in
robot-success) and the person's own in the first test environments:

    .venv/bin/python tests/benchmarks/robot_field_distortion.py [--cups 3] [--order same]
        [--environments 8] [--repetition 0]

It prints one line per environment and the successes of each variant. Each pouring run is
about 11 s of granule physics.
"""

from __future__ import annotations

import argparse
import dataclasses

import numpy as np


def run(cups: int, order: str, environments: int, repetition: int, field: bool) -> tuple[int, int]:
    """Successes of the generated and of the people's own trajectories, one variant."""
    from deduction import deduce, generate
    from experiments.baselines_splits import split_of
    from experiments.execution import execute_generated, intended_targets
    from sim.demonstrators.profiles import LAB

    # the same people, drawn and recorded alike; only the field differs
    people = LAB if field else dataclasses.replace(LAB, distortion=0.0)
    split = split_of({"kind": "pouring", "profile": people, "training": 8, "cups": cups,
                      "order": order, "count": 18, "repetition": repetition}, 0)
    model = deduce(split["train"])
    label = "with the field" if field else "without the field"
    print(f"{label}: events {[e.obj for e in model.events]}")
    rng = np.random.default_rng(1)
    generated = own = 0
    for human in split["test"][:environments]:
        poses = generate(model, dict(human.objects), start=np.array(human.poses[0]),
                         end=np.array(human.poses[-1]))
        targets = intended_targets("pouring", human)
        ours = execute_generated("pouring", dict(human.objects), poses, human.rate, targets,
                                 rng, delicate=[(s.start, s.end) for s in model.segments],
                                 profile=people)
        theirs = execute_generated("pouring", dict(human.objects), np.asarray(human.poses),
                                   human.rate, targets, rng, profile=people)
        generated += bool(ours["success"])
        own += bool(theirs["success"])
        print(f"  generated {'ok' if ours['success'] else ours['reason'][:80]:<80} | "
              f"person's own {'ok' if theirs['success'] else theirs['reason'][:60]}")
    return generated, own


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cups", type=int, default=3, choices=(2, 3, 4))
    parser.add_argument("--order", default="same", choices=("same", "arbitrary"))
    parser.add_argument("--environments", type=int, default=8)
    parser.add_argument("--repetition", type=int, default=0)
    args = parser.parse_args()
    for field in (True, False):
        generated, own = run(args.cups, args.order, args.environments, args.repetition, field)
        print(f"  generated {generated}/{args.environments}, person's own {own}/"
              f"{args.environments}")


if __name__ == "__main__":
    main()
