"""Why the robot failed the people's own trajectories in a robot-success run.

``python -m experiments run robot-success`` keeps every setting's task record (the scores of
every execution) in ``results/robot-success/_partial/<code fingerprint>/``; this reads the
newest fingerprint's records and prints, per setting, the person's own (control) runs that
failed with the scorer's reason, then counts the failures by kind (``_KINDS``): unreachable,
a joint over its speed limit (a whip of the wrist), coffee scoops off the plan, jam coverage,
a pouring target short of its share, granules spilled, a wrong vessel.

    .venv/bin/python tests/benchmarks/robot_success_failures.py [results/robot-success]
"""

from __future__ import annotations

import argparse
import pickle
import re
from collections import Counter
from pathlib import Path

from sim.task.scoring import POUR_MIN_SHARE

_SHARE = re.compile(r"got (\d+)/(\d+)")


def _target_short(reason: str) -> bool:
    """A pouring target got less than its minimum share (sim.task.scoring.POUR_MIN_SHARE)."""
    return any(int(got) < POUR_MIN_SHARE * int(of) for got, of in _SHARE.findall(reason))


# kinds in the order a reason is tested against them: the first match names the failure
_KINDS = (
    ("not executable", re.compile(r"not executable").search),
    ("a joint over its speed limit", re.compile(r"over their speed limit").search),
    ("coffee scoops off the plan", re.compile(r"scooped_from").search),
    ("jam coverage under 20 %", re.compile(r"coverage").search),
    ("a target under 5 % of the granules", _target_short),
    ("granules spilled or left in A", re.compile(r"spilled|in A").search),
    ("a granule in a wrong vessel", re.compile(r"strays").search),
)


def failure_kind(reason: str) -> str:
    """The kind of a scorer's failure reason: the first of _KINDS it matches."""
    return next((kind for kind, matches in _KINDS if matches(reason)), "other")


def newest_records(folder: Path) -> list[dict]:
    """The setting records of the newest code fingerprint's cache in ``folder``."""
    caches = sorted((folder / "_partial").glob("*"), key=lambda path: path.stat().st_mtime)
    if not caches:
        raise SystemExit(f"error: {folder / '_partial'} holds no task records; run "
                         "`python -m experiments run robot-success` first")
    records = []
    for path in sorted(caches[-1].glob("*.pkl")):
        with open(path, "rb") as handle:
            records.append(pickle.load(handle).value)
    return records


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("folder", nargs="?", type=Path, default=Path("results/robot-success"))
    args = parser.parse_args()
    kinds: Counter[str] = Counter()
    total = failed = 0
    for record in sorted(newest_records(args.folder), key=lambda r: r["setting"]):
        runs = [run for run in record["runs"] if "person" in run]
        failures = [(index, run["human_trajectory_reason"]) for index, run in enumerate(runs)
                    if not run["human_trajectory_success"]]
        total, failed = total + len(runs), failed + len(failures)
        print(f"{record['setting']}: the person's own {len(runs) - len(failures)}/{len(runs)}")
        for index, reason in failures:
            kind = failure_kind(reason)
            kinds[kind] += 1
            scale = runs[index]["person"].get("execution", {}).get("time_scale")
            print(f"  environment {index}: {kind} (slow-down {scale}): {reason}")
    print(f"\nall settings: {total - failed}/{total} succeed "
          f"({100.0 * (total - failed) / max(total, 1):.0f} %)")
    for kind, count in kinds.most_common():
        print(f"  {count:3d}  {kind}")


if __name__ == "__main__":
    main()
