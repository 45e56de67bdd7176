"""Environment steps per second of every ToolHandling id, with and without granules.

Run as a script (prints a table; each figure the median of a few timed runs)::

    .venv/bin/python tests/benchmarks/bench_envs.py [--steps 300]

or through pytest-benchmark::

    .venv/bin/python -m pytest tests/benchmarks/bench_envs.py --benchmark-only

A step is one 141 Hz command (4 physics substeps) plus the scoring; the action holds the
robot near its start with a small seeded jitter, so contacts (granules resting in their
containers) are those of a real episode's quiet phases. Reset time is measured apart.
"""

from __future__ import annotations

import argparse
import statistics
import time

import gymnasium
import numpy as np
import pytest

import sim  # noqa: F401  (registers the environments)
from sim.world.granules import COFFEE_GRANULES_PER_JAR

# (label, id, keyword arguments): the default task scenes and their granule-free variants.
CASES = (
    ("pouring, 150 granules", "ToolHandling/Pouring-v2", {}),
    ("pouring, no granules", "ToolHandling/Pouring-v2", {"granules": False}),
    (f"coffee, 3 x {COFFEE_GRANULES_PER_JAR} granules", "ToolHandling/Coffee-v2", {}),
    ("coffee, no granules", "ToolHandling/Coffee-v2", {"granules_per_jar": 0}),
    ("fruit jam (no granules)", "ToolHandling/FruitJam-v2", {}),
)
_JITTER = np.radians(0.2)  # rad, per-step joint jitter around the start
_REPEATS = 3


def run_steps(env: gymnasium.Env, steps: int, seed: int = 0) -> float:
    """Reset with ``seed``, then time ``steps`` steps; returns steps per second."""
    observation, _ = env.reset(seed=seed)
    rng = np.random.default_rng(seed)
    start = observation["joint_pos"].copy()
    actions = start + rng.normal(0.0, _JITTER, (steps, 6))
    began = time.perf_counter()
    for action in actions:
        env.step(action)
    return steps / (time.perf_counter() - began)


def reset_seconds(env: gymnasium.Env, seed: int = 0) -> float:
    began = time.perf_counter()
    env.reset(seed=seed)
    return time.perf_counter() - began


@pytest.mark.parametrize("case", CASES, ids=[c[0] for c in CASES])
def test_steps(benchmark, case) -> None:
    _, env_id, kwargs = case
    env = gymnasium.make(env_id, **kwargs).unwrapped  # no step limit while timing
    observation, _ = env.reset(seed=0)
    benchmark(env.step, observation["joint_pos"])
    env.close()


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=300, help="timed steps per run")
    args = parser.parse_args()
    print(f"{'environment':28s} {'steps/s':>9s} {'x real time':>12s} {'reset s':>8s}")
    for label, env_id, kwargs in CASES:
        env = gymnasium.make(env_id, **kwargs).unwrapped
        rates = [run_steps(env, args.steps, seed) for seed in range(_REPEATS)]
        resets = [reset_seconds(env, seed) for seed in range(_REPEATS)]
        rate = statistics.median(rates)
        print(f"{label:28s} {rate:9.0f} {rate / 141.0:12.2f} {statistics.median(resets):8.3f}")
        env.close()


if __name__ == "__main__":
    main()
