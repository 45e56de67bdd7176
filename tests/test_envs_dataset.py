"""Tests of the Minari datasets (sim/envs/dataset.py): a small dataset round-trips."""

from __future__ import annotations

from pathlib import Path

import gymnasium
import numpy as np
import pytest

minari = pytest.importorskip("minari", reason="the 'datasets' extra (minari) is not installed")

from sim.envs import FRUIT_JAM_ID  # noqa: E402
from sim.envs import dataset as datasets  # noqa: E402
from sim.envs.rollout import PersonPolicy, run_episode  # noqa: E402

NAME = "tool-handling/jam/people-v0"


@pytest.fixture(scope="module")
def recorded(tmp_path_factory: pytest.TempPathFactory):
    folder = tmp_path_factory.mktemp("minari")
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("MINARI_DATASETS_PATH", str(folder))
        dataset, episodes = datasets.record("jam", NAME, 2, 5, progress=False)
        yield folder, dataset, episodes


def test_the_dataset_loads_back_with_its_episodes_and_environment(recorded, monkeypatch) -> None:
    folder, _, episodes = recorded
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(folder))
    assert (folder / "tool-handling" / "jam" / "people-v0").is_dir()
    loaded = minari.load_dataset(NAME)
    assert loaded.total_episodes == 2
    assert loaded.total_steps == sum(e.steps for e in episodes)
    env = loaded.recover_environment()
    assert env.spec.id == FRUIT_JAM_ID
    assert type(env.unwrapped).__name__ == "FruitJamEnv"
    env.close()
    seeds = [m["seed"] for m in loaded.storage.get_episode_metadata(range(2))]
    assert seeds == [e.seed for e in episodes]
    for episode, stored in zip(episodes, loaded.iterate_episodes(), strict=True):
        assert len(stored.actions) == episode.steps
        assert stored.observations["joint_pos"].shape == (episode.steps + 1, 6)
        assert bool(stored.terminations[-1]) == (episode.ended == "terminated")
        assert bool(stored.terminations[-1] or stored.truncations[-1])
        assert stored.rewards.sum() == pytest.approx(episode.episode_return)


def test_observations_equal_a_fresh_rollout_of_the_same_seed(recorded, monkeypatch) -> None:
    folder, _, episodes = recorded
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(folder))
    stored = next(iter(minari.load_dataset(NAME).iterate_episodes()))
    env = datasets.EpisodeRecorder(gymnasium.make(FRUIT_JAM_ID))
    episode = run_episode(env, PersonPolicy(env, "jam", {}), episodes[0].seed)
    env.finish()
    fresh = env.episodes[0]
    assert episode.steps == len(stored.actions)
    for key, values in stored.observations.items():
        assert np.array_equal(np.stack([o[key] for o in fresh["observations"]]), values), key
    assert np.array_equal(np.stack(fresh["actions"]), stored.actions)
    assert np.array_equal(fresh["rewards"], stored.rewards)
    env.close()


def test_an_existing_or_malformed_name_is_refused_before_any_work(recorded, monkeypatch,
                                                                  capsys) -> None:
    folder = recorded[0]
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(folder))
    assert datasets.main(["jam", "--count", "1", "--name", NAME]) == 2
    assert "already exists" in capsys.readouterr().err
    assert datasets.main(["jam", "--count", "1", "--name", "no version!"]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: ") and err.count("\n") == 1
    assert datasets.main(["jam", "--count", "0", "--name", "x/y-v0"]) == 2


def test_default_names_say_the_variant_and_policy() -> None:
    assert datasets.default_name("pouring", "people", {"cups": 2, "order": "same"}) == \
        "tool-handling/pouring-2-same/people-v0"
    assert datasets.default_name("coffee", "deduced", {"coffee_task": 1}) == \
        "tool-handling/coffee-1/deduced-v0"


def test_the_recorder_marks_a_policy_ended_episode_truncated(tmp_path: Path) -> None:
    env = datasets.EpisodeRecorder(gymnasium.make(FRUIT_JAM_ID))
    observation, _ = env.reset(seed=0)
    for _ in range(3):
        observation, *_ = env.step(observation["joint_pos"])
    env.reset(seed=1)  # nothing stepped in this one: dropped
    buffers = env.buffers()
    env.close()
    assert len(buffers) == 1 and buffers[0].seed == 0
    assert buffers[0].truncations == [False, False, True]
    assert len(buffers[0].observations["joint_pos"]) == 4


def test_without_the_datasets_extra_one_line_naming_it(capsys, monkeypatch) -> None:
    from hidden_imports import hide

    from sim.envs import dataset

    hide(monkeypatch, "minari")
    assert dataset.main(["jam", "--count", "1"]) == 2
    line = capsys.readouterr().err.strip()
    assert line.startswith("error: python -m sim.envs.dataset") and "'datasets' extra" in line
