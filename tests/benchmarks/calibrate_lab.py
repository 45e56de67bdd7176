"""Calibrate the lab profile on Table 4.4 (DTW error) and Table 4.6 (path length, time).

Runs the Table 4.4 protocol (18 demonstrations per setting, 8 for training, test data the
others whose operating order matches) for a few repetitions, and Table 4.6's means, for a
profile; prints each figure beside the dissertation's. Short by design (the machine is
shared)::

    PYTHONPATH=$PWD python tests/benchmarks/calibrate_lab.py --profile lab --repetitions 2
    PYTHONPATH=$PWD python tests/benchmarks/calibrate_lab.py --floor 200  # person against person
    PYTHONPATH=$PWD python tests/benchmarks/calibrate_lab.py --reach 60   # the RV-2A's reach
    PYTHONPATH=$PWD python tests/benchmarks/calibrate_lab.py --paths 60  # Table 4.6 only
    PYTHONPATH=$PWD python tests/benchmarks/calibrate_lab.py --set carry_habit=0,0.14 \
        --set route_bend=-0.04,0.04     # a candidate: the lab profile with fields replaced
    PYTHONPATH=$PWD python tests/benchmarks/calibrate_lab.py --profile stress \
        --set field=0.01,0.6            # an unmapped field of 1 cm RMS at 0.6 m

``--set NAME=VALUE`` replaces one field of the profile (``sim.demonstrators.profiles.
Profile``): a number, ``LOW,HIGH`` for a Spread, ``RMS,WAVELENGTH`` for the tracker's field
(only a ``stress`` profile may carry an unrealistic one). Table 4.4's lines give the project's
DTW reading (mean along the warping path) and the two others (``experiments.dtw_readings``).
The calibration verdict is the experiments' own protocol (docs/calibration.md).
"""

from __future__ import annotations

import argparse
import dataclasses
import time

import numpy as np

from experiments.paper import POURING_SETTINGS, TABLE_4_4_ERROR_M, TABLE_4_6, targets_for
from experiments.protocol import evaluate_split, random_split
from sim.demonstrators import pouring
from sim.demonstrators.field import Field
from sim.demonstrators.motion import path_length
from sim.demonstrators.profiles import PROFILES, Profile, Spread, profile_of


def with_changes(profile: str, changes: list[str]) -> Profile:
    """``profile`` with the fields ``NAME=VALUE`` (``LOW,HIGH`` for a Spread) replaced."""
    base = profile_of(profile)
    replaced: dict[str, object] = {}
    for change in changes:
        name, _, value = change.partition("=")
        if not hasattr(base, name) or not value:
            raise SystemExit(f"--set {change!r}: not NAME=VALUE with a field of Profile")
        current = getattr(base, name)
        if isinstance(current, Field):
            rms, _, wavelength = value.partition(",")
            replaced[name] = Field(float(rms), float(wavelength or current.wavelength))
        elif isinstance(current, Spread):
            low, _, high = value.partition(",")
            replaced[name] = Spread(float(low), float(high or low))
        else:
            replaced[name] = type(current)(float(value))
    return dataclasses.replace(base, **replaced) if replaced else base


def table_4_4(profile: Profile, repetitions: int, seed: int, settings) -> None:
    for cups, order in settings:
        demos = pouring(targets_for(cups), order, 18, np.random.default_rng([seed, cups,
                                                                             len(order)]),
                        profile=profile)
        lengths = [path_length(d.poses[:, :3]) for d in demos]
        durations = [d.duration for d in demos]
        rng = np.random.default_rng([seed, 99, cups, len(order)])
        errors, found, comparisons, rms_path, rms_test = [], 0, 0, [], []
        began = time.perf_counter()
        for _ in range(repetitions):
            train, rest = random_split(18, 8, rng)
            split = evaluate_split(demos, train, rest, match_order=True)
            found += split.correct
            comparisons += len(split.errors)
            if split.errors:
                errors.append(split.mean_error)
                rms_path.append(split.mean_reading(0))
                rms_test.append(split.mean_reading(1))
        paper_error = TABLE_4_4_ERROR_M[(cups, order)]
        paper_path, paper_time = TABLE_4_6[(cups, order)]
        error = float(np.mean(errors)) if errors else float("nan")
        print(f"{cups} {order:9s} error {error:.3f} m ({error / paper_error - 1:+.0%}, "
              f"{comparisons} comparisons, found {found}/{repetitions}; RMS path "
              f"{np.mean(rms_path) if rms_path else np.nan:.3f}, RMS test "
              f"{np.mean(rms_test) if rms_test else np.nan:.3f})  path "
              f"{np.mean(lengths):.3f} ({np.mean(lengths) / paper_path - 1:+.0%})  time "
              f"{np.mean(durations):.2f} ({np.mean(durations) / paper_time - 1:+.0%})  "
              f"[{time.perf_counter() - began:.0f} s]", flush=True)


def mean_path_and_time(profile: Profile, cups: int, order: str, count: int, seed: int
                       ) -> tuple[float, float]:
    """Table 4.6's figures, path (m) and time (s), averaged over ``count`` people of a setting."""
    demos = pouring(targets_for(cups), order, count, np.random.default_rng([seed, cups]),
                    profile=profile)
    return (float(np.mean([path_length(d.poses[:, :3]) for d in demos])),
            float(np.mean([d.duration for d in demos])))


def table_4_6(profile: Profile, count: int, seed: int) -> None:
    """Table 4.6's means over ``count`` demonstrations per setting (no deduction: cheap)."""
    for cups, order in POURING_SETTINGS:
        length, duration = mean_path_and_time(profile, cups, order, count, seed)
        paper_path, paper_time = TABLE_4_6[(cups, order)]
        print(f"{cups} {order:9s} path {length:.3f} m ({length / paper_path - 1:+.1%})  time "
              f"{duration:.2f} s ({duration / paper_time - 1:+.1%})  [{count} demonstrations]",
              flush=True)


def floor(profile: Profile, pairs: int, seed: int, settings) -> None:
    """DTW position error between two people of one environment and one order, per setting.

    The person-against-person floor of Table 4.4 (``experiments.floor.floor_errors``, as the
    table's ``floor_lab_m``): a generated trajectory is one person's pieces, so the table's
    error is about this (docs/calibration.md). Cheap (no deduction): the way to see whether a
    candidate can reach Table 4.4 before running its protocol. Also prints the mean path of
    ``2 * pairs`` other people of the setting against Table 4.6.
    """
    from experiments.floor import floor_errors

    for cups, order in settings:
        errors = floor_errors(cups, order, pairs, profile,
                              np.random.default_rng([seed, cups, len(order)]))
        error = float(np.mean(errors))
        length, _ = mean_path_and_time(profile, cups, order, 2 * pairs, seed)
        paper_path = TABLE_4_6[(cups, order)][0]
        print(f"{profile.name} floor, {cups} {order:9s} {error:.4f} m "
              f"({error / TABLE_4_4_ERROR_M[(cups, order)] - 1:+.0%} of Table 4.4; sd "
              f"{np.std(errors):.3f}, {pairs} pairs)  path {length / paper_path - 1:+.1%}",
              flush=True)


def reach(profile: Profile, people: int, seed: int, settings) -> None:
    """What ``people`` people per setting ask of the RV-2A (``sim.demonstrators.feasibility``):
    the people's own trajectories must run on the robot (issue 26: 95 % of executions), and a
    wider pour side or stance runs out of its reach first. Kinematics only: seconds, not the
    granule physics of ``people_on_robot.py``."""
    from sim.demonstrators.feasibility import robot_demand

    unreachable, total, margins, collisions = 0, 0, [], 0
    for cups, order in settings:
        rng = np.random.default_rng([seed, 7, cups, len(order)])
        for demonstration in pouring(targets_for(cups), order, people, rng, profile=profile):
            demand = robot_demand(demonstration, "pouring")
            total += 1
            if not demand.reachable:
                unreachable += 1
                continue
            margins.append(demand.limit_margin)
            collisions += demand.clearance < 0.0
    margin = np.array(margins) if margins else np.array([np.nan])
    print(f"{profile.name} reach: {unreachable} of {total} people out of the RV-2A's reach; "
          f"joint-limit margin min {margin.min():.1f} deg, 5th percentile "
          f"{np.percentile(margin, 5):.1f} deg; arm into a prop in {collisions}", flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--profile", default="lab", choices=PROFILES)
    parser.add_argument("--repetitions", type=int, default=2)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--cups", type=int, nargs="*", default=None)
    parser.add_argument("--floor", type=int, nargs="?", const=10, default=0, metavar="PAIRS",
                        help="only the person-against-person floor, PAIRS pairs per setting")
    parser.add_argument("--reach", type=int, default=0, metavar="PEOPLE",
                        help="only the robot's reach of PEOPLE people per setting")
    parser.add_argument("--set", action="append", default=[], metavar="NAME=VALUE",
                        help="replace a field of the profile (LOW,HIGH for a range)")
    parser.add_argument("--k", type=float, default=1.0,
                        help="scale every spread of the profile (Profile.scaled), after --set")
    parser.add_argument("--paths", type=int, default=0,
                        help="only Table 4.6's means over this many demonstrations per setting")
    arguments = parser.parse_args()
    profile = with_changes(arguments.profile, arguments.set)
    if arguments.k != 1.0:
        profile = profile.scaled(arguments.k)
    if arguments.paths:
        table_4_6(profile, arguments.paths, arguments.seed)
        return
    settings = [s for s in POURING_SETTINGS if arguments.cups is None or s[0] in arguments.cups]
    if arguments.floor:
        floor(profile, arguments.floor, arguments.seed, settings)
        return
    if arguments.reach:
        reach(profile, arguments.reach, arguments.seed, settings)
        return
    table_4_4(profile, arguments.repetitions, arguments.seed, settings)


if __name__ == "__main__":
    main()
