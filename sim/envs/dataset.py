"""Minari datasets of the ToolHandling environments: the people's episodes, or a policy's.

``python -m sim.envs.dataset pouring --cups 2 --order same --count 18 --seed 0
--name tool-handling/pouring-2-same/people-v0``

Episode ``k`` is ``env.reset(seed=seed + k)``: the environment draws its table, the virtual
person (``sim.envs.rollout.PersonPolicy``) demonstrates on that very table, and the recorded
tool trajectory is executed through ``env.step`` as joint-position actions, so the dataset
holds the observations, actions, rewards, terminations and truncations exactly as the
environment gave them (:class:`EpisodeRecorder`, then ``minari.create_dataset_from_buffers``:
Minari's own ``DataCollector`` needs jax, which nothing else here does). An episode ends on
success (terminated), at ``max_episode_steps`` (truncated), or when the trajectory is played
out and held still (then its last step is marked truncated, as Minari does). A table whose
trajectory the arm cannot follow is skipped and the next seed taken; every episode's seed is
in its Minari metadata (``seed``).
``--policy deduced`` records the deduced policy instead (``deduction.deduce`` on ``--demos``
of the person's demonstrations on tables of their own, ``sim.envs.rollout``).

Every step's info is kept (``episode.infos``: success, time, reward terms, the command, ...;
``sim/envs/dataset_metadata.py``), and the dataset's metadata (``dataset.storage.metadata``)
holds the control rate (``control_rate``, ``frame_skip``; ``--frame-skip K`` records at
141/K Hz), the object names of ``object_poses`` rows, the people's profile, the code's commit
and an absolute permalink, and the authors; ``--image-size 84x84`` adds the camera image to
the observations (Minari stores it JPEG-encoded). The dataset keeps the environment's spec
(id and arguments), so ``minari.load_dataset(name).recover_environment()`` makes the same
environment again. ``python -m sim.envs.export`` writes the same episodes in robomimic's
HDF5 layout.
Datasets go to Minari's data directory: ``$MINARI_DATASETS_PATH``, else ``~/.minari/datasets``.
Needs the ``datasets`` extra (``pip install -e '.[datasets]'``).
"""

from __future__ import annotations

import argparse
import logging
import os
import warnings
from collections.abc import Sequence
from typing import Any

import gymnasium
import numpy as np
from tqdm import tqdm

import sim  # noqa: F401  (registers the environments)
from deduction import console
from sim import cli_errors, extras
from sim.envs import episode_steps
from sim.envs.dataset_metadata import (
    authors,
    code_commit,
    code_permalink,
    dataset_metadata,
    episode_infos,
    homepage,
    requirements,
)
from sim.envs.rollout import (
    ENV_IDS,
    Episode,
    add_variant_arguments,
    make_policy,
    run_episode,
    variant,
)

_TRIES_PER_EPISODE = 3  # seeds tried per recorded episode before giving up

log = logging.getLogger(__name__)


class EpisodeRecorder(gymnasium.Wrapper):
    """Keeps every episode's observations and infos (T + 1), actions, rewards, terminations
    and truncations (T each) as ``env.reset`` and ``env.step`` return them."""

    def __init__(self, env: gymnasium.Env) -> None:
        super().__init__(env)
        self.episodes: list[dict[str, Any]] = []  # finished episodes with at least one step
        self._current: dict[str, Any] | None = None

    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None
              ) -> tuple[Any, dict[str, Any]]:
        self.finish()
        observation, info = self.env.reset(seed=seed, options=options)
        self._current = {"seed": seed, "observations": [observation], "actions": [],
                         "rewards": [], "terminations": [], "truncations": [], "infos": [info]}
        return observation, info

    def step(self, action: Any) -> tuple[Any, float, bool, bool, dict[str, Any]]:
        observation, reward, terminated, truncated, info = self.env.step(action)
        if self._current is None:
            raise gymnasium.error.ResetNeeded("call reset() before step()")
        for key, value in (("observations", observation), ("actions", np.array(action)),
                           ("rewards", float(reward)), ("terminations", bool(terminated)),
                           ("truncations", bool(truncated)), ("infos", info)):
            self._current[key].append(value)
        return observation, reward, terminated, truncated, info

    def finish(self) -> None:
        """Close the current episode; one the policy ended is marked truncated at its last
        step (as ``minari.DataCollector`` does), one without a step is dropped."""
        current, self._current = self._current, None
        if current is None or not current["rewards"]:
            return
        if not current["terminations"][-1]:
            current["truncations"][-1] = True
        self.episodes.append(current)

    def buffers(self) -> list[Any]:
        """The finished episodes as ``minari.data_collector.EpisodeBuffer`` objects."""
        from minari.data_collector import EpisodeBuffer

        self.finish()
        buffers = []
        for index, episode in enumerate(self.episodes):
            observations = episode["observations"]
            if isinstance(observations[0], dict):
                observations = {key: [o[key] for o in observations] for key in observations[0]}
            buffers.append(EpisodeBuffer(
                id=index, seed=episode["seed"], observations=observations,
                actions=episode["actions"], rewards=episode["rewards"],
                terminations=episode["terminations"], truncations=episode["truncations"],
                infos=episode_infos(episode["infos"])))
        return buffers


def default_name(task: str, policy: str, variant_args: dict[str, Any]) -> str:
    """``tool-handling/pouring-2-same/people-v0``, ``tool-handling/coffee-1/deduced-v0``."""
    parts = {"pouring": f"pouring-{variant_args.get('cups')}-{variant_args.get('order')}",
             "coffee": f"coffee-{variant_args.get('coffee_task')}", "jam": "jam"}[task]
    return f"tool-handling/{parts}/{policy}-v0"


def record(task: str, name: str, episodes: int, seed: int, *, policy: str = "people",
           cups: int = 2, order: str = "same", coffee_task: int = 1, demos: int = 4,
           demo_seed: int = 0, frame_skip: int = 1, env_kwargs: dict[str, Any] | None = None,
           progress: bool = True) -> tuple[Any, list[Episode]]:
    """Record ``episodes`` episodes of ``policy`` as the Minari dataset ``name``.

    Parameters
    ----------
    task : str
        "pouring", "coffee" or "jam".
    name : str
        Minari dataset id, ``namespace/dataset-vN`` (must not exist yet).
    episodes, seed : int
        How many episodes; episode seeds count up from ``seed`` (module docstring).
    policy : str
        "people" or "deduced" (``sim.envs.rollout.make_policy``; "random" and
        ``module:function`` work too).
    cups, order, coffee_task : the task variant (``sim.envs.rollout.variant``).
    demos, demo_seed : int
        The deduced policy's training demonstrations.
    frame_skip : int
        141 Hz commands per step (the control rate 141 / frame_skip Hz, in the metadata);
        the episode's time limit keeps its seconds (``sim.envs.episode_steps``).
    env_kwargs : dict, optional
        More environment arguments (e.g. ``granules=False``); they are part of the spec.

    Returns
    -------
    (minari.MinariDataset, list of sim.envs.rollout.Episode)
    """
    extras.require("datasets", "Minari datasets")
    import minari
    from minari.storage import get_dataset_path

    if episodes < 1:
        raise ValueError(f"--count must be at least 1; got {episodes}")
    minari.dataset.minari_dataset.parse_dataset_id(name)  # ValueError on a malformed id
    if os.path.exists(get_dataset_path(name)):
        raise ValueError(f"dataset {name!r} already exists in {get_dataset_path()}; choose "
                         "another name or version, or delete it (minari delete)")
    variant_args = variant(task, cups=cups, order=order, coffee_task=coffee_task)
    env = gymnasium.make(ENV_IDS[task], **variant_args, **(env_kwargs or {}),
                         frame_skip=frame_skip,
                         max_episode_steps=episode_steps(ENV_IDS[task], frame_skip))
    collector = EpisodeRecorder(env)
    chosen = make_policy(policy, collector, task, variant_args, demos=demos,
                         demo_seed=demo_seed)
    recorded: list[Episode] = []
    bar = tqdm(total=episodes, desc=f"{name} episodes",
               disable=not (progress and console.interactive()))
    for episode_seed in range(seed, seed + _TRIES_PER_EPISODE * episodes):
        if len(recorded) == episodes:
            break
        episode = run_episode(collector, chosen, episode_seed)
        if episode.steps == 0:  # the arm cannot follow this table's trajectory: next seed
            log.info("  seed %d skipped: %s", episode_seed, episode.ended)
            continue
        recorded.append(episode)
        bar.update()
        if progress and not console.interactive():
            log.info("%s: episode %d of %d recorded (seed %d)", name, len(recorded), episodes,
                     episode_seed)
    bar.close()
    if len(recorded) < episodes:
        env.close()
        raise RuntimeError(f"only {len(recorded)} of {episodes} episodes were executable in "
                           f"{_TRIES_PER_EPISODE * episodes} seeds from {seed}")
    successes = sum(e.success for e in recorded)
    commit = code_commit()
    names, email = authors()
    with warnings.catch_warnings():
        # Minari warns of a missing author e-mail; the project declares none (dataset_metadata)
        warnings.filterwarnings("ignore", message=".*author_email.*", category=UserWarning)
        dataset = minari.create_dataset_from_buffers(
            dataset_id=name, buffer=collector.buffers(), env=env.spec, eval_env=env.spec,
            algorithm_name=f"{policy} policy", author=names, author_email=email,
            code_permalink=code_permalink(commit, homepage()),
            description=(f"{task} {variant_args}: {episodes} episodes of the {policy} policy "
                         f"at {env.unwrapped.control_rate:g} Hz, reset seeds from {seed} (each "
                         f"episode's seed in its metadata); {successes} succeeded. Made by "
                         "python -m sim.envs.dataset."),
            requirements=requirements())
    dataset.storage.update_metadata(dataset_metadata(env, task, policy, variant_args, commit))
    env.close()
    return dataset, recorded


def _image_size(text: str) -> tuple[int, int]:
    """``"84x84"`` as (width, height) pixels."""
    width, x, height = text.lower().partition("x")
    if not x or not width.isdigit() or not height.isdigit() or min(int(width), int(height)) < 16:
        raise argparse.ArgumentTypeError(f"must be WIDTHxHEIGHT in pixels, each at least 16, "
                                         f"e.g. 84x84; got {text!r}")
    return int(width), int(height)


def _parser() -> argparse.ArgumentParser:
    parser = cli_errors.ArgumentParser(prog="python -m sim.envs.dataset",
                                     description=__doc__.split("\n\n")[0],
                                     epilog=__doc__.split("\n\n", 1)[1],
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("task", choices=sorted(ENV_IDS))
    parser.add_argument("--count", type=cli_errors.positive_int, default=18)
    parser.add_argument("--seed", type=cli_errors.seed, default=0,
                        help="reset seed of the first episode")
    parser.add_argument("--name", default=None,
                        help="Minari dataset id (default tool-handling/<variant>/<policy>-v0)")
    parser.add_argument("--policy", choices=("people", "deduced"), default="people")
    parser.add_argument("--frame-skip", type=cli_errors.positive_int, default=1,
                        help="141 Hz commands per step: the control rate 141/K Hz")
    parser.add_argument("--image-size", type=_image_size, default=None, metavar="WxH",
                        help="also record the camera image observation, e.g. 84x84")
    add_variant_arguments(parser)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Command line entry; exit status 2 with one ``error:`` line on bad input
    (``sim.cli_errors``)."""
    return cli_errors.run(_main, argv, input_errors=(extras.MissingExtraError,))


def _main(argv: Sequence[str]) -> int:
    args = _parser().parse_args(argv)
    extras.require("datasets", "python -m sim.envs.dataset")
    variant_args = variant(args.task, cups=args.cups, order=args.order,
                           coffee_task=args.coffee_task)
    name = args.name or default_name(args.task, args.policy, variant_args)
    dataset, episodes = record(args.task, name, args.count, args.seed,
                               policy=args.policy, cups=args.cups, order=args.order,
                               coffee_task=args.coffee_task, demos=args.demos,
                               demo_seed=args.demo_seed, frame_skip=args.frame_skip,
                               env_kwargs=None if args.image_size is None else
                               {"image_size": args.image_size})
    successes = sum(e.success for e in episodes)
    log.info(f"{name}: {dataset.total_episodes} episodes, {dataset.total_steps} steps, "
          f"{successes}/{len(episodes)} succeeded; in {dataset.storage.data_path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
