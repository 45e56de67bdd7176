"""The evaluation protocol of the ToolHandling environments: fixed tables, success with its
Wilson 95 % interval, mean return.

``python -m sim.envs.evaluate pouring --cups 2 --order same --policy deduced [--count 5]``

Protocol (so that numbers from different methods compare):

1. Each environment id has one evaluation table set (:data:`EVALUATION_TABLES`): the named
   list of :data:`TABLE_SIZE` reset seeds from :data:`FIRST_SEED`. Episode ``k`` is
   ``env.reset(seed=seeds[k])``; the tables are whatever those seeds draw, the same on every
   machine. They are apart from the seeds the datasets use (``sim.envs.dataset``, from 0).
2. The policy plays each episode until the environment terminates (success) or truncates
   (``max_episode_steps``), or it is finished (``sim.envs.rollout``). A trajectory the arm
   cannot follow counts as a failure with return 0.
3. Reported: successes / episodes, the Wilson score 95 % interval of the success rate
   (``scipy.stats.binomtest(...).proportion_ci(method="wilson")``), the mean return (the sum
   of the environment's rewards) and its standard deviation, and the table name with the
   number of episodes used (``--count N`` takes the first N seeds: a quick look only).

Policies: ``deduced`` (deduced from ``--demos`` demonstrations of the virtual person on
tables of their own, seed ``--demo-seed``), ``people`` (the person demonstrating on each
evaluation table), ``random``, or ``module:function`` (``sim.envs.rollout``).
"""

from __future__ import annotations

import argparse
import json
import logging
import time
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import gymnasium
import numpy as np
from scipy.stats import binomtest

import sim  # noqa: F401  (registers the environments)
from deduction.console import with_progress
from sim import cli_errors
from sim.envs import ENVIRONMENTS
from sim.envs.rollout import (
    ENV_IDS,
    POLICIES,
    Episode,
    add_variant_arguments,
    make_policy,
    run_episode,
    variant,
)

log = logging.getLogger(__name__)

FIRST_SEED = 1_000_000  # far from the datasets' seeds (0 up)
TABLE_SIZE = 100  # episodes per evaluation: a 95 % interval of about +-10 points at p = 0.5
CONFIDENCE = 0.95


@dataclass(frozen=True)
class EvaluationTable:
    """A named, fixed list of reset seeds of one environment id."""

    name: str
    env_id: str
    seeds: tuple[int, ...]


EVALUATION_TABLES: dict[str, EvaluationTable] = {
    env_id: EvaluationTable(f"{env_id.split('/')[-1]}:eval-{TABLE_SIZE}", env_id,
                            tuple(range(FIRST_SEED, FIRST_SEED + TABLE_SIZE)))
    for env_id in ENVIRONMENTS
}


@dataclass(frozen=True)
class Report:
    """What one evaluation found."""

    env_id: str
    variant: dict[str, Any]
    policy: str
    table: str
    episodes: int
    successes: int
    success_rate: float
    interval: tuple[float, float]  # Wilson score interval of the success rate, CONFIDENCE
    mean_return: float
    std_return: float
    seconds: float
    results: tuple[Episode, ...]

    def summary(self) -> str:
        """One line: ``7/10 = 70 % (95 % CI 40-89 %), mean return 1.52 +- 0.61``."""
        low, high = self.interval
        return (f"{self.env_id} {self.variant} policy {self.policy} on {self.table} "
                f"(first {self.episodes}): success {self.successes}/{self.episodes} = "
                f"{self.success_rate:.0%} ({CONFIDENCE:.0%} Wilson interval {low:.0%}-"
                f"{high:.0%}), mean return {self.mean_return:.3f} +- {self.std_return:.3f}"
                f" ({self.seconds:.0f} s)")


def wilson_interval(successes: int, episodes: int) -> tuple[float, float]:
    """Wilson score interval of a success rate at :data:`CONFIDENCE` (scipy); (nan, nan)
    without episodes. The one home of the interval: the experiments' tables use it too."""
    if episodes == 0:
        return float("nan"), float("nan")
    interval = binomtest(int(successes), int(episodes)).proportion_ci(
        confidence_level=CONFIDENCE, method="wilson")
    return float(interval.low), float(interval.high)


def evaluate(task: str, policy: str = "deduced", *, episodes: int | None = None,
             cups: int = 2, order: str = "same", coffee_task: int = 1, demos: int = 4,
             demo_seed: int = 0, max_steps: int | None = None,
             env_kwargs: dict[str, Any] | None = None, progress: bool = True) -> Report:
    """Play ``policy`` on the first ``episodes`` (default all) of the task's evaluation table."""
    variant_args = variant(task, cups=cups, order=order, coffee_task=coffee_task)
    table = EVALUATION_TABLES[ENV_IDS[task]]
    count = len(table.seeds) if episodes is None else episodes
    if not 1 <= count <= len(table.seeds):
        raise ValueError(f"--count must be from 1 to {len(table.seeds)} (the table "
                         f"{table.name}); got {count}")
    if max_steps is not None and max_steps < 1:
        raise ValueError(f"--max-steps must be at least 1; got {max_steps}")
    env = gymnasium.make(table.env_id, **variant_args, **(env_kwargs or {}))
    started = time.perf_counter()
    chosen = make_policy(policy, env, task, variant_args, demos=demos, demo_seed=demo_seed)
    results = []
    for seed in with_progress(table.seeds[:count], desc=f"{policy} on {table.name}",
                      enabled=progress):
        results.append(run_episode(env, chosen, seed, max_steps))
    env.close()
    successes = sum(r.success for r in results)
    returns = np.array([r.episode_return for r in results])
    return Report(table.env_id, variant_args, policy, table.name, count, successes,
                  successes / count, wilson_interval(successes, count), float(returns.mean()),
                  float(returns.std()), time.perf_counter() - started, tuple(results))


def _parser() -> argparse.ArgumentParser:
    parser = cli_errors.ArgumentParser(prog="python -m sim.envs.evaluate",
                                     description=__doc__.split("\n\n")[0],
                                     epilog=__doc__.split("\n\n", 1)[1],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("task", choices=sorted(ENV_IDS))
    parser.add_argument("--policy", default="deduced",
                        help=f"{', '.join(POLICIES)} or module:function (default deduced)")
    parser.add_argument("--count", type=cli_errors.positive_int, default=None,
                        help=f"first N seeds of the table (default all {TABLE_SIZE})")
    add_variant_arguments(parser)
    parser.add_argument("--max-steps", type=cli_errors.positive_int, default=None,
                        help="end episodes after this many steps (e.g. for random)")
    parser.add_argument("--json", type=cli_errors.output_file(".json"), default=None,
                        help="write the report (every episode) here")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Command line entry; exit status 2 with one ``error:`` line on bad input
    (``sim.cli_errors``)."""
    return cli_errors.run(_main, argv)


def _main(argv: Sequence[str]) -> int:
    args = _parser().parse_args(argv)
    report = evaluate(args.task, args.policy, episodes=args.count, cups=args.cups,
                      order=args.order, coffee_task=args.coffee_task, demos=args.demos,
                      demo_seed=args.demo_seed, max_steps=args.max_steps)
    if args.json:
        Path(args.json).write_text(json.dumps(asdict(report), indent=2) + "\n")
    for result in report.results:
        log.info(f"  seed {result.seed}: {'success' if result.success else 'failure'}, "
              f"{result.steps} steps, return {result.episode_return:.3f}, {result.ended}")
    print(report.summary())
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
