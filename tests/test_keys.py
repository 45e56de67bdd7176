"""Tests of deduction.keys: candidates grouped by the path indices their moves see."""

import numpy as np
import pytest

from deduction.keys import end_keys, key_poses, shared_ends, start_keys


def _tables(rng, trainings=2, objects=2, length=6):
    shape = (trainings, objects, length, length)
    first = rng.integers(0, 2, size=shape).astype(np.int32)
    second = rng.integers(0, 2, size=shape).astype(np.int32)
    delicate = rng.random(size=(objects, length, length))
    delicate[rng.random(size=delicate.shape) < 0.3] = np.inf
    delicate[:, np.tril_indices(length, -1)[0], np.tril_indices(length, -1)[1]] = np.inf
    return first, second, delicate


def test_start_keys_group_exactly_the_equal_index_tuples():
    rng = np.random.default_rng(0)
    first, second, delicate = _tables(rng)
    key_of, sample, obj, end, offsets = start_keys(first, second, delicate)
    seen = {}
    for s in range(2):
        for n in range(6):
            for l in range(6):
                if not np.isfinite(delicate[s, n, l]):
                    assert key_of[s, n, l] == -1
                    continue
                key = int(key_of[s, n, l])
                assert (sample[key], obj[key]) == (n, s)
                assert offsets[n] <= key < offsets[n + 1]
                signature = (n, s, tuple(first[:, s, n, l]), tuple(second[:, s, n, l]))
                assert seen.setdefault(signature, key) == key
    assert len(set(seen.values())) == len(seen) == len(sample)


def test_end_keys_are_numbered_by_end_sample():
    rng = np.random.default_rng(1)
    before_last, last, delicate = _tables(rng)
    key_of, sample, obj, start, offsets = end_keys(before_last, last, delicate)
    for key in range(len(sample)):
        l, s, n = sample[key], obj[key], start[key]
        assert key_of[s, n, l] == key and offsets[l] <= key < offsets[l + 1]
    assert np.all(np.diff(sample) >= 0)


def test_key_poses_read_the_path():
    paths = np.arange(2 * 1 * 4 * 7, dtype=float).reshape(2, 1, 4, 7)
    a = np.zeros((2, 1, 3, 3), np.int32)
    b = np.zeros((2, 1, 3, 3), np.int32)
    a[0, 0, 0, 2], b[0, 0, 0, 2] = 1, 3
    a[1, 0, 0, 2], b[1, 0, 0, 2] = 0, 2
    pose, velocity = key_poses(paths, a, b, np.array([0]), np.array([0]), np.array([2]), True)
    np.testing.assert_array_equal(pose[0, 0], paths[0, 0, 1])
    np.testing.assert_array_equal(velocity[0, 1], paths[1, 0, 2] - paths[1, 0, 0])
    pose, velocity = key_poses(paths, a, b, np.array([0]), np.array([0]), np.array([2]), False)
    np.testing.assert_array_equal(pose[0, 0], paths[0, 0, 3])


def test_shared_ends_share_exactly_the_equal_sample_object_and_indices():
    rng = np.random.default_rng(3)
    first, second, delicate = _tables(rng, trainings=3, objects=2, length=8)
    key_of, sample, obj, end, offsets = start_keys(first, second, delicate)
    paths = rng.normal(size=(3, 2, 4, 7))
    pose, velocity = key_poses(paths, first, second, obj, sample, end, True)
    ends, shared_pose, shared_velocity = shared_ends(first, second, obj, sample, end, pose,
                                                     velocity)  # fmt: skip
    assert ends.shape == (len(sample), 3)
    seen = {}
    for key in range(len(sample)):
        for i in range(3):
            u = int(ends[key, i])
            np.testing.assert_array_equal(shared_pose[u], pose[key, i])
            np.testing.assert_array_equal(shared_velocity[u], velocity[key, i])
            s, n, l = obj[key], sample[key], end[key]
            signature = (n, i, s, first[i, s, n, l], second[i, s, n, l])
            assert seen.setdefault(signature, u) == u
    assert len(set(seen.values())) == len(seen) == len(shared_pose)
    assert len(shared_pose) < ends.size  # some ends are shared
    _, first_seen = np.unique(ends.ravel(), return_index=True)
    assert np.all(np.diff(first_seen) > 0)  # numbered in order of first appearance, key major
    backwards = slice(None, None, -1)  # keys not in start_keys' order are refused
    with pytest.raises(ValueError, match="start sample major"):
        shared_ends(first, second, obj[backwards], sample[backwards], end[backwards],
                    pose[backwards], velocity[backwards])


def test_end_keys_are_the_start_keys_of_the_transposed_tables():
    # end keys read the tables in place; numbering them as start keys of the reversed
    # candidates (the transposed copies) must give the very same keys
    rng = np.random.default_rng(5)
    for trainings, objects, length in ((1, 1, 5), (3, 2, 9), (4, 3, 14)):
        before_last, last, delicate = _tables(rng, trainings, objects, length)
        key_of, sample, obj, start, offsets = end_keys(before_last, last, delicate)
        t_key_of, t_sample, t_obj, t_start, t_offsets = start_keys(
            np.ascontiguousarray(before_last.transpose(0, 1, 3, 2)),
            np.ascontiguousarray(last.transpose(0, 1, 3, 2)),
            np.ascontiguousarray(delicate.transpose(0, 2, 1)))
        np.testing.assert_array_equal(key_of, t_key_of.transpose(0, 2, 1))
        for got, want in ((sample, t_sample), (obj, t_obj), (start, t_start),
                          (offsets, t_offsets)):
            np.testing.assert_array_equal(got, want)


def test_key_poses_equal_numpy_gathers_of_every_key():
    rng = np.random.default_rng(7)
    first, second, delicate = _tables(rng, trainings=3, objects=2, length=9)
    first, second = (rng.integers(0, 5, size=first.shape).astype(np.int32) for _ in range(2))
    paths = rng.normal(size=(3, 2, 5, 7))
    key_of, sample, obj, end, offsets = start_keys(first, second, delicate)
    training = np.arange(3)[None, :]
    for at_second in (True, False):
        pose, velocity = key_poses(paths, first, second, obj, sample, end, at_second)
        a = paths[training, obj[:, None], first[:, obj, sample, end].T]
        b = paths[training, obj[:, None], second[:, obj, sample, end].T]
        np.testing.assert_array_equal(pose, a if at_second else b)
        np.testing.assert_array_equal(velocity, b - a)
