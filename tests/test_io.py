"""Tests of deduction.io: round trips of both layouts and errors naming the file."""

import numpy as np
import pytest

from deduction import (
    Demonstration,
    DemonstrationFileError,
    load_demonstration_csv,
    load_demonstrations,
    load_metadata,
    save_demonstration_csv,
    save_demonstrations,
)


def _demo(rng: np.random.Generator, length: int, labels: bool = True) -> Demonstration:
    poses = np.hstack([rng.normal(size=(length, 3)), rng.normal(size=(length, 4))])
    poses[:, 3:] /= np.linalg.norm(poses[:, 3:], axis=1, keepdims=True)
    objects = {"B": tuple(rng.normal(size=4)), "C": tuple(rng.normal(size=4))}
    names = np.where(np.arange(length) % 3 == 0, "pour:B", "")
    return Demonstration(poses, objects, 30.0, names if labels else None)


def _assert_same(a: Demonstration, b: Demonstration) -> None:
    np.testing.assert_array_equal(a.poses, b.poses)
    assert dict(a.objects) == dict(b.objects)
    assert a.rate == b.rate
    if a.labels is None:
        assert b.labels is None
    else:
        np.testing.assert_array_equal(a.labels, b.labels)


def test_npz_round_trip_keeps_everything(tmp_path):
    rng = np.random.default_rng(0)
    demos = [_demo(rng, 12), _demo(rng, 7)]
    path = save_demonstrations(tmp_path / "set.npz", demos, metadata={"task": "pouring"})
    loaded = load_demonstrations(path)
    assert len(loaded) == 2
    for a, b in zip(demos, loaded, strict=True):
        _assert_same(a, b)
    assert load_metadata(path) == {"task": "pouring"}


def test_npz_without_labels(tmp_path):
    rng = np.random.default_rng(1)
    demos = [_demo(rng, 5, labels=False), _demo(rng, 6)]
    loaded = load_demonstrations(save_demonstrations(tmp_path / "x.npz", demos))
    assert all(d.labels is None for d in loaded)
    assert load_metadata(tmp_path / "x.npz") == {}


def test_csv_round_trip(tmp_path):
    demo = _demo(np.random.default_rng(2), 9)
    path = save_demonstration_csv(tmp_path / "one.csv", demo)
    assert (tmp_path / "one.objects.csv").is_file()
    _assert_same(demo, load_demonstration_csv(path))
    _assert_same(demo, load_demonstrations(path)[0])


def test_save_refuses_mixed_object_names(tmp_path):
    rng = np.random.default_rng(3)
    other = _demo(rng, 5).with_objects({"B": (0, 0, 0, 0)})
    with pytest.raises(DemonstrationFileError, match="demonstration 1"):
        save_demonstrations(tmp_path / "bad.npz", [_demo(rng, 5), other])


def test_missing_array_names_file_and_key(tmp_path):
    path = tmp_path / "broken.npz"
    np.savez(path, format=np.array("tool-handling-demonstrations/1"), rate=np.array(30.0))
    with pytest.raises(DemonstrationFileError, match=r"broken\.npz.*'object_names'"):
        load_demonstrations(path)


def test_inconsistent_lengths_name_the_file(tmp_path):
    rng = np.random.default_rng(4)
    path = save_demonstrations(tmp_path / "set.npz", [_demo(rng, 6)])
    with np.load(path) as data:
        arrays = dict(data)
    arrays["lengths"] = np.array([5])
    np.savez(path, **arrays)
    with pytest.raises(DemonstrationFileError, match=r"set\.npz.*'lengths'"):
        load_demonstrations(path)


def test_bad_sample_in_file_names_demonstration_and_sample(tmp_path):
    rng = np.random.default_rng(5)
    path = save_demonstrations(tmp_path / "set.npz", [_demo(rng, 6), _demo(rng, 6)])
    with np.load(path) as data:
        arrays = dict(data)
    arrays["poses"][8, 3:] = [2.0, 0, 0, 0]
    np.savez(path, **arrays)
    with pytest.raises(DemonstrationFileError, match="demonstration 1: sample 2"):
        load_demonstrations(path)


def test_not_an_npz_file(tmp_path):
    path = tmp_path / "junk.npz"
    path.write_text("hello")
    with pytest.raises(DemonstrationFileError, match="junk.npz"):
        load_demonstrations(path)
    with pytest.raises(DemonstrationFileError, match="no such file"):
        load_demonstrations(tmp_path / "absent.npz")


def test_csv_errors_name_the_file_and_line(tmp_path):
    demo = _demo(np.random.default_rng(6), 6)
    path = save_demonstration_csv(tmp_path / "one.csv", demo)
    lines = path.read_text().splitlines()
    lines[3] = lines[3].replace(lines[3].split(",")[2], "abc", 1)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(DemonstrationFileError, match=r"one\.csv: line 4"):
        load_demonstration_csv(path)
    path.write_text("time,x\n0,1\n")
    with pytest.raises(DemonstrationFileError, match="header"):
        load_demonstration_csv(path)


def test_csv_uneven_sample_times_are_refused(tmp_path):
    demo = _demo(np.random.default_rng(7), 6, labels=False)
    path = save_demonstration_csv(tmp_path / "one.csv", demo)
    lines = path.read_text().splitlines()
    fields = lines[4].split(",")
    fields[0] = "0.2"
    lines[4] = ",".join(fields)
    path.write_text("\n".join(lines) + "\n")
    with pytest.raises(DemonstrationFileError, match="constant rate"):
        load_demonstration_csv(path)


def test_csv_missing_side_file(tmp_path):
    demo = _demo(np.random.default_rng(8), 4)
    path = save_demonstration_csv(tmp_path / "one.csv", demo)
    (tmp_path / "one.objects.csv").unlink()
    with pytest.raises(DemonstrationFileError, match=r"one\.objects\.csv: no such file"):
        load_demonstration_csv(path)
