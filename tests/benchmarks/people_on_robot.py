"""How often the simulated RV-2A succeeds with the people's own trajectories, per profile.

Issue 26's control target: a person's own recording, commanded to the robot as it is
(``experiments.execution.execute_generated``: never corrected; the scene's vessels where they
stand), does the task under the strict scoring (``sim.task.scoring``: every target at least
5 %, at most 5 % spilled, ...) in at least 95 % of executions, for every profile but
``stress``. Each execution is one fresh person in one fresh environment of a setting
(``experiments.demos.setting_demos`` with this script's own seed, not an experiment's), and
the share is reported with its Wilson 95 % interval::

    PYTHONPATH=$PWD .venv/bin/python tests/benchmarks/people_on_robot.py --profile lab \\
        --per-setting 3 --out /tmp/people-on-robot.jsonl
    PYTHONPATH=$PWD .venv/bin/python tests/benchmarks/people_on_robot.py --summary \\
        --out /tmp/people-on-robot.jsonl

A pouring execution takes ~40-60 s of CPU (granule physics); results are appended to
``--out`` one JSON line per execution, so a killed run resumes where it stopped.
"""

from __future__ import annotations

import argparse
import functools
import json
from pathlib import Path

import numpy as np

from sim.envs.evaluate import wilson_interval

SETTINGS = ("pour-2-same", "pour-2-arbitrary", "pour-3-same", "pour-3-arbitrary",
            "pour-4-same", "pour-4-arbitrary", "coffee-1", "coffee-2", "jam")
DRAWN = 20  # people drawn per setting (the first --per-setting of them execute)


@functools.cache
def _people(setting: str, profile: str, seed: int) -> tuple:
    """The DRAWN people of ``setting`` (drawn once per run, not once per execution)."""
    from experiments.demos import setting_demos
    from experiments.tasks import derived_seed

    return tuple(setting_demos(setting, DRAWN, derived_seed(seed, "people on robot", setting),
                               profile))


def execute(setting: str, index: int, profile: str, seed: int) -> dict:
    """The robot doing person ``index`` (of DRAWN) of ``setting``'s own trajectory."""
    from experiments.demos import task_of
    from experiments.execution import execute_generated, intended_targets

    task = task_of(setting)
    demo = _people(setting, profile, seed)[index]
    outcome = execute_generated(task, dict(demo.objects), np.asarray(demo.poses), demo.rate,
                                intended_targets(task, demo),
                                np.random.default_rng([seed, index]), profile=profile)
    return {"profile": profile, "setting": setting, "index": index, "seed": seed,
            "success": bool(outcome["success"]), "reason": outcome.get("reason", "")}


def summary(path: Path) -> None:
    """Per profile (and setting) the share of successes with its Wilson interval."""
    rows = [json.loads(line) for line in path.read_text().splitlines() if line.strip()]
    for profile in sorted({r["profile"] for r in rows}):
        mine = [r for r in rows if r["profile"] == profile]
        done = sum(r["success"] for r in mine)
        low, high = wilson_interval(done, len(mine))
        print(f"{profile}: {done}/{len(mine)} = {done / len(mine):.0%} "
              f"(Wilson 95 % {low:.0%}-{high:.0%})")
        for setting in SETTINGS:
            runs = [r for r in mine if r["setting"] == setting]
            if runs:
                print(f"  {setting:17s} {sum(r['success'] for r in runs)}/{len(runs)}  "
                      + "; ".join(f"#{r['index']}: {r['reason']}" for r in runs
                                  if not r["success"]))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", default="lab", choices=("lab", "tidy", "stress"))
    parser.add_argument("--settings", nargs="*", default=list(SETTINGS))
    parser.add_argument("--per-setting", type=int, default=2)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--out", type=Path, required=True, help="JSON lines, appended")
    parser.add_argument("--summary", action="store_true", help="only summarise --out")
    args = parser.parse_args()
    if not 1 <= args.per_setting <= DRAWN:
        parser.error(f"--per-setting must be 1..{DRAWN}")
    if args.summary:
        summary(args.out)
        return
    done = set()
    if args.out.exists():
        done = {(r["profile"], r["setting"], r["index"], r["seed"]) for r in
                map(json.loads, filter(str.strip, args.out.read_text().splitlines()))}
    # Interleave the settings, so a stopped run has sampled all of them.
    for index in range(args.per_setting):
        for setting in args.settings:
            if (args.profile, setting, index, args.seed) in done:
                continue
            row = execute(setting, index, args.profile, args.seed)
            with args.out.open("a") as stream:
                stream.write(json.dumps(row) + "\n")
            print(f"{setting} #{index}: {'ok' if row['success'] else 'FAIL ' + row['reason']}",
                  flush=True)
    summary(args.out)


if __name__ == "__main__":
    main()
