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


def test_every_step_has_its_info_and_the_metadata_names_rate_objects_people(recorded,
                                                                            monkeypatch) -> None:
    folder, _, episodes = recorded
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(folder))
    loaded = minari.load_dataset(NAME)
    for episode, stored in zip(episodes, loaded.iterate_episodes(), strict=True):
        infos = stored.infos
        assert infos["success"].shape == (episode.steps + 1,)
        assert bool(infos["success"][-1]) == episode.success and not infos["success"][0]
        np.testing.assert_allclose(np.diff(infos["time"]), 1 / 141, rtol=1e-9)
        assert infos["command"].shape == (episode.steps + 1, 6)
        assert set(infos["reward_terms"]) == {"dipped", "spread", "success"}
        summed = sum(infos["reward_terms"][t][1:] for t in infos["reward_terms"])
        np.testing.assert_allclose(summed, stored.rewards, atol=1e-12)
    metadata = loaded.storage.metadata
    assert metadata["control_rate"] == 141.0 and metadata["frame_skip"] == 1
    assert metadata["object_names"] == ["jar", "toast"]
    assert metadata["people_profile"] == "tidy" and metadata["policy"] == "people"
    assert metadata["code_permalink"].startswith(("https://", "file:///"))
    assert metadata["author"] and "(none)" not in str(metadata.get("author_email"))


def test_a_dataset_at_a_lower_control_rate(recorded, tmp_path, monkeypatch) -> None:
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path))
    dataset, episodes = datasets.record("jam", "tool-handling/jam/people-fs5-v0", 1, 5,
                                        frame_skip=5, progress=False)
    metadata = dataset.storage.metadata
    assert metadata["frame_skip"] == 5 and metadata["control_rate"] == pytest.approx(28.2)
    stored = next(iter(dataset.iterate_episodes()))
    np.testing.assert_allclose(np.diff(stored.infos["time"])[:-1], 5 / 141, rtol=1e-9)
    # the person's trajectory takes the same seconds at 28.2 Hz as at 141 Hz (within a step)
    at_141 = recorded[2][0]
    assert episodes[0].seed == at_141.seed and episodes[0].success == at_141.success
    assert abs(episodes[0].steps * 5 - at_141.steps) <= 5


def test_the_permalink_follows_a_declared_homepage() -> None:
    from sim.envs.dataset_metadata import code_permalink

    assert code_permalink("abc123", "https://github.com/owner/repo") == \
        "https://github.com/owner/repo/blob/abc123/sim/envs/dataset.py"
    assert code_permalink("abc123", "https://example.org/project") == \
        "https://example.org/project"
    local = code_permalink("abc123", None)
    assert local.startswith("file:///") and local.endswith("sim/envs/dataset.py#commit=abc123")


def test_camera_images_are_recorded_and_exported(tmp_path, monkeypatch) -> None:
    from sim.envs import export

    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path / "minari"))
    name = "tool-handling/jam/people-images-v0"
    assert datasets.main(["jam", "--count", "1", "--seed", "5", "--frame-skip", "5",
                          "--image-size", "64x48", "--name", name]) == 0
    loaded = minari.load_dataset(name)
    stored = next(iter(loaded.iterate_episodes()))
    images = stored.observations["image"]
    assert images.shape == (len(stored.actions) + 1, 48, 64, 3) and images.dtype == np.uint8
    assert images.std() > 5.0  # a scene, not a blank frame
    path = export.to_robomimic(loaded, tmp_path / "images.hdf5")
    import h5py

    with h5py.File(path, "r") as file:
        assert file["data/demo_0/obs/image"].shape == (len(stored.actions), 48, 64, 3)
    assert export.obs_specs(["joint_pos", "image"]) == {
        "obs": {"low_dim": ["joint_pos"], "rgb": ["image"]}}
