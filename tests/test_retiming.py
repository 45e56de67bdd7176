"""TOPP-RA retiming of tool trajectories for the RV-2A (sim/robot/retiming.py)."""

from __future__ import annotations

import numpy as np
import pytest

from sim.poses import matrix_to_pose, poses_to_matrices, tilt_angle
from sim.robot.retiming import MAX_JOINT_ACCELERATION, SPEED_MARGIN, retime
from sim.robot.rv2a import MAX_JOINT_SPEED, forward_kinematics

_GRASP = np.array([0.0, 0.02, 0.09, np.cos(np.pi / 6), 0.0, np.sin(np.pi / 6), 0.0])  # assumed


def _tool_poses(duration: float, rate: float = 30.0) -> tuple[np.ndarray, np.ndarray]:
    """Tool poses along a rest-to-rest joint path of ``duration`` s, and that path."""
    t = np.arange(int(round(duration * rate)) + 1) / rate
    blend = 0.5 - 0.5 * np.cos(np.pi * t / duration)
    start = np.deg2rad([-20.0, 10.0, 100.0, 10.0, 60.0, -30.0])
    end = np.deg2rad([25.0, 35.0, 120.0, -20.0, 80.0, 40.0])
    path = start + blend[:, None] * (end - start)
    grasp = poses_to_matrices(_GRASP)[0]
    return np.array([matrix_to_pose(forward_kinematics(q) @ grasp) for q in path]), path


def test_a_slow_trajectory_keeps_its_own_timing() -> None:
    poses, path = _tool_poses(6.0)
    joints = retime(poses, 30.0, _GRASP, seed=path[0])
    assert joints.duration == pytest.approx(6.0, rel=0.03)
    # on time: the joints at a sample's time are that sample's
    for index in (45, 90, 135):
        at = int(round(index / 30.0 * 141.0))
        np.testing.assert_allclose(joints.q[at], path[index], atol=np.deg2rad(1.5))
    np.testing.assert_allclose(joints.qd[[0, -1]], 0.0, atol=1e-6)


def test_a_fast_trajectory_is_slowed_to_the_joint_speeds_and_accelerations() -> None:
    poses, path = _tool_poses(0.3)  # 45 deg of J1 in 0.3 s: far beyond Table 4.2
    joints = retime(poses, 30.0, _GRASP, seed=path[0])
    assert joints.duration > 0.5
    assert np.all(np.abs(joints.qd).max(axis=0) <= MAX_JOINT_SPEED / SPEED_MARGIN * 1.02)
    acceleration = np.abs(np.diff(joints.qd, axis=0) / joints.period).max(axis=0)
    assert np.all(acceleration <= MAX_JOINT_ACCELERATION * 1.15)
    np.testing.assert_allclose(joints.q[0], path[0], atol=1e-6)
    np.testing.assert_allclose(joints.q[-1], path[-1], atol=1e-3)


def test_a_lower_tool_acceleration_bound_takes_longer() -> None:
    poses, path = _tool_poses(1.0)
    free = retime(poses, 30.0, _GRASP, seed=path[0], carry_acceleration=1e3)
    careful = retime(poses, 30.0, _GRASP, seed=path[0], carry_acceleration=0.5)
    assert careful.duration > free.duration * 1.2
    # the tool's acceleration along the careful one (flange origin moves with the tool)
    flange = np.array([forward_kinematics(q)[:3, 3] for q in careful.q])
    accel = np.diff(flange, 2, axis=0) / careful.period**2
    window = 7  # smooth over ~50 ms: the bound holds on the path, not per command
    kernel = np.ones(window) / window
    smoothed = np.stack([np.convolve(accel[:, k], kernel, "valid") for k in range(3)], 1)
    assert np.abs(smoothed).max() < 2.0  # m/s^2: the 0.5 bound is on the tool point


def test_bad_input_is_refused() -> None:
    with pytest.raises(ValueError, match="shape"):
        retime(np.zeros((1, 7)), 30.0, _GRASP)
    poses, _ = _tool_poses(1.0)
    with pytest.raises(ValueError, match="speed_margin"):
        retime(poses, 30.0, _GRASP, speed_margin=0.5)


def test_where_the_tool_is_tipped_past_slow_tilt_the_path_runs_at_a_third_of_its_pace() -> None:
    poses, path = _tool_poses(2.0)
    x, y = poses[:, 4], poses[:, 5]
    tilts = np.arccos(np.clip(1.0 - 2.0 * (x * x + y * y), -1.0, 1.0))
    own = retime(poses, 30.0, _GRASP, seed=path[0], slow_tilt=tilts.max() + 0.01)
    assert own.duration == pytest.approx(2.0, rel=1e-6)  # never tipped that far: as it is
    paced = retime(poses, 30.0, _GRASP, seed=path[0], slow_tilt=tilts.min() - 0.01,
                   slow_pace=3.0)
    assert paced.duration == pytest.approx(6.0, rel=0.03)
    with pytest.raises(ValueError, match="slow_pace"):
        retime(poses, 30.0, _GRASP, slow_pace=0.5)


def test_where_the_tool_is_tipped_past_slow_tilt_its_tilt_turns_at_most_tip_speed() -> None:
    poses, path = _tool_poses(2.0)
    own_rate = np.abs(np.diff(tilt_angle(poses[:, 3:]))).max() * 30.0  # rad/s at its own pace
    assert own_rate > 0.3  # the path does turn the tool's tilt
    everywhere = tilt_angle(poses[:, 3:]).min() - 0.01
    free = retime(poses, 30.0, _GRASP, seed=path[0], slow_tilt=everywhere, slow_pace=1.01,
                  tip_speed=10.0 * own_rate)
    tipped = retime(poses, 30.0, _GRASP, seed=path[0], slow_tilt=everywhere, slow_pace=1.01,
                    tip_speed=0.4 * own_rate)
    assert free.duration == pytest.approx(2.0 * 1.01, rel=0.03)
    assert tipped.duration > free.duration * 1.3  # a cosine profile cut at 40 % of its peak
    grasp = poses_to_matrices(_GRASP)[0]
    tool = np.array([matrix_to_pose(forward_kinematics(q) @ grasp) for q in tipped.q])
    turned = np.abs(np.diff(tilt_angle(tool[:, 3:]))) / tipped.period
    assert turned.max() <= 0.4 * own_rate * 1.05
    with pytest.raises(ValueError, match="tip_speed"):
        retime(poses, 30.0, _GRASP, tip_speed=0.0)
