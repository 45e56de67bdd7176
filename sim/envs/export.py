"""The episodes of a Minari dataset in robomimic's HDF5 layout, for robomimic's trainers.

``python -m sim.envs.export tool-handling/jam/people-v0 jam.hdf5 [--valid 0.1]``

robomimic (``robomimic.utils.dataset.SequenceDataset``) reads one HDF5 file::

    data                      attrs total (steps), env_args (JSON: env_name, type 2 = gym,
                              env_kwargs), and this project's dataset metadata as JSON
      demo_<k>                attrs num_samples (N), seed
        actions   (N, 6)      the environment's actions
        rewards   (N,)        dones (N,) 1 on the last step (terminated or truncated)
        success   (N,)        time (N,) s: the step's info (Minari's infos[1:])
        obs/<key>             the observation before each action (Minari's observations[:-1])
        next_obs/<key>        the observation after it (observations[1:])
    mask/train, mask/valid    demo names (bytes): the last ``valid`` share of the episodes

Observation keys are the environment's: ``joint_pos`` (6), ``joint_vel`` (6), ``tool_pose``
(7), ``object_poses`` flattened to (4 S,) rows of x, y, z, yaw of the objects the metadata's
``object_names`` list, ``progress``; an ``image`` observation stays (H, W, 3) uint8, robomimic's
``rgb`` layout. MuJoCo ``states`` are not kept (a new table is composed at every reset, so a
flat state has no fixed meaning): robomimic trains without them, it cannot replay them.

Writing needs only h5py (the ``datasets`` extra); reading back through robomimic needs the
``robomimic`` extra (robomimic and torch).
"""

from __future__ import annotations

import argparse
import json
import logging
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from sim import cli_errors, extras

GYM_ENV_TYPE = 2  # robomimic.envs.env_base.EnvType.GYM_TYPE
LOW_DIM_KEYS = ("joint_pos", "joint_vel", "tool_pose", "object_poses", "progress")
IMAGE_KEYS = ("image",)

log = logging.getLogger(__name__)


def obs_specs(observation_keys: Sequence[str]) -> dict[str, dict[str, list[str]]]:
    """robomimic's observation modalities of the exported keys
    (``robomimic.utils.obs_utils.initialize_obs_utils_with_obs_specs``)."""
    return {"obs": {"low_dim": [k for k in observation_keys if k in LOW_DIM_KEYS],
                    "rgb": [k for k in observation_keys if k in IMAGE_KEYS]}}


def _rows(values: np.ndarray) -> np.ndarray:
    """Per-step arrays: images kept, everything else flattened to (T, D)."""
    values = np.asarray(values)
    if values.dtype == np.uint8:
        return values
    return values.reshape(len(values), -1)


def to_robomimic(dataset: Any, path: str | Path, valid: float = 0.1) -> Path:
    """Write the episodes of the Minari ``dataset`` to ``path`` in robomimic's layout.

    Parameters
    ----------
    dataset : minari.MinariDataset
        A dataset of ``python -m sim.envs.dataset`` (Dict observations, infos with
        ``success`` and ``time``).
    path : str or Path
        The ``.hdf5`` file to write (replaced if it exists).
    valid : float
        Share of the episodes (the last ones, at least one when there are two or more) in
        ``mask/valid``; the others are ``mask/train``.

    Returns
    -------
    Path
        ``path``.
    """
    import h5py

    if not 0.0 <= valid < 1.0:
        raise ValueError(f"valid must be a share in [0, 1); got {valid}")
    path = Path(path)
    metadata = dict(dataset.storage.metadata)
    spec = dataset.spec.env_spec
    env_args = {"env_name": spec.id, "type": GYM_ENV_TYPE, "env_kwargs": dict(spec.kwargs)}
    path.parent.mkdir(parents=True, exist_ok=True)
    names: list[str] = []
    total = 0
    with h5py.File(path, "w") as file:
        data = file.create_group("data")
        for index, episode in enumerate(dataset.iterate_episodes()):
            steps = len(episode.actions)
            if episode.infos is None or "success" not in episode.infos:
                raise ValueError(f"episode {episode.id} of {dataset.spec.dataset_id} has no "
                                 "per-step infos; record it with python -m sim.envs.dataset")
            demo = data.create_group(f"demo_{index}")
            demo.attrs["num_samples"] = steps
            seed = dataset.storage.get_episode_metadata([episode.id])
            demo.attrs["seed"] = int(next(iter(seed)).get("seed", -1))
            demo.create_dataset("actions", data=np.asarray(episode.actions, dtype=np.float64))
            demo.create_dataset("rewards", data=np.asarray(episode.rewards, dtype=np.float64))
            dones = np.logical_or(episode.terminations, episode.truncations).astype(np.int64)
            demo.create_dataset("dones", data=dones)
            demo.create_dataset("success", data=np.asarray(episode.infos["success"][1:],
                                                           dtype=np.int64))
            demo.create_dataset("time", data=np.asarray(episode.infos["time"][1:]))
            for key, values in episode.observations.items():
                rows = _rows(values)
                demo.create_dataset(f"obs/{key}", data=rows[:-1])
                demo.create_dataset(f"next_obs/{key}", data=rows[1:])
            names.append(f"demo_{index}")
            total += steps
        data.attrs["total"] = total
        data.attrs["env_args"] = json.dumps(env_args)
        data.attrs["tool_handling_metadata"] = json.dumps(metadata, default=str)
        count = int(round(valid * len(names)))
        if valid > 0 and len(names) >= 2:
            count = min(max(count, 1), len(names) - 1)
        split = len(names) - count
        file.create_dataset("mask/train", data=np.array(names[:split], dtype="S"))
        file.create_dataset("mask/valid", data=np.array(names[split:], dtype="S"))
    return path


def _parser() -> argparse.ArgumentParser:
    parser = cli_errors.ArgumentParser(prog="python -m sim.envs.export",
                                       description=__doc__.split("\n\n")[0],
                                       epilog=__doc__.split("\n\n", 1)[1],
                                       formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("name", help="Minari dataset id (python -m sim.envs.dataset)")
    parser.add_argument("out", type=Path, help="the robomimic .hdf5 file to write")
    parser.add_argument("--valid", type=float, default=0.1,
                        help="share of episodes in mask/valid (default %(default)s)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Command line entry; exit status 2 with one ``error:`` line on bad input."""
    return cli_errors.run(_main, argv, input_errors=(extras.MissingExtraError,))


def _main(argv: Sequence[str]) -> int:
    args = _parser().parse_args(argv)
    extras.require("datasets", "python -m sim.envs.export")
    if args.out.suffix not in (".hdf5", ".h5"):
        cli_errors.fail(f"{args.out}: the robomimic file must end in .hdf5 or .h5")
    import minari

    try:
        dataset = minari.load_dataset(args.name)
    except (FileNotFoundError, ValueError) as error:
        cli_errors.fail(f"{args.name}: {' '.join(str(error).split())}")
    written = to_robomimic(dataset, args.out, args.valid)
    log.info(f"{written}: {dataset.total_episodes} episodes, {dataset.total_steps} steps in "
             "robomimic's layout")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
