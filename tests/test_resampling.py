"""Resampling pose trajectories to 141 Hz (sim/robot/resampling.py)."""

from __future__ import annotations

import numpy as np
import pytest

from sim.robot.resampling import resample_poses


def _z_turn(angle: float) -> np.ndarray:
    return np.array([np.cos(angle / 2), 0.0, 0.0, np.sin(angle / 2)])


def test_resampling_a_linear_ramp_is_exact_and_ends_on_the_last_sample() -> None:
    rate = 30.0
    times_in = np.arange(31) / rate
    poses = np.zeros((31, 7))
    poses[:, 0] = 0.2 + 0.3 * times_in
    poses[:, 2] = 0.1 - 0.05 * times_in
    poses[:, 3:] = _z_turn(0.4)
    times, resampled = resample_poses(poses, rate)
    assert times.size == 142  # 1 s at 141 Hz, both ends included
    assert times[-1] == pytest.approx(1.0)
    np.testing.assert_allclose(np.diff(times), 1.0 / 141.0)
    np.testing.assert_allclose(resampled[:, 0], 0.2 + 0.3 * times, atol=1e-12)
    np.testing.assert_allclose(resampled[:, 2], 0.1 - 0.05 * times, atol=1e-12)
    np.testing.assert_allclose(resampled[:, 3:], np.tile(_z_turn(0.4), (142, 1)), atol=1e-12)


def test_short_trajectory_ends_one_period_before_an_off_grid_end() -> None:
    poses = np.tile([0.3, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0], (4, 1))  # 0.1 s at 30 Hz
    times, _ = resample_poses(poses, 30.0)
    assert times.size == 15  # floor(0.1 * 141) + 1
    assert 0.1 - 1.0 / 141.0 < times[-1] <= 0.1


def test_slerp_of_a_constant_rate_turn_is_exact() -> None:
    rate, speed = 30.0, 1.2  # rad/s about +z
    times_in = np.arange(16) / rate
    poses = np.zeros((16, 7))
    poses[:, 3:] = np.array([_z_turn(speed * t) for t in times_in])
    times, resampled = resample_poses(poses, rate)
    expected = np.array([_z_turn(speed * t) for t in times])
    np.testing.assert_allclose(resampled[:, 3:], expected, atol=1e-12)
