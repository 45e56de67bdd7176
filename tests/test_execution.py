"""Executing joint trajectories on the simulated RV-2A: stability, tracking, reports."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim.poses import matrix_to_pose, poses_to_matrices
from sim.robot import execution as ex
from sim.robot.joint_trajectory import JointTrajectory
from sim.robot.resampling import COMMAND_RATE
from sim.robot.rv2a import D6, HOME, forward_kinematics
from sim.robot.trajectory import tool_to_joint_trajectory

_TRACKING_RMS_BOUND_DEG = 0.1  # per joint, on the smooth trajectory below (measured ~0.02-0.05)
_TRACKING_MAX_BOUND_DEG = 0.2  # per joint (measured <= 0.09)


def _smooth_trajectory(
    duration: float = 2.0, rate: float = COMMAND_RATE
) -> JointTrajectory:
    """Out and back between two configurations, rest to rest; peak J6 speed ~175 deg/s."""
    times = np.arange(int(round(duration * rate)) + 1) / rate
    blend = 0.5 - 0.5 * np.cos(2.0 * np.pi * times / duration)
    start = np.deg2rad([-30.0, 10.0, 100.0, 10.0, 60.0, -30.0])
    end = np.deg2rad([40.0, 45.0, 130.0, -40.0, 90.0, 80.0])
    q = start + blend[:, None] * (end - start)
    return JointTrajectory(times=times, q=q, qd=np.gradient(q, times, axis=0))


@pytest.fixture()
def robot() -> tuple[mujoco.MjModel, mujoco.MjData]:
    return ex.load_robot_scene()


def test_robot_scene_compiles_and_holds_home_without_warnings(robot) -> None:
    model, data = robot
    assert model.opt.timestep == pytest.approx(1.0 / 564.0)
    assert ex.substeps_per_command(model, 1.0 / COMMAND_RATE) == 4
    for _ in range(564 * 2):  # 2 s
        mujoco.mj_step(model, data)
    assert all(data.warning[i].number == 0 for i in range(len(data.warning)))
    assert np.isfinite(data.qpos).all()
    np.testing.assert_allclose(data.qpos, HOME, atol=np.deg2rad(0.01))  # gravcomp holds
    assert data.ncon == 0  # the arm at home touches neither the table nor itself


def test_smooth_trajectory_is_tracked_within_the_stated_bound(robot) -> None:
    model, data = robot
    trajectory = _smooth_trajectory()
    result = ex.execute(model, data, trajectory)
    assert result.substeps == 4
    assert np.all(result.tracking_rms_deg < _TRACKING_RMS_BOUND_DEG), result.tracking_rms_deg
    assert np.all(result.tracking_max_deg < _TRACKING_MAX_BOUND_DEG), result.tracking_max_deg
    assert result.speed_violations == ()
    assert result.wall_time > 0.0
    np.testing.assert_allclose(result.times, trajectory.times)
    np.testing.assert_allclose(result.q[0], trajectory.q[0], atol=1e-12)
    for achieved, pose in zip(result.q[::20], result.flange_poses[::20], strict=True):
        np.testing.assert_allclose(
            poses_to_matrices(pose)[0], forward_kinematics(achieved), atol=1e-9
        )
    commanded = np.array([forward_kinematics(q)[:3, 3] for q in trajectory.q])
    assert np.linalg.norm(result.flange_poses[:, :3] - commanded, axis=1).max() < 1e-3  # m


def test_rated_payload_on_the_flange_is_tracked_within_the_stated_bound() -> None:
    # 2 kg (Table 4.2's rated load) 10 cm out from the flange, without gravity compensation:
    # the sag shows on J5 (measured 0.34 deg RMS, 0.48 deg max).
    spec = mujoco.MjSpec.from_file(str(ex.ROBOT_SCENE))
    load = spec.body("link6").add_body(name="load", pos=[0.0, 0.0, D6 + 0.1])
    load.add_geom(
        type=mujoco.mjtGeom.mjGEOM_SPHERE, size=[0.03, 0, 0], mass=2.0, contype=0, conaffinity=0
    )
    model = spec.compile()
    result = ex.execute(model, mujoco.MjData(model), _smooth_trajectory())
    assert np.all(result.tracking_rms_deg < 0.5), result.tracking_rms_deg
    assert np.all(result.tracking_max_deg < 0.7), result.tracking_max_deg


def test_interpolating_the_servo_references_tracks_better_than_holding_them(robot) -> None:
    model, data = robot
    trajectory = _smooth_trajectory()
    held = ex.execute(model, data, trajectory, interpolate=False)
    interpolated = ex.execute(model, data, trajectory)
    assert np.all(interpolated.tracking_rms_deg < held.tracking_rms_deg)


def test_tool_site_pose_is_recorded_and_the_callback_sees_every_command() -> None:
    spec = mujoco.MjSpec.from_file(str(ex.ROBOT_SCENE))
    offset = np.array([0.01, 0.0, 0.12, np.cos(0.2), 0.0, np.sin(0.2), 0.0])
    spec.body("link6").add_site(name="tool_tip", pos=[0.01, 0.0, 0.07 + 0.12], quat=offset[3:])
    model = spec.compile()
    data = mujoco.MjData(model)
    trajectory = _smooth_trajectory(duration=0.5)
    steps: list[int] = []
    result = ex.execute(
        model, data, trajectory, tool_site="tool_tip", callback=lambda k, m, d: steps.append(k)
    )
    assert steps == list(range(1, trajectory.times.size))
    expected = forward_kinematics(result.q[-1]) @ poses_to_matrices(offset)[0]
    np.testing.assert_allclose(poses_to_matrices(result.tool_poses[-1])[0], expected, atol=1e-9)


def test_joint_speed_above_table_4_2_is_reported(robot) -> None:
    model, data = robot
    times = np.arange(142) / COMMAND_RATE
    q = np.tile(HOME, (142, 1))
    q[:, 0] = np.deg2rad(-60.0) + np.deg2rad(120.0) * (
        0.5 - 0.5 * np.cos(np.pi * times)
    )  # peak 188 deg/s
    trajectory = JointTrajectory(times=times, q=q, qd=np.gradient(q, times, axis=0))
    result = ex.execute(model, data, trajectory)
    assert [v.joint for v in result.speed_violations] == [1]
    assert np.rad2deg(result.speed_violations[0].peak_speed) > 160.0


def test_non_finite_state_is_caught_and_the_command_named(robot) -> None:
    model, data = robot

    def poison(step: int, model: mujoco.MjModel, data: mujoco.MjData) -> None:
        if step == 5:
            data.qvel[0] = np.nan

    with pytest.raises(ex.ExecutionError, match="command 6"):
        ex.execute(model, data, _smooth_trajectory(duration=0.5), callback=poison)


def test_timestep_that_does_not_divide_the_command_period_is_refused(robot) -> None:
    model, data = robot
    model.opt.timestep = 0.002
    with pytest.raises(ex.ExecutionError, match="does not divide"):
        ex.execute(model, data, _smooth_trajectory(duration=0.5))


def test_unevenly_spaced_commands_are_refused(robot) -> None:
    model, data = robot
    even = _smooth_trajectory(duration=0.5)
    times = even.times.copy()
    times[10:] += 0.5 / COMMAND_RATE
    uneven = JointTrajectory(times=times, q=even.q, qd=even.qd)
    with pytest.raises(ex.ExecutionError, match="command 10"):
        ex.execute(model, data, uneven)


def test_a_model_without_the_robot_is_refused_with_the_missing_name() -> None:
    model = mujoco.MjModel.from_xml_string(
        "<mujoco><worldbody><geom size='1 1 0.1' type='plane'/></worldbody></mujoco>"
    )
    with pytest.raises(ex.ExecutionError, match="'joint1'"):
        ex.execute(model, mujoco.MjData(model), _smooth_trajectory(duration=0.5))


def test_a_tool_trajectory_runs_end_to_end(robot) -> None:
    model, data = robot
    grasp = np.array([0.0, 0.0, 0.1, 1.0, 0.0, 0.0, 0.0])
    joint_path = _smooth_trajectory(duration=1.0, rate=30.0).q
    tool = np.array(
        [
            matrix_to_pose(forward_kinematics(q) @ poses_to_matrices(grasp)[0])
            for q in joint_path
        ]
    )
    trajectory = tool_to_joint_trajectory(tool, 30.0, grasp, seed=joint_path[0])
    result = ex.execute(model, data, trajectory)
    achieved_tool = [forward_kinematics(q) @ poses_to_matrices(grasp)[0] for q in result.q]
    final_error = np.linalg.norm(achieved_tool[-1][:3, 3] - tool[-1, :3])
    assert final_error < 1e-3  # m: the tool comes to rest where the trajectory ends
