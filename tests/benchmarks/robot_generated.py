"""Generated trajectories against the people's own on the robot, a few environments per setting.

For each setting: deduce on ``--training`` demonstrations of the chosen people, then in
``--environments`` new environments (fresh demonstrations' objects and rest poses) execute
the person's own trajectory and the generated one with every ``--joins`` (lifted over the
props, ``sim.world.clearance``; timed by TOPP-RA, ``sim.robot.retiming``) and print, per
environment and in total: success, the scorer's reason, the largest one-sample tool step of
the generated trajectory and of the person's, and the execution time over the person's.
``--order random`` / ``planned`` runs that order of V*'s events instead (``by-position``);
``--joins faithful --retiming uniform`` is the pipeline before issue 27.

    PYTHONPATH=$PWD .venv/bin/python tests/benchmarks/robot_generated.py pour-2-same \
        --profile lab --set distortion=0 --environments 3 --joins own cubic
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np

from deduction import deduce, ordered_trajectory, plan_order
from experiments.demos import setting_demos, setting_seed, task_of
from experiments.execution import execute_generated, intended_targets
from experiments.orders import amounts, random_other_order, relative_amounts
from experiments.robot_success import largest_step
from experiments.tasks import derived_seed
from sim.demonstrators.profiles import Profile, profile_of


def _profile(name: str, changes: list[str]) -> Profile:
    base = profile_of(name)
    replaced = {}
    for change in changes:
        field, _, value = change.partition("=")
        replaced[field] = type(getattr(base, field))(float(value))
    return dataclasses.replace(base, **replaced) if replaced else base


def _short(values: dict[str, float]) -> str:
    return ", ".join(f"{k} {v:.3g}" for k, v in sorted(values.items()) if v)


def _order(kind: str, result, human, rng: np.random.Generator) -> tuple[int, ...] | None:
    if kind == "vstar":
        return None
    if kind == "random":
        return random_other_order(result, rng)
    return plan_order(result, dict(human.objects), human.poses[0], human.poses[-1],
                      "by-position").order


def run_setting(setting: str, profile: Profile, training: int, environments: int,
                joins: list[str], order_kind: str, seed: int, retiming: str = "toppra"
                ) -> dict[str, list]:
    task = task_of(setting)
    train = setting_demos(setting, training, setting_seed(seed, setting), profile)
    result = deduce(list(train))
    print(f"{setting}: V* = demonstration {result.validating_index}, segments "
          + " ".join(f"{s.obj}{s.start}-{s.end}" for s in result.segments), flush=True)
    humans = setting_demos(setting, environments,
                           derived_seed(seed, "new environments", setting), profile)
    rng = np.random.default_rng(seed)
    tally: dict[str, list] = {"person": []} | {j: [] for j in joins}
    for number, human in enumerate(humans):
        targets = intended_targets(task, human)
        began = time.perf_counter()
        person = execute_generated(task, dict(human.objects), np.asarray(human.poses),
                                   human.rate, targets, rng, profile=profile, retiming=retiming)
        own_time = float(person.get("execution", {}).get("duration_s", np.nan))
        tally["person"].append((bool(person["success"]), largest_step(human.poses), 1.0))
        print(f"  env {number} person {'OK ' if person['success'] else 'FAIL'} step "
              f"{largest_step(human.poses):.3f} m, {own_time:.1f} s "
              f"({own_time / ((len(human.poses) - 1) / human.rate):.2f}x its recording) "
              f"{person['reason']}", flush=True)
        order = _order(order_kind, result, human, rng)
        if order_kind != "vstar" and order is None:
            print("  (only V*'s order allowed)")
        for join in joins:
            done = ordered_trajectory(result, dict(human.objects), human.poses[0],
                                      human.poses[-1], order, True, "by-position", join)
            record = execute_generated(task, dict(human.objects), done.poses, human.rate,
                                       targets, rng, profile=profile, retiming=retiming,
                                       delicate=done.delicate,
                                       on_background=done.on_background)
            duration = float(record.get("execution", {}).get("duration_s", np.nan))
            step = largest_step(done.poses)
            tally[join].append((bool(record["success"]), step, duration / own_time))
            share = relative_amounts(task, record, person, targets) if "reason" in person \
                else None
            print(f"  env {number} {join:8s} {'OK ' if record['success'] else 'FAIL'} step "
                  f"{step:.3f} m, {duration:.1f} s = {duration / own_time:.2f}x the person's; "
                  f"amounts {_short(amounts(task, record))} (person's "
                  f"{_short(amounts(task, person))}; least share of the person's "
                  f"{'n/a' if share is None else f'{share:.2f}'}) {record['reason']}",
                  flush=True)
        print(f"  ({time.perf_counter() - began:.0f} s)", flush=True)
    return tally


def override_timing(pour_pace: float | None, slow_tilt_deg: float | None) -> None:
    """From now on every execution runs its pours at ``1 / pour_pace`` of the person's pace
    (instead of ``sim.robot.retiming.POUR_PACE``) and slows the emptying tasks' tools past
    ``slow_tilt_deg`` degrees (instead of ``sim.task.replay.SLOW_TILTS``); None keeps the
    constants."""
    from sim.task import replay

    if pour_pace is not None:
        import functools

        from sim.robot import retiming

        replay.retime = functools.partial(retiming.retime, slow_pace=pour_pace)
    if slow_tilt_deg is not None:
        emptied = replay.slow_tilt_of
        tilt = float(np.radians(slow_tilt_deg))
        replay.slow_tilt_of = lambda task: None if emptied(task) is None else tilt


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("settings", nargs="+")
    parser.add_argument("--profile", default="tidy")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="replace a numeric field of the profile, e.g. distortion=0")
    parser.add_argument("--training", type=int, default=8)
    parser.add_argument("--environments", type=int, default=3)
    parser.add_argument("--joins", nargs="*", default=["own"])
    parser.add_argument("--order", choices=("vstar", "random", "planned"), default="vstar")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--retiming", choices=("toppra", "uniform"), default="toppra",
                        help="uniform: the former uniform slow-down (at most 4x)")
    parser.add_argument("--pour-pace", type=float, default=None,
                        help="TOPP-RA's pour slow-down instead of sim.robot.retiming.POUR_PACE")
    parser.add_argument("--slow-tilt", type=float, default=None, metavar="DEG",
                        help="the emptying tasks' slow region from this tilt instead of "
                             "theirs (sim.task.replay.SLOW_TILTS)")
    args = parser.parse_args()
    override_timing(args.pour_pace, args.slow_tilt)
    profile = _profile(args.profile, args.set)
    for setting in args.settings:
        training = 10 if setting == "jam" else args.training
        tally = run_setting(setting, profile, training, args.environments, args.joins,
                            args.order, args.seed, args.retiming)
        for name, runs in tally.items():
            ok = sum(r[0] for r in runs)
            print(f"{setting} {name:8s}: {ok}/{len(runs)} succeed; largest step "
                  f"{max(r[1] for r in runs):.3f} m; duration over the person's: max "
                  f"{max(r[2] for r in runs):.2f}, median {np.median([r[2] for r in runs]):.2f}")


if __name__ == "__main__":
    main()
