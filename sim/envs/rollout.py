"""Policies by name and the episode loop that the datasets and the evaluation share.

The policies (:func:`make_policy`), each played through the environment's ``step`` with
joint-position actions:

- ``people``: the virtual person of ``sim.demonstrators`` demonstrates on the very table the
  episode's ``reset(seed)`` drew (:class:`PersonPolicy`); the recorded tool trajectory is
  played on the robot as ``sim.envs.policies.ToolTrajectoryPolicy`` plays any trajectory.
- ``deduced``: ``deduction.deduce`` on demonstrations of the task, then
  ``sim.envs.policies.DeducedTrajectoryPolicy`` generates for every episode's table.
- ``random``: joint angles drawn uniformly from the action space at every step, from a
  generator seeded by the episode's seed (the joint speed limit still applies).
- ``module:function``: any callable ``function(observation) -> action``; an object with
  ``reset(observation)`` is reset at every episode start and one with a true ``finished``
  ends the episode.

An episode ends when the environment terminates (success) or truncates
(``max_episode_steps``, or ``max_steps`` here), or when the policy is finished.
"""

from __future__ import annotations

import argparse
import importlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import gymnasium
import numpy as np

from deduction import Deduction, Demonstration, deduce
from sim import cli_errors, demonstrators
from sim.envs import COFFEE_ID, FRUIT_JAM_ID, POURING_ID
from sim.envs.policies import DeducedTrajectoryPolicy, ToolTrajectoryPolicy
from sim.robot.joint_trajectory import TrajectoryUnreachableError
from sim.world import props

ENV_IDS = {"pouring": POURING_ID, "coffee": COFFEE_ID, "jam": FRUIT_JAM_ID}
POLICIES = ("people", "deduced", "random")  # or module:function
# Streams of numpy.random.SeedSequence((seed, stream)) so that the person, the random policy
# and the deduction's training demonstrations never share random numbers with reset(seed).
PERSON_STREAM, RANDOM_STREAM, TRAINING_STREAM = 1, 2, 3


def variant(task: str, *, cups: int = 2, order: str = "same", coffee_task: int = 1
            ) -> dict[str, Any]:
    """The environment's keyword arguments of a task variant (``gymnasium.make``)."""
    if task not in ENV_IDS:
        raise ValueError(f"unknown task {task!r}; the tasks are {', '.join(ENV_IDS)}")
    return {"pouring": {"cups": cups, "order": order}, "coffee": {"coffee_task": coffee_task},
            "jam": {}}[task]


def stream(seed: int, which: int) -> np.random.Generator:
    """The generator of stream ``which`` of an episode (or training) ``seed``."""
    return np.random.default_rng(np.random.SeedSequence((int(seed), which)))


def demonstrate_on(task: str, table: demonstrators.Environment, rng: np.random.Generator, *,
                   cups: int = 2, order: str = "same", coffee_task: int = 1) -> Demonstration:
    """The virtual person doing the task variant once on ``table``."""
    if task == "pouring":
        targets = props.TASK_OBJECTS["pouring"][:cups]
        sequence = demonstrators.choose_order(table, targets, order, rng)
        from sim.demonstrators.pouring import pouring_demonstration

        return pouring_demonstration(table, sequence, rng, order == "same")
    if task == "coffee":
        from sim.demonstrators.coffee import coffee_demonstration

        return coffee_demonstration(table, demonstrators.TASK_SCOOPS[coffee_task], rng)
    if task == "jam":
        from sim.demonstrators.jam import jam_demonstration

        return jam_demonstration(table, rng)
    raise ValueError(f"unknown task {task!r}; the tasks are {', '.join(ENV_IDS)}")


class PersonPolicy(ToolTrajectoryPolicy):
    """The virtual person's demonstration on the episode's own table, played on the robot.

    Parameters
    ----------
    env : gymnasium.Env
        The environment (through any wrappers); its ``unwrapped.environment`` is the table
        that ``reset`` drew.
    task : str
        "pouring", "coffee" or "jam".
    variant : Mapping
        The variant's arguments (:func:`variant`): ``cups``, ``order`` or ``coffee_task``.
    """

    def __init__(self, env: gymnasium.Env, task: str, variant: Mapping[str, Any]) -> None:
        super().__init__(task)
        self.env, self.variant = env, dict(variant)
        self.demonstration: Demonstration | None = None
        self._rng: np.random.Generator | None = None

    def seed(self, seed: int) -> None:
        """Seed the person of the next episode (:data:`PERSON_STREAM` of ``seed``)."""
        self._rng = stream(seed, PERSON_STREAM)

    def plan(self, observation: Mapping[str, np.ndarray]) -> np.ndarray:
        if self._rng is None:
            raise RuntimeError("call seed(episode_seed) before every episode")
        table = self.env.unwrapped.environment
        self.demonstration = demonstrate_on(self.task, table, self._rng, **self.variant)
        self.rate = self.demonstration.rate
        return np.array(self.demonstration.poses, dtype=np.float64)  # played as recorded


class RandomPolicy:
    """Joint angles uniform in the action space, from :data:`RANDOM_STREAM` of the seed."""

    finished = False

    def __init__(self, env: gymnasium.Env) -> None:
        self.space = env.action_space
        self._rng = stream(0, RANDOM_STREAM)

    def seed(self, seed: int) -> None:
        self._rng = stream(seed, RANDOM_STREAM)

    def __call__(self, observation: Mapping[str, np.ndarray]) -> np.ndarray:
        return self._rng.uniform(self.space.low, self.space.high)


def training_deduction(task: str, demos: int, seed: int, **variant_args: Any) -> Deduction:
    """``deduction.deduce`` on ``demos`` of the person's demonstrations, each on a fresh table
    drawn from :data:`TRAINING_STREAM` of ``seed`` (not from any episode's table)."""
    if demos < 2:
        raise ValueError(f"the deduction needs at least 2 demonstrations; got {demos}")
    rng = stream(seed, TRAINING_STREAM)
    shown = [demonstrate_on(task, demonstrators.sample_environment(task, rng), rng,
                            **variant_args) for _ in range(demos)]
    return deduce(shown)


def hold_still(observation: Mapping[str, np.ndarray]) -> np.ndarray:
    """A ``module:function`` policy (``sim.envs.rollout:hold_still``): command the joint
    angles the arm has now, (6,) rad; the smallest example of the callable interface."""
    return np.asarray(observation["joint_pos"], dtype=np.float64).copy()


def load_callable(spec: str) -> Callable[..., Any]:
    """``"package.module:function"`` -> the object (one line naming what is missing)."""
    module_name, colon, attribute = spec.partition(":")
    if not colon or not module_name or not attribute:
        raise ValueError(f"policy {spec!r} is none of {', '.join(POLICIES)} nor module:function")
    try:
        module = importlib.import_module(module_name)
    except ImportError as error:
        raise ValueError(f"policy {spec!r}: cannot import {module_name}: {error}") from error
    found: Any = module
    for part in attribute.split("."):
        if not hasattr(found, part):
            raise ValueError(f"policy {spec!r}: {module_name} has no {attribute}")
        found = getattr(found, part)
    if not callable(found):
        raise ValueError(f"policy {spec!r}: {attribute} is not callable")
    return found


def make_policy(name: str, env: gymnasium.Env, task: str, variant_args: Mapping[str, Any], *,
                demos: int = 4, demo_seed: int = 0) -> Any:
    """The policy called ``name`` (module docstring) for ``env``."""
    if name == "people":
        return PersonPolicy(env, task, variant_args)
    if name == "deduced":
        return DeducedTrajectoryPolicy(training_deduction(task, demos, demo_seed,
                                                          **variant_args), task)
    if name == "random":
        return RandomPolicy(env)
    return load_callable(name)


@dataclass(frozen=True)
class Episode:
    """One episode: its seed, outcome, length in steps, return and why it ended."""

    seed: int
    success: bool
    steps: int
    episode_return: float
    ended: str  # "terminated", "truncated", "finished" or "not executable: <why>"


def run_episode(env: gymnasium.Env, policy: Any, seed: int, max_steps: int | None = None
                ) -> Episode:
    """Reset ``env`` with ``seed`` and play ``policy`` until the episode ends (docstring)."""
    if hasattr(policy, "seed"):
        policy.seed(seed)
    if isinstance(policy, ToolTrajectoryPolicy):  # its 141 Hz commands, one step's at a time
        policy.frame_skip = getattr(env.unwrapped, "frame_skip", 1)
    observation, info = env.reset(seed=seed)
    if hasattr(policy, "reset"):
        try:
            policy.reset(observation)
        except TrajectoryUnreachableError as error:
            return Episode(seed, False, 0, 0.0, f"not executable: {str(error).splitlines()[0]}")
    steps, total, ended = 0, 0.0, ""
    while not ended:
        action = np.asarray(policy(observation), dtype=np.float64)
        observation, reward, terminated, truncated, info = env.step(action)
        steps, total = steps + 1, total + float(reward)
        if terminated:
            ended = "terminated"
        elif truncated or (max_steps is not None and steps >= max_steps):
            ended = "truncated"
        elif getattr(policy, "finished", False):
            ended = "finished"
    return Episode(seed, bool(info["success"]), steps, total, ended)


def add_variant_arguments(parser: argparse.ArgumentParser) -> None:
    """The task variant's and the deduced policy's options, as the environment commands
    (``sim.envs.dataset``, ``sim.envs.evaluate``) share them."""
    parser.add_argument("--cups", type=int, default=2, help="pouring: target vessels (1-4)")
    parser.add_argument("--order", choices=("same", "arbitrary"), default="same")
    parser.add_argument("--coffee-task", type=int, choices=(1, 2), default=1)
    parser.add_argument("--demos", type=cli_errors.positive_int, default=4,
                        help="deduced: demonstrations")
    parser.add_argument("--demo-seed", type=cli_errors.seed, default=0, help="deduced: their seed")

