"""The robomimic export (sim/envs/export.py): a Minari dataset written in robomimic's HDF5
layout loads back through robomimic's own SequenceDataset with the same steps."""

from __future__ import annotations

import json

import numpy as np
import pytest

minari = pytest.importorskip("minari", reason="the 'datasets' extra (minari) is not installed")
h5py = pytest.importorskip("h5py", reason="the 'datasets' extra (h5py) is not installed")

from sim.envs import dataset as datasets  # noqa: E402
from sim.envs import export  # noqa: E402

NAME = "tool-handling/jam/people-export-v0"


@pytest.fixture(scope="module")
def exported(tmp_path_factory: pytest.TempPathFactory):
    folder = tmp_path_factory.mktemp("export")
    with pytest.MonkeyPatch.context() as patch:
        patch.setenv("MINARI_DATASETS_PATH", str(folder / "minari"))
        dataset, _ = datasets.record("jam", NAME, 3, 5, progress=False)
        path = export.to_robomimic(dataset, folder / "jam.hdf5", valid=0.34)
        yield dataset, path


def test_the_file_has_robomimics_layout(exported) -> None:
    dataset, path = exported
    with h5py.File(path, "r") as file:
        data = file["data"]
        assert data.attrs["total"] == dataset.total_steps
        env_args = json.loads(data.attrs["env_args"])
        assert env_args["env_name"] == "ToolHandling/FruitJam-v2" and env_args["type"] == 2
        assert sorted(data) == ["demo_0", "demo_1", "demo_2"]
        demo = data["demo_0"]
        steps = int(demo.attrs["num_samples"])
        assert demo["actions"].shape == (steps, 6)
        assert demo["obs/object_poses"].shape == (steps, 8)  # jar and toast, x y z yaw each
        assert demo["dones"][-1] == 1 and not demo["dones"][:-1].any()
        assert [n.decode() for n in file["mask/valid"]] == ["demo_2"]
        assert [n.decode() for n in file["mask/train"]] == ["demo_0", "demo_1"]
        stored = json.loads(data.attrs["tool_handling_metadata"])
        assert stored["object_names"] == ["jar", "toast"] and stored["control_rate"] == 141.0


def test_robomimic_loads_the_same_steps_back(exported) -> None:
    pytest.importorskip("torch", reason="robomimic's loader needs torch: the 'robomimic' extra")
    pytest.importorskip("robomimic", reason="the 'robomimic' extra is not installed")
    # robomimic.utils.file_utils would import its models (torchvision); the loader does not
    import robomimic.utils.obs_utils as obs_utils
    from robomimic.utils.dataset import SequenceDataset

    dataset, path = exported
    keys = list(export.LOW_DIM_KEYS)
    obs_utils.initialize_obs_utils_with_obs_specs(export.obs_specs(keys))
    loaded = SequenceDataset(hdf5_path=str(path), obs_keys=keys,
                             dataset_keys=("actions", "rewards", "dones", "success"),
                             hdf5_cache_mode="all", hdf5_use_swmr=False)
    assert len(loaded) == dataset.total_steps and loaded.n_demos == 3
    episodes = list(dataset.iterate_episodes())
    start = 0
    for episode in episodes:
        for step in (0, len(episode.actions) // 2, len(episode.actions) - 1):
            item = loaded[start + step]
            np.testing.assert_allclose(item["actions"][0], episode.actions[step], atol=1e-12)
            np.testing.assert_allclose(item["rewards"][0], episode.rewards[step], atol=1e-12)
            for key in keys:
                expected = np.asarray(episode.observations[key][step]).ravel()
                np.testing.assert_allclose(item["obs"][key][0], expected, atol=1e-12,
                                           err_msg=key)
            assert bool(item["success"][0]) == bool(episode.infos["success"][step + 1])
        start += len(episode.actions)
    assert bool(loaded[start - 1]["dones"][0])
    train = SequenceDataset(hdf5_path=str(path), obs_keys=keys, dataset_keys=("actions",),
                            hdf5_cache_mode=None, hdf5_use_swmr=False,
                            filter_by_attribute="train")
    assert train.demos == ["demo_0", "demo_1"]
    assert len(train) == sum(len(e.actions) for e in episodes[:2])


def test_the_command_line_refuses_a_missing_dataset_in_one_line(tmp_path, monkeypatch,
                                                               capsys) -> None:
    monkeypatch.setenv("MINARI_DATASETS_PATH", str(tmp_path))
    assert export.main(["tool-handling/none/people-v0", str(tmp_path / "x.hdf5")]) == 2
    err = capsys.readouterr().err
    assert err.startswith("error: tool-handling/none/people-v0") and err.count("\n") == 1
    assert export.main(["tool-handling/none/people-v0", str(tmp_path / "x.txt")]) == 2
    assert "must end in .hdf5" in capsys.readouterr().err
