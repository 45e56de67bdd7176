"""Benchmark: execute and score one 6 s pouring trajectory with its 150 granules on the RV-2A.

Target (issue 4): at most 15 s wall on this machine. Run as a benchmark

    .venv/bin/python -m pytest tests/benchmarks/bench_pouring.py --benchmark-enable -q

or as a script that prints the median of 3 runs, and optionally the physical success rate
of the virtual demonstrators' own trajectories executed on the robot, as they are and with
their targets moved (the full-rate check of the scoring):

    .venv/bin/python tests/benchmarks/bench_pouring.py [--rates N [--only pouring] [--no-timing]]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
import pytest

from sim.poses import quaternion_multiply, rotate
from sim.task.replay import execute_and_score, intended_targets, move_targets
from sim.world import props

LIMIT = 15.0  # s wall, issue 4
OBJECTS = {"B": (0.30, 0.12, 0, 0), "C": (0.30, -0.10, 0, 0), "D": (0.40, 0.02, 0, 0),
           "E": (0.25, -0.30, 0, 0)}
RATE = 30.0  # Hz


def pour_trajectory() -> np.ndarray:
    """6.0 s: lift vessel A, carry it over B, tip it to 135 degrees (lip to -x), put it back."""
    yaw = np.pi
    lip = np.array([props.VESSEL.outer_radius, 0.0, props.VESSEL.height])

    def pose(position: np.ndarray, tilt: float) -> np.ndarray:
        q = quaternion_multiply(np.array([np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)]),
                                      np.array([np.cos(tilt / 2), 0, np.sin(tilt / 2), 0]))
        return np.concatenate([position, q])

    def over_b(lip_height: float, tilt: float) -> np.ndarray:
        q = pose(np.zeros(3), tilt)[3:]
        return np.array([0.325, 0.12, lip_height]) - rotate(q, lip)  # lip 2.5 cm short of B

    rest = np.array([0.40, -0.22, 0.0])
    tilt = np.radians(135.0)
    keys = [(0.0, rest, 0.0), (0.2, rest, 0.0), (0.8, rest + [0, 0, 0.12], 0.0),
            (1.8, over_b(0.20, 0.0), 0.0), (3.0, over_b(0.10, tilt), tilt),
            (3.6, over_b(0.10, tilt), tilt), (4.3, over_b(0.20, 0.0), 0.0),
            (5.3, rest + [0, 0, 0.12], 0.0), (6.0, rest, 0.0)]
    times = np.array([k[0] for k in keys])
    samples = []
    for t in np.arange(0.0, 6.0 + 1e-9, 1.0 / RATE):
        j = min(int(np.searchsorted(times, t, side="right")) - 1, len(keys) - 2)
        u = (t - times[j]) / (times[j + 1] - times[j])
        u = u * u * (3 - 2 * u)
        samples.append(pose((1 - u) * keys[j][1] + u * keys[j + 1][1],
                            (1 - u) * keys[j][2] + u * keys[j + 1][2]))
    return np.array(samples)


def run_once() -> dict:
    """One execution and scoring; returns the outcome as a dict."""
    outcome = execute_and_score("pouring", OBJECTS, pour_trajectory(), RATE, targets=["B"],
                                rng=np.random.default_rng(0))
    return outcome.as_dict()


def test_pouring_execution_time(benchmark: pytest.FixtureRequest) -> None:
    result = benchmark.pedantic(run_once, rounds=3, iterations=1)
    median = benchmark.stats.stats.median
    print(f"\nexecute_and_score, 6 s pour with 150 granules: median {median:.2f} s wall; "
          f"B received {result['received']['B']}/150, spilled {result['spilled']}")
    assert median <= LIMIT


def success_rates(count: int, only: str = "") -> None:
    """Print the demonstrators' physical success on the robot, as recorded and moved."""
    from sim.demonstrators.coffee import coffee
    from sim.demonstrators.jam import jam
    from sim.demonstrators.pouring import pouring

    settings = {
        "jam": lambda rng: jam(count=count, rng=rng),
        "pouring B,C": lambda rng: pouring(("B", "C"), "same", count=count, rng=rng),
        "pouring B,C,D,E": lambda rng: pouring(("B", "C", "D", "E"), "arbitrary", count=count,
                                               rng=rng),
        "coffee 1": lambda rng: coffee(1, count=count, rng=rng),
        "coffee 2": lambda rng: coffee(2, count=count, rng=rng),
    }
    for name, make in settings.items():
        if only not in name:
            continue
        task = name.split()[0]
        rng = np.random.default_rng(2026)
        done, moved_done, reasons = 0, 0, []
        demos = make(rng)
        for index, demo in enumerate(demos):
            labels = None if demo.labels is None else [str(s) for s in demo.labels]
            targets = intended_targets(task, {}, labels)
            poses = np.asarray(demo.poses)
            outcome = execute_and_score(task, dict(demo.objects), poses, demo.rate,
                                        targets=targets, rng=np.random.default_rng(index))
            moved = move_targets(task, dict(demo.objects), targets,
                                 np.random.default_rng(index))
            moved_outcome = execute_and_score(task, moved, poses, demo.rate, targets=targets,
                                              rng=np.random.default_rng(index))
            done += outcome.success
            moved_done += moved_outcome.success
            if not outcome.success:
                reasons.append({k: v for k, v in outcome.scores.items() if k != "targets"})
        print(f"{name}: {done}/{len(demos)} succeed as demonstrated, {moved_done}/{len(demos)} "
              f"with the targets moved")
        for reason in reasons[:3]:
            print(f"   failed: {reason}")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rates", type=int, default=0,
                        help="also measure the demonstrators' success on N demonstrations")
    parser.add_argument("--only", default="",
                        help="settings whose name contains this (jam, pouring, coffee 2, ...)")
    parser.add_argument("--no-timing", action="store_true", help="skip the timing runs")
    arguments = parser.parse_args()
    if arguments.no_timing:
        success_rates(arguments.rates, arguments.only)
        return
    walls, cpus = [], []
    for _ in range(3):
        started, cpu = time.perf_counter(), time.process_time()
        result = run_once()
        walls.append(time.perf_counter() - started)
        cpus.append(time.process_time() - cpu)
    print(f"execute_and_score, 6 s pour with 150 granules: median "
          f"{statistics.median(walls):.2f} s wall (runs {', '.join(f'{w:.2f}' for w in walls)};"
          f" median CPU {statistics.median(cpus):.2f} s);"
          f" limit {LIMIT} s; success {result['success']}, B received "
          f"{result['received']['B']}/150, spilled {result['spilled']}, time scale "
          f"{result['execution']['time_scale']:.2f}")
    if arguments.rates:
        success_rates(arguments.rates, arguments.only)


if __name__ == "__main__":
    main()
