"""Deduce from demonstrations, play the deduced intention in a ToolHandling environment.

``python -m sim.envs.example --task pouring --cups 2 --demos 4 --count 5``

1. The virtual demonstrator (``sim.demonstrators``) demonstrates the task ``--demos`` times,
   each on a freshly sampled table.
2. ``deduction.deduce`` finds the intention.
3. For each of ``--count`` episodes the environment samples a new table
   (``env.reset(seed=...)``), :class:`sim.envs.policies.DeducedTrajectoryPolicy` generates
   the trajectory for it and plays it command by command; the physical scoring decides.
4. The success rate over the episodes is printed (and returned by :func:`run`).
"""

from __future__ import annotations

import argparse
import logging
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import gymnasium
import numpy as np

import sim  # noqa: F401  (registers the environments)
from deduction import Demonstration, deduce
from deduction.console import with_progress
from sim import cli_errors, demonstrators
from sim.envs import COFFEE_ID, FRUIT_JAM_ID, POURING_ID
from sim.envs.policies import DeducedTrajectoryPolicy
from sim.robot.joint_trajectory import TrajectoryUnreachableError
from sim.world import props

log = logging.getLogger(__name__)

ENV_IDS = {"pouring": POURING_ID, "coffee": COFFEE_ID, "jam": FRUIT_JAM_ID}


@dataclass(frozen=True)
class EpisodeResult:
    """One episode of the deduced policy: its seed, whether it succeeded, and why not."""

    seed: int
    success: bool
    steps: int
    time_scale: float
    scores: dict[str, Any]
    reason: str = ""


def demonstrate(task: str, count: int, rng: np.random.Generator, *, cups: int = 2,
                order: str = "same", coffee_task: int = 1) -> list[Demonstration]:
    """``count`` demonstrations of the task variant by the virtual demonstrator."""
    if task == "pouring":
        return demonstrators.pouring(props.TASK_OBJECTS["pouring"][:cups], order, count, rng)
    if task == "coffee":
        return demonstrators.coffee(coffee_task, count, rng)
    if task == "jam":
        return demonstrators.jam(count, rng)
    raise ValueError(f"unknown task {task!r}; the tasks are {', '.join(ENV_IDS)}")


def play_episode(env: gymnasium.Env, policy: DeducedTrajectoryPolicy, seed: int) -> EpisodeResult:
    """Reset ``env`` with ``seed``, play the policy until success, truncation or its end."""
    observation, info = env.reset(seed=seed)
    try:
        policy.reset(observation)
    except TrajectoryUnreachableError as error:
        return EpisodeResult(seed, False, 0, 1.0, dict(info["scores"]), f"not executable: {error}")
    steps, terminated, truncated = 0, False, False
    while not (policy.finished or terminated or truncated):
        observation, _, terminated, truncated, info = env.step(policy(observation))
        steps += 1
    reason = "" if info["success"] else ("truncated" if truncated else "not done when played out")
    return EpisodeResult(seed, bool(info["success"]), steps, policy.time_scale,
                         dict(info["scores"]), reason)


def run(task: str, demos: int, episodes: int, seed: int, *, cups: int = 2, order: str = "same",
        coffee_task: int = 1, progress: bool = True) -> list[EpisodeResult]:
    """Demonstrate, deduce, and play ``episodes`` episodes; prints what happens."""
    rng = np.random.default_rng(seed)
    variant: dict[str, Any] = {"pouring": {"cups": cups, "order": order},
                               "coffee": {"coffee_task": coffee_task}, "jam": {}}[task]
    print(f"1. {demos} {task} demonstrations {variant} by the virtual demonstrator ...")
    demonstrations = demonstrate(task, demos, rng, cups=cups, order=order,
                                 coffee_task=coffee_task)
    started = time.perf_counter()
    result = deduce(demonstrations)
    print(f"2. Deduced in {time.perf_counter() - started:.1f} s: validating demonstration "
          f"{result.validating_index}, E*/L = {result.error:.4f}, events "
          + ", ".join(f"{e.obj} {e.start}-{e.end}" for e in result.events))
    env = gymnasium.make(ENV_IDS[task], **variant)
    policy = DeducedTrajectoryPolicy(result, task)
    seeds = [int(s) for s in rng.integers(0, 2**31 - 1, size=episodes)]
    print(f"3. Playing {episodes} episodes of {ENV_IDS[task]} ...")
    results = []
    for episode_seed in with_progress(seeds, desc="episodes", enabled=progress):
        outcome = play_episode(env, policy, episode_seed)
        results.append(outcome)
        log.info(f"   seed {outcome.seed}: {'success' if outcome.success else 'failure'} "
                   f"after {outcome.steps} steps (slowed {outcome.time_scale:.2f}x)"
                   + (f"; {outcome.reason}" if outcome.reason else "") + f"; {outcome.scores}")
    env.close()
    successes = sum(r.success for r in results)
    print(f"4. Success rate: {successes}/{episodes} = {successes / max(episodes, 1):.0%}")
    return results


def main(argv: Sequence[str] | None = None) -> int:
    """Command line entry: ``python -m sim.envs.example --help``; 2 on bad arguments."""
    return cli_errors.run(_main, argv)


def _main(argv: Sequence[str]) -> int:
    parser = cli_errors.ArgumentParser(prog="python -m sim.envs.example", description=__doc__,
                                       formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--task", choices=sorted(ENV_IDS), default="pouring")
    parser.add_argument("--demos", type=cli_errors.positive_int, default=4,
                        help="demonstrations to deduce from (at least 2)")
    parser.add_argument("--count", type=cli_errors.positive_int, default=5,
                        help="episodes N to play")
    parser.add_argument("--seed", type=cli_errors.seed, default=0)
    parser.add_argument("--cups", type=int, choices=range(1, len(props.TASK_OBJECTS["pouring"])
                                                          + 1), default=2,
                        help="pouring: target vessels (1-4)")
    parser.add_argument("--order", choices=("same", "arbitrary"), default="same",
                        help="pouring: pour in the order B, C, D, E or any order")
    parser.add_argument("--coffee-task", type=int, choices=(1, 2), default=1)
    args = parser.parse_args(argv)
    if args.demos < 2:
        parser.error(f"argument --demos: {args.demos} is less than 2 (the deduction needs a "
                     "validating demonstration and at least one other)")
    run(args.task, args.demos, args.count, args.seed, cups=args.cups, order=args.order,
        coffee_task=args.coffee_task)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
