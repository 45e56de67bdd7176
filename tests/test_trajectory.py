"""Resampling to 141 Hz, tool-to-joint conversion with continuity, joint-speed reports."""

from __future__ import annotations

import numpy as np
import pytest

from sim import kinematics as kin
from sim import trajectory as traj

_GRASP = np.array([0.0, 0.02, 0.09, np.cos(np.pi / 6), 0.0, np.sin(np.pi / 6), 0.0])  # assumed


def _tool_poses_along(joint_path: np.ndarray, grasp: np.ndarray = _GRASP) -> np.ndarray:
    grasp_matrix = kin.poses_to_matrices(grasp)[0]
    return np.array(
        [kin.matrix_to_pose(kin.forward_kinematics(q) @ grasp_matrix) for q in joint_path]
    )


def _smooth_joint_path(rate: float, duration: float) -> np.ndarray:
    t = np.arange(int(round(duration * rate)) + 1) / rate
    blend = 0.5 - 0.5 * np.cos(np.pi * t / duration)  # rest to rest
    start = np.deg2rad([-20.0, 10.0, 100.0, 10.0, 60.0, -30.0])
    end = np.deg2rad([25.0, 35.0, 120.0, -20.0, 80.0, 40.0])
    return start + blend[:, None] * (end - start)


def _z_turn(angle: float) -> np.ndarray:
    return np.array([np.cos(angle / 2), 0.0, 0.0, np.sin(angle / 2)])


def test_resampling_a_linear_ramp_is_exact_and_ends_on_the_last_sample() -> None:
    rate = 30.0
    times_in = np.arange(31) / rate
    poses = np.zeros((31, 7))
    poses[:, 0] = 0.2 + 0.3 * times_in
    poses[:, 2] = 0.1 - 0.05 * times_in
    poses[:, 3:] = _z_turn(0.4)
    times, resampled = traj.resample_poses(poses, rate)
    assert times.size == 142  # 1 s at 141 Hz, both ends included
    assert times[-1] == pytest.approx(1.0)
    np.testing.assert_allclose(np.diff(times), 1.0 / 141.0)
    np.testing.assert_allclose(resampled[:, 0], 0.2 + 0.3 * times, atol=1e-12)
    np.testing.assert_allclose(resampled[:, 2], 0.1 - 0.05 * times, atol=1e-12)
    np.testing.assert_allclose(resampled[:, 3:], np.tile(_z_turn(0.4), (142, 1)), atol=1e-12)


def test_slerp_of_a_constant_rate_turn_is_exact() -> None:
    rate, speed = 30.0, 1.2  # rad/s about +z
    times_in = np.arange(16) / rate
    poses = np.zeros((16, 7))
    poses[:, 3:] = np.array([_z_turn(speed * t) for t in times_in])
    times, resampled = traj.resample_poses(poses, rate)
    expected = np.array([_z_turn(speed * t) for t in times])
    np.testing.assert_allclose(resampled[:, 3:], expected, atol=1e-12)


def test_slerp_takes_the_short_way_between_q_and_minus_q() -> None:
    start = np.tile(_z_turn(0.3), (5, 1))
    result = traj.slerp(start, -start, np.linspace(0.0, 1.0, 5))
    np.testing.assert_allclose(result, start, atol=1e-12)


def test_short_trajectory_ends_one_period_before_an_off_grid_end() -> None:
    poses = np.tile([0.3, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0], (4, 1))  # 0.1 s at 30 Hz
    times, _ = traj.resample_poses(poses, 30.0)
    assert times.size == 15  # floor(0.1 * 141) + 1
    assert 0.1 - 1.0 / 141.0 < times[-1] <= 0.1


def test_joint_trajectory_reproduces_the_tool_path_and_stays_continuous() -> None:
    rate = 30.0
    joint_path = _smooth_joint_path(rate, 3.0)
    tool_poses = _tool_poses_along(joint_path)
    result = traj.tool_to_joint_trajectory(tool_poses, rate, _GRASP, seed=joint_path[0])
    times, resampled = traj.resample_poses(tool_poses, rate)
    np.testing.assert_allclose(result.times, times)
    np.testing.assert_allclose(result.q[0], joint_path[0], atol=1e-9)
    np.testing.assert_allclose(result.q[-1], joint_path[-1], atol=1e-9)
    reached = _tool_poses_along(result.q)
    np.testing.assert_allclose(reached[:, :3], resampled[:, :3], atol=1e-9)
    dots = np.abs(np.sum(reached[:, 3:] * resampled[:, 3:], axis=1))
    np.testing.assert_allclose(dots, 1.0, atol=1e-12)
    assert np.abs(np.diff(result.q, axis=0)).max() < np.deg2rad(1.0)  # no branch flips
    assert np.all(result.q >= kin.JOINT_LOWER) and np.all(result.q <= kin.JOINT_UPPER)
    np.testing.assert_allclose(result.qd, np.gradient(result.q, result.times, axis=0))
    assert traj.speed_violations(result) == ()


def test_joint6_keeps_turning_past_180_degrees_instead_of_wrapping() -> None:
    rate = 30.0
    joint_path = np.tile(np.deg2rad([0.0, 20.0, 110.0, 0.0, 60.0, 0.0]), (31, 1))
    joint_path[:, 5] = np.deg2rad(np.linspace(150.0, 195.0, 31))
    tool_poses = _tool_poses_along(joint_path)
    result = traj.tool_to_joint_trajectory(tool_poses, rate, _GRASP, seed=joint_path[0])
    assert np.rad2deg(result.q[-1, 5]) == pytest.approx(195.0, abs=1e-6)
    assert np.all(np.diff(result.q[:, 5]) > 0.0)


def test_passing_through_the_wrist_singularity_keeps_one_branch() -> None:
    rate = 30.0
    joint_path = np.tile(np.deg2rad([10.0, 20.0, 110.0, 30.0, 0.0, -40.0]), (31, 1))
    joint_path[:, 4] = np.deg2rad(np.linspace(20.0, -20.0, 31))  # q5 = 0 at sample 15
    tool_poses = _tool_poses_along(joint_path)
    result = traj.tool_to_joint_trajectory(tool_poses, rate, _GRASP, seed=joint_path[0])
    # Between the 30 Hz samples the slerped pose is not on the joint-space line, and near q5 = 0
    # that moves J4 a little; a flip of the wrist branch would move it by 180 degrees.
    np.testing.assert_allclose(result.q[:, 3], np.deg2rad(30.0), atol=np.deg2rad(1.0))
    assert np.all(np.diff(result.q[:, 4]) < 0.0)
    np.testing.assert_allclose(result.q[-1], joint_path[-1], atol=1e-9)


def test_unreachable_samples_are_reported_with_their_indices() -> None:
    rate = 30.0
    joint_path = _smooth_joint_path(rate, 1.0)
    tool_poses = _tool_poses_along(joint_path)
    tool_poses[10:13, :3] += [1.0, 0.0, 0.0]  # a metre further than the arm reaches
    with pytest.raises(traj.TrajectoryUnreachableError, match="out of reach") as caught:
        traj.tool_to_joint_trajectory(tool_poses, rate, _GRASP, seed=joint_path[0])
    failing = caught.value.report.failing_samples
    # Resampled samples interpolated from input samples 9..13 are the affected ones.
    assert failing.min() >= int(np.floor(9 / rate * 141.0))
    assert failing.max() <= int(np.ceil(13 / rate * 141.0))
    assert failing.size > 0


def test_fit_speed_limits_slows_a_too_fast_trajectory_just_enough() -> None:
    rate = 30.0
    joint_path = _smooth_joint_path(rate, 0.3)  # J1 peaks near 236 deg/s, J6 near 367
    tool_poses = _tool_poses_along(joint_path)
    fast = traj.tool_to_joint_trajectory(tool_poses, rate, _GRASP, seed=joint_path[0])
    assert {v.joint for v in traj.speed_violations(fast)} >= {1, 6}
    slowed, factor = traj.fit_speed_limits(tool_poses, rate, _GRASP, seed=joint_path[0], margin=0.9)
    ratio = np.abs(slowed.qd).max(axis=0) / kin.MAX_JOINT_SPEED
    assert np.all(ratio <= 0.9)
    assert ratio.max() > 0.85  # not slowed more than needed
    assert slowed.duration == pytest.approx(fast.duration * factor, abs=1.0 / traj.COMMAND_RATE)
    unchanged, one = traj.fit_speed_limits(tool_poses, rate / 10.0, _GRASP, seed=joint_path[0])
    assert one == 1.0 and traj.speed_violations(unchanged) == ()


def test_takes_the_other_joint6_turn_early_instead_of_jumping_at_its_limit() -> None:
    rate = 30.0
    joint_path = np.tile(np.deg2rad([0.0, 20.0, 110.0, 0.0, 60.0, 0.0]), (7, 1))
    joint_path[:, 5] = np.deg2rad(np.linspace(170.0, 230.0, 7))  # past J6's +200 deg limit
    tool_poses = _tool_poses_along(joint_path)
    result = traj.tool_to_joint_trajectory(tool_poses, rate, _GRASP, seed=kin.HOME)
    assert np.rad2deg(result.q[0, 5]) == pytest.approx(-190.0, abs=1e-6)
    assert np.rad2deg(result.q[-1, 5]) == pytest.approx(-130.0, abs=1.0)  # 1.4 ms before the end
    assert np.all(np.diff(result.q[:, 5]) > 0.0)
    assert traj.speed_violations(result) == ()


def test_fit_speed_limits_refuses_a_branch_jump_that_no_slow_down_removes() -> None:
    rate = 30.0
    joint_path = np.tile(np.deg2rad([0.0, 20.0, 110.0, 0.0, 60.0, 0.0]), (31, 1))
    joint_path[:, 5] = np.deg2rad(np.linspace(-190.0, 230.0, 31))  # 420 deg: J6 spans 400
    tool_poses = _tool_poses_along(joint_path)
    jumping = traj.tool_to_joint_trajectory(tool_poses, rate, _GRASP, seed=joint_path[0])
    assert np.abs(np.diff(jumping.q[:, 5])).max() > np.deg2rad(300.0)  # the other J6 turn
    with pytest.raises(ValueError, match="more than max_slow_down = 20"):
        traj.fit_speed_limits(tool_poses, rate, _GRASP, seed=joint_path[0])
    with pytest.raises(ValueError, match="jump between IK branches"):
        traj.fit_speed_limits(tool_poses, rate, _GRASP, seed=joint_path[0], max_slow_down=1e3)


def test_speed_violations_name_the_joint_count_and_peak() -> None:
    qd = np.zeros((50, 6))
    qd[20:23, 1] = np.deg2rad([160.0, 200.0, 155.0])  # J2 limit 150 deg/s
    qd[40, 5] = -np.deg2rad(320.0)  # J6 limit 330 deg/s: fine
    violations = traj.speed_violations(qd)
    assert len(violations) == 1
    assert violations[0].joint == 2
    assert violations[0].samples == 3
    assert violations[0].first_sample == 20
    assert violations[0].peak_speed == pytest.approx(np.deg2rad(200.0))
    assert "J2" in str(violations[0])


def test_joint_trajectory_refuses_bad_values() -> None:
    times = np.arange(5) / 141.0
    with pytest.raises(ValueError, match="shape"):
        traj.JointTrajectory(times=times, q=np.zeros((5, 5)), qd=np.zeros((5, 6)))
    q = np.zeros((5, 6))
    q[3, 2] = np.inf
    with pytest.raises(ValueError, match="sample 3"):
        traj.JointTrajectory(times=times, q=q, qd=np.zeros((5, 6)))
    with pytest.raises(ValueError, match="increase"):
        traj.JointTrajectory(times=times[::-1], q=np.zeros((5, 6)), qd=np.zeros((5, 6)))
    frozen = traj.JointTrajectory(times=times, q=np.zeros((5, 6)), qd=np.zeros((5, 6)))
    with pytest.raises(ValueError):
        frozen.q[0, 0] = 1.0
