"""Which lab-person constant spreads what each pour delivers, with the people's own on the robot.

A lab person pours open-loop (pour k of n tips A to where k/n of it runs out by the mean
outflow curve, ``sim.demonstrators.pouring._OUTFLOW``); on the robot the share of A each pour
delivers spreads 2-3 times as widely as the tidy people's, and a target left under 5 % is the
commonest failure of the people's own trajectories (docs/results.md, On the robot). This
executes ``--people`` lab people's own trajectories of one setting with one group of
constants at a time set to the tidy people's value and prints, per variant, the successes and
the standard deviation of each pour's share of A (as a JSON line per variant)::

    PYTHONPATH=$PWD .venv/bin/python tests/benchmarks/pour_share_spread.py pour-4-same \\
        --people 10 --variants lab hold pace
"""

from __future__ import annotations

import argparse
import dataclasses
import json

import numpy as np

from experiments.demos import setting_demos
from experiments.execution import execute_generated, intended_targets
from experiments.tasks import derived_seed
from sim.demonstrators.profiles import LAB, TIDY

VARIANTS = {  # name: the constants set to the tidy people's value
    "lab": (),
    "hold": ("hold",),
    "tilt_speed": ("tilt_speed",),
    "approach": ("approach_habit",),
    "pace": ("pace", "movement_pace_sigma"),
    "shake": ("shake", "shake_angle", "shakes", "shake_time"),
    "lip": ("lip_over_centre", "lip_sideways", "lip_along_habit", "lip_side_habit",
            "lip_height_habit", "lip_above_rim", "hover_noise"),
}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("setting", nargs="?", default="pour-4-same")
    parser.add_argument("--people", type=int, default=10)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--variants", nargs="+", default=list(VARIANTS), choices=list(VARIANTS))
    args = parser.parse_args()
    for variant in args.variants:
        people = dataclasses.replace(LAB, name=f"lab-{variant}", **{
            name: getattr(TIDY, name) for name in VARIANTS[variant]})
        demos = setting_demos(args.setting, args.people,
                              derived_seed(args.seed, "pour share spread", args.setting), people)
        shares, successes, reasons = [], 0, []
        for index, demo in enumerate(demos):
            targets = intended_targets("pouring", demo)
            outcome = execute_generated("pouring", dict(demo.objects), np.asarray(demo.poses),
                                        demo.rate, targets, np.random.default_rng([index]),
                                        profile=people)
            successes += bool(outcome["success"])
            if not outcome["success"]:
                reasons.append(outcome["reason"])
            total = int(outcome.get("granules", 150)) or 150
            shares.append([outcome.get("received", {}).get(t, 0) / total for t in targets])
        shares = np.array(shares)
        print(json.dumps({"setting": args.setting, "variant": variant,
                          "successes": successes, "people": len(demos),
                          "share_mean": np.round(shares.mean(axis=0), 3).tolist(),
                          "share_sd": np.round(shares.std(axis=0), 3).tolist(),
                          "share_min": np.round(shares.min(axis=0), 3).tolist(),
                          "reasons": reasons}), flush=True)


if __name__ == "__main__":
    main()
