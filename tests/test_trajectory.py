"""Tool-to-joint conversion with continuity at 141 Hz and fitting the joint speed limits
(sim/robot/trajectory.py), and the names it re-exports."""

from __future__ import annotations

import numpy as np
import pytest

from sim.poses import matrix_to_pose, poses_to_matrices
from sim.robot.joint_trajectory import JointTrajectory, TrajectoryUnreachableError
from sim.robot.resampling import COMMAND_RATE, resample_poses
from sim.robot.rv2a import HOME, JOINT_LOWER, JOINT_UPPER, MAX_JOINT_SPEED, forward_kinematics
from sim.robot.speed import speed_violations
from sim.robot.trajectory import fit_speed_limits, stretch_to_speed_limits, tool_to_joint_trajectory

_GRASP = np.array([0.0, 0.02, 0.09, np.cos(np.pi / 6), 0.0, np.sin(np.pi / 6), 0.0])  # assumed


def _tool_poses_along(joint_path: np.ndarray, grasp: np.ndarray = _GRASP) -> np.ndarray:
    grasp_matrix = poses_to_matrices(grasp)[0]
    return np.array(
        [matrix_to_pose(forward_kinematics(q) @ grasp_matrix) for q in joint_path]
    )


def _smooth_joint_path(rate: float, duration: float) -> np.ndarray:
    t = np.arange(int(round(duration * rate)) + 1) / rate
    blend = 0.5 - 0.5 * np.cos(np.pi * t / duration)  # rest to rest
    start = np.deg2rad([-20.0, 10.0, 100.0, 10.0, 60.0, -30.0])
    end = np.deg2rad([25.0, 35.0, 120.0, -20.0, 80.0, 40.0])
    return start + blend[:, None] * (end - start)


def test_joint_trajectory_reproduces_the_tool_path_and_stays_continuous() -> None:
    rate = 30.0
    joint_path = _smooth_joint_path(rate, 3.0)
    tool_poses = _tool_poses_along(joint_path)
    result = tool_to_joint_trajectory(tool_poses, rate, _GRASP, seed=joint_path[0])
    times, resampled = resample_poses(tool_poses, rate)
    np.testing.assert_allclose(result.times, times)
    np.testing.assert_allclose(result.q[0], joint_path[0], atol=1e-9)
    np.testing.assert_allclose(result.q[-1], joint_path[-1], atol=1e-9)
    reached = _tool_poses_along(result.q)
    np.testing.assert_allclose(reached[:, :3], resampled[:, :3], atol=1e-9)
    dots = np.abs(np.sum(reached[:, 3:] * resampled[:, 3:], axis=1))
    np.testing.assert_allclose(dots, 1.0, atol=1e-12)
    assert np.abs(np.diff(result.q, axis=0)).max() < np.deg2rad(1.0)  # no branch flips
    assert np.all(result.q >= JOINT_LOWER) and np.all(result.q <= JOINT_UPPER)
    np.testing.assert_allclose(result.qd, np.gradient(result.q, result.times, axis=0))
    assert speed_violations(result) == ()


def test_joint6_keeps_turning_past_180_degrees_instead_of_wrapping() -> None:
    rate = 30.0
    joint_path = np.tile(np.deg2rad([0.0, 20.0, 110.0, 0.0, 60.0, 0.0]), (31, 1))
    joint_path[:, 5] = np.deg2rad(np.linspace(150.0, 195.0, 31))
    tool_poses = _tool_poses_along(joint_path)
    result = tool_to_joint_trajectory(tool_poses, rate, _GRASP, seed=joint_path[0])
    assert np.rad2deg(result.q[-1, 5]) == pytest.approx(195.0, abs=1e-6)
    assert np.all(np.diff(result.q[:, 5]) > 0.0)


def test_passing_through_the_wrist_singularity_keeps_one_branch() -> None:
    rate = 30.0
    joint_path = np.tile(np.deg2rad([10.0, 20.0, 110.0, 30.0, 0.0, -40.0]), (31, 1))
    joint_path[:, 4] = np.deg2rad(np.linspace(20.0, -20.0, 31))  # q5 = 0 at sample 15
    tool_poses = _tool_poses_along(joint_path)
    result = tool_to_joint_trajectory(tool_poses, rate, _GRASP, seed=joint_path[0])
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
    with pytest.raises(TrajectoryUnreachableError, match="out of reach") as caught:
        tool_to_joint_trajectory(tool_poses, rate, _GRASP, seed=joint_path[0])
    failing = caught.value.report.failing_samples
    # Resampled samples interpolated from input samples 9..13 are the affected ones.
    assert failing.min() >= int(np.floor(9 / rate * 141.0))
    assert failing.max() <= int(np.ceil(13 / rate * 141.0))
    assert failing.size > 0


def test_fit_speed_limits_slows_a_too_fast_trajectory_just_enough() -> None:
    rate = 30.0
    joint_path = _smooth_joint_path(rate, 0.3)  # J1 peaks near 236 deg/s, J6 near 367
    tool_poses = _tool_poses_along(joint_path)
    fast = tool_to_joint_trajectory(tool_poses, rate, _GRASP, seed=joint_path[0])
    assert {v.joint for v in speed_violations(fast)} >= {1, 6}
    slowed, factor = fit_speed_limits(tool_poses, rate, _GRASP, seed=joint_path[0], margin=0.9)
    ratio = np.abs(slowed.qd).max(axis=0) / MAX_JOINT_SPEED
    assert np.all(ratio <= 0.9)
    assert ratio.max() > 0.85  # not slowed more than needed
    assert slowed.duration == pytest.approx(fast.duration * factor, abs=1.0 / COMMAND_RATE)
    unchanged, one = fit_speed_limits(tool_poses, rate / 10.0, _GRASP, seed=joint_path[0])
    assert one == 1.0 and speed_violations(unchanged) == ()


def test_takes_the_other_joint6_turn_early_instead_of_jumping_at_its_limit() -> None:
    rate = 30.0
    joint_path = np.tile(np.deg2rad([0.0, 20.0, 110.0, 0.0, 60.0, 0.0]), (7, 1))
    joint_path[:, 5] = np.deg2rad(np.linspace(170.0, 230.0, 7))  # past J6's +200 deg limit
    tool_poses = _tool_poses_along(joint_path)
    result = tool_to_joint_trajectory(tool_poses, rate, _GRASP, seed=HOME)
    assert np.rad2deg(result.q[0, 5]) == pytest.approx(-190.0, abs=1e-6)
    assert np.rad2deg(result.q[-1, 5]) == pytest.approx(-130.0, abs=1.0)  # 1.4 ms before the end
    assert np.all(np.diff(result.q[:, 5]) > 0.0)
    assert speed_violations(result) == ()


def test_fit_speed_limits_refuses_a_branch_jump_that_no_slow_down_removes() -> None:
    rate = 30.0
    joint_path = np.tile(np.deg2rad([0.0, 20.0, 110.0, 0.0, 60.0, 0.0]), (31, 1))
    joint_path[:, 5] = np.deg2rad(np.linspace(-190.0, 230.0, 31))  # 420 deg: J6 spans 400
    tool_poses = _tool_poses_along(joint_path)
    jumping = tool_to_joint_trajectory(tool_poses, rate, _GRASP, seed=joint_path[0])
    assert np.abs(np.diff(jumping.q[:, 5])).max() > np.deg2rad(300.0)  # the other J6 turn
    with pytest.raises(ValueError, match="more than max_slow_down = 20"):
        fit_speed_limits(tool_poses, rate, _GRASP, seed=joint_path[0])
    with pytest.raises(ValueError, match="jump between IK branches"):
        fit_speed_limits(tool_poses, rate, _GRASP, seed=joint_path[0], max_slow_down=1e3)



def _trajectory_with_a_fast_passage() -> JointTrajectory:
    """4 s at 141 Hz, slow everywhere but for a 0.05 s half turn of J4 in the middle (the
    kind of passage near the wrist singularity that a uniform slow-down cannot cover)."""
    period = 1.0 / COMMAND_RATE
    times = np.arange(int(4.0 * COMMAND_RATE) + 1) * period
    q = np.tile(np.deg2rad([0.0, 10.0, 100.0, 0.0, 30.0, 0.0]), (len(times), 1))
    q[:, 0] += np.deg2rad(20.0) * np.sin(np.pi * times / 4.0)  # a slow J1 sweep
    fast = np.clip((times - 2.0) / 0.05, 0.0, 1.0)
    q[:, 3] += np.pi * (0.5 - 0.5 * np.cos(np.pi * fast))  # J4 half turn in 0.05 s
    return JointTrajectory(times=times, q=q, qd=np.gradient(q, times, axis=0))


def test_stretch_leaves_a_trajectory_within_the_limits_as_it_is() -> None:
    trajectory = tool_to_joint_trajectory(
        _tool_poses_along(_smooth_joint_path(30.0, 3.0)), 30.0, _GRASP)
    assert stretch_to_speed_limits(trajectory) is trajectory


def test_stretch_slows_only_the_fast_passage_and_keeps_the_path() -> None:
    trajectory = _trajectory_with_a_fast_passage()
    assert speed_violations(trajectory)  # J4 peaks near 3600 deg/s
    stretched = stretch_to_speed_limits(trajectory)
    assert not speed_violations(stretched)
    assert np.all(np.abs(np.diff(stretched.q, axis=0)) <= MAX_JOINT_SPEED * stretched.period
                  * (1.0 + 1e-9))
    # the half turn takes at least pi / (240 deg/s), plus the braking ramps (time constant
    # 0.02 s on a factor up to ~20); the rest keeps its pace: no uniform slow-down
    added = stretched.duration - trajectory.duration
    assert np.pi / MAX_JOINT_SPEED[3] - 0.05 < added < np.pi / MAX_JOINT_SPEED[3] + 1.0
    np.testing.assert_allclose(stretched.period, trajectory.period)
    # the same path: every stretched command lies on the original joint path, in order
    np.testing.assert_allclose(stretched.q[0], trajectory.q[0])
    np.testing.assert_allclose(stretched.q[-1], trajectory.q[-1])
    assert np.all(np.diff(stretched.q[:, 3]) >= -1e-12)  # J4 still turns one way only
    before = stretched.times < 1.5  # well before the passage and its braking ramp: unchanged
    np.testing.assert_allclose(stretched.q[before], trajectory.q[: before.sum()], atol=1e-12)
    after = stretched.times > stretched.duration - 1.5  # well after it: the same path, later
    shifted = stretched.times[after] - added  # (to within the last command's rounding)
    expected = np.stack([np.interp(shifted, trajectory.times, trajectory.q[:, j])
                         for j in range(6)], axis=1)
    slowest_step = np.abs(np.diff(trajectory.q[:, 0])).max()  # J1's largest step, rad
    np.testing.assert_allclose(stretched.q[after], expected, atol=slowest_step)


def test_stretch_refuses_limits_that_are_not_six_positive_speeds() -> None:
    with pytest.raises(ValueError, match="6 positive joint speeds"):
        stretch_to_speed_limits(_trajectory_with_a_fast_passage(), np.ones(5))
