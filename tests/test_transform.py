"""Tests of deduction.transform: the rigid move with an object, and the half-step resampling."""

import numpy as np
import pytest

from deduction.transform import resample_half_steps, training_in_environment, transform_by_object


def _rotation(q):
    w, x, y, z = q
    return np.array(
        [
            [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
            [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
            [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
        ]
    )


def _random_poses(rng, length=6):
    poses = np.hstack([rng.normal(size=(length, 3)), rng.normal(size=(length, 4))])
    poses[:, 3:] /= np.linalg.norm(poses[:, 3:], axis=1, keepdims=True)
    return poses


@pytest.mark.parametrize("seed", range(5))
def test_move_is_rigid_with_the_object(seed):
    rng = np.random.default_rng(seed)
    poses = _random_poses(rng)
    source, target = rng.normal(size=4), rng.normal(size=4)
    moved = transform_by_object(poses, source, target)
    delta = target[3] - source[3]
    c, s = np.cos(delta), np.sin(delta)
    rz = np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])
    np.testing.assert_allclose(moved[:, :3], (poses[:, :3] - source[:3]) @ rz.T + target[:3])
    for before, after in zip(poses[:, 3:], moved[:, 3:], strict=True):
        np.testing.assert_allclose(_rotation(after), rz @ _rotation(before), atol=1e-12)


def test_move_there_and_back_is_identity():
    rng = np.random.default_rng(7)
    poses = _random_poses(rng)
    a, b = rng.normal(size=4), rng.normal(size=4)
    back = transform_by_object(transform_by_object(poses, a, b), b, a)
    np.testing.assert_allclose(back, poses, atol=1e-12)


def test_q_and_minus_q_move_to_the_same_rotation():
    rng = np.random.default_rng(8)
    poses = _random_poses(rng)
    negated = poses.copy()
    negated[:, 3:] *= -1
    a, b = rng.normal(size=4), rng.normal(size=4)
    np.testing.assert_allclose(
        transform_by_object(negated, a, b)[:, 3:], -transform_by_object(poses, a, b)[:, 3:]
    )


def test_resample_half_steps():
    poses = np.arange(21, dtype=float).reshape(3, 7)
    resampled = resample_half_steps(poses)
    assert resampled.shape == (5, 7)
    np.testing.assert_array_equal(resampled[::2], poses)
    np.testing.assert_array_equal(resampled[1], (poses[0] + poses[1]) / 2)


def test_training_flipped_towards_the_validating_start():
    rng = np.random.default_rng(9)
    poses = _random_poses(rng, 4)
    reference = -poses[0, 3:]
    path = training_in_environment(poses, np.zeros(4), np.zeros(4), reference)
    np.testing.assert_allclose(path[::2, 3:], -poses[:, 3:])
    assert path[0, 3:] @ reference > 0
