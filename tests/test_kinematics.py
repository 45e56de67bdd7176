"""DH kinematics of the RV-2A against its MJCF model, and IK round trips."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from sim import kinematics as kin

_SCENE = Path(__file__).resolve().parents[1] / "assets" / "rv2a" / "scene_robot.xml"
_POSITION_TOLERANCE = 1e-3  # m, the brief: at most 1 mm off
_ANGLE_TOLERANCE = np.deg2rad(0.5)  # rad, the brief: at most 0.5 degrees off


def _random_q(rng: np.random.Generator, count: int) -> np.ndarray:
    return rng.uniform(kin.JOINT_LOWER, kin.JOINT_UPPER, size=(count, 6))


def _rotation_angle(a: np.ndarray, b: np.ndarray) -> float:
    cos = (np.trace(a[:3, :3].T @ b[:3, :3]) - 1.0) / 2.0
    return float(np.arccos(np.clip(cos, -1.0, 1.0)))


@pytest.fixture(scope="module")
def robot() -> tuple[mujoco.MjModel, mujoco.MjData]:
    model = mujoco.MjModel.from_xml_path(str(_SCENE))
    return model, mujoco.MjData(model)


def test_forward_kinematics_matches_mujoco_flange_site(robot) -> None:
    model, data = robot
    flange = model.site("flange").id
    for q in _random_q(np.random.default_rng(1), 500):
        data.qpos[:6] = q
        mujoco.mj_kinematics(model, data)
        expected = kin.forward_kinematics(q)
        np.testing.assert_allclose(data.site_xpos[flange], expected[:3, 3], rtol=0, atol=1e-9)
        np.testing.assert_allclose(
            data.site_xmat[flange].reshape(3, 3), expected[:3, :3], rtol=0, atol=1e-9
        )


def test_batched_forward_kinematics_equals_one_at_a_time() -> None:
    q = _random_q(np.random.default_rng(8), 50)
    single = np.array([kin.forward_kinematics(x) for x in q])
    np.testing.assert_allclose(kin.forward_kinematics(q), single, rtol=0, atol=1e-15)


def test_mjcf_limits_and_home_match_table_4_2(robot) -> None:
    model, _ = robot
    for i in range(6):
        joint = model.joint(f"joint{i + 1}")
        np.testing.assert_allclose(
            joint.range, [kin.JOINT_LOWER[i], kin.JOINT_UPPER[i]], atol=1e-12
        )
        np.testing.assert_allclose(model.actuator(f"joint{i + 1}").ctrlrange, joint.range)
        np.testing.assert_allclose(
            model.actuator(f"joint{i + 1}_velocity").ctrlrange,
            [-kin.MAX_JOINT_SPEED[i], kin.MAX_JOINT_SPEED[i]],
            atol=1e-12,
        )
    np.testing.assert_allclose(model.key("home").qpos, kin.HOME)


def test_home_flange_points_down_in_front_of_the_base() -> None:
    flange = kin.forward_kinematics(kin.HOME)
    np.testing.assert_allclose(
        flange[:3, 3], [kin.A1 + kin.D4, 0.0, kin.D1 + kin.A2 + kin.A3 - kin.D6], atol=1e-12
    )
    np.testing.assert_allclose(flange[:3, 2], [0.0, 0.0, -1.0], atol=1e-12)


def test_wrist_centre_reach_is_table_4_2s_621_mm() -> None:
    # Independent check of the DH reading: with J3 at its 50 deg limit (arm most stretched) the
    # wrist centre's largest distance from the J1 axis is the 621 mm reach radius of Table 4.2.
    q = np.zeros((20001, 6))
    q[:, 1] = np.linspace(kin.JOINT_LOWER[1], kin.JOINT_UPPER[1], 20001)
    q[:, 2] = kin.JOINT_LOWER[2]
    wrist = kin.arm_points(q)[:, 3]
    assert np.hypot(wrist[:, 0], wrist[:, 1]).max() == pytest.approx(0.621, abs=1e-3)


def test_inverse_kinematics_round_trip_on_random_reachable_poses() -> None:
    rng = np.random.default_rng(2)
    for q in _random_q(rng, 1000):
        target = kin.forward_kinematics(q)
        solution = kin.inverse_kinematics(kin.matrix_to_pose(target), seed=kin.HOME)
        reached = kin.forward_kinematics(solution)
        assert np.linalg.norm(reached[:3, 3] - target[:3, 3]) <= _POSITION_TOLERANCE
        assert _rotation_angle(reached, target) <= _ANGLE_TOLERANCE
        assert np.all(solution >= kin.JOINT_LOWER) and np.all(solution <= kin.JOINT_UPPER)


def test_inverse_kinematics_returns_the_solution_nearest_the_seed() -> None:
    rng = np.random.default_rng(3)
    for q in _random_q(rng, 300):
        seed = q + rng.normal(0.0, 0.02, 6)
        solution = kin.inverse_kinematics(kin.forward_kinematics(q), seed=seed)
        np.testing.assert_allclose(solution, q, atol=1e-7)


def test_other_branches_are_found_and_all_solve_the_pose() -> None:
    rng = np.random.default_rng(4)
    branch_counts = []
    for q in _random_q(rng, 200):
        target = kin.forward_kinematics(q)
        solutions, reason = kin.ik_candidates(target, q)
        assert reason == ""
        assert any(np.allclose(s, q, atol=1e-7) for s in solutions)
        for solution in solutions:
            np.testing.assert_allclose(kin.forward_kinematics(solution), target, atol=1e-9)
        branch_counts.append(len(solutions))
    assert max(branch_counts) >= 2  # the wrist flip (q4 + pi, -q5, q6 + pi) is found


def test_wrist_singularity_keeps_the_seed_joint4() -> None:
    q = np.deg2rad([10.0, 20.0, 100.0, 30.0, 0.0, -20.0])
    seed = np.deg2rad([10.0, 20.0, 100.0, 25.0, 0.0, -15.0])
    solution = kin.inverse_kinematics(kin.forward_kinematics(q), seed=seed)
    np.testing.assert_allclose(
        kin.forward_kinematics(solution), kin.forward_kinematics(q), atol=1e-9
    )
    assert solution[3] == pytest.approx(seed[3])


def test_batch_marks_singular_samples_and_agrees_with_single_pose_ik() -> None:
    rng = np.random.default_rng(9)
    q = _random_q(rng, 40)
    q[::10, 4] = 0.0  # wrist singularity
    flanges = kin.forward_kinematics(q)
    batch = kin.ik_batch(flanges, kin.HOME)
    np.testing.assert_array_equal(batch.singular, np.arange(40) % 10 == 0)
    for index in range(40):
        solutions, reason = kin.ik_candidates(flanges[index], kin.HOME)
        np.testing.assert_allclose(np.array(solutions), batch.q[index][batch.valid[index]])
        assert reason == batch.reasons[index] == ""


def test_pose_far_away_is_reported_out_of_reach() -> None:
    far = np.array([1.5, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0])
    with pytest.raises(kin.UnreachableError, match="out of reach"):
        kin.inverse_kinematics(far)


def test_pose_needing_elbow_beyond_joint3_limit_is_reported() -> None:
    # Wrist centre 12 cm from the shoulder axis, forward and down: the elbow would have to fold
    # to about 182 deg, beyond J3's 170 deg (the nearest the J3 limit allows is 17 cm).
    flange = kin.forward_kinematics(np.deg2rad([0.0, 40.0, 160.0, 0.0, 30.0, 0.0]))
    wrist = np.array(
        [kin.A1 + 0.12 * np.sin(np.pi * 0.75), 0.0, kin.D1 + 0.12 * np.cos(np.pi * 0.75)]
    )
    flange[:3, 3] = wrist + kin.D6 * flange[:3, 2]
    with pytest.raises(kin.UnreachableError, match="joint limit J3"):
        kin.inverse_kinematics(flange)


@pytest.mark.parametrize(
    ("position", "reason"),
    [
        ([-0.3, -0.02, 0.3], "joint limit J1"),  # behind the base: J1 would pass -160 deg
        ([0.3, 0.0, -0.2], "joint limit J2"),  # under the table top: J2 would pass 135 deg
        ([0.05, 0.0, 0.2], "joint limit J3"),  # against the column: the elbow folds too far
    ],
)
def test_the_limit_that_blocks_a_pose_is_named(position: list[float], reason: str) -> None:
    flange = np.eye(4)
    flange[:3, :3] = np.diag([1.0, -1.0, -1.0])  # pointing down
    flange[:3, 3] = position
    with pytest.raises(kin.UnreachableError, match=reason):
        kin.inverse_kinematics(flange)


def test_reachable_reports_each_failing_sample_and_its_reason() -> None:
    rng = np.random.default_rng(5)
    grasp = np.array([0.0, 0.0, 0.1, 1.0, 0.0, 0.0, 0.0])  # tool 10 cm out along the flange
    flange_in_tool = np.linalg.inv(kin.poses_to_matrices(grasp)[0])
    tool_poses = np.array(
        [
            kin.matrix_to_pose(kin.forward_kinematics(q) @ np.linalg.inv(flange_in_tool))
            for q in _random_q(rng, 20)
        ]
    )
    tool_poses[7, :3] = [2.0, 0.0, 0.0]
    report = kin.reachable(tool_poses, grasp)
    assert report.failing_samples.tolist() == [7]
    assert report.reasons[7] == "out of reach"
    assert not report.all_reachable
    assert "sample 7" in report.summary()


def test_tool_to_flange_inverts_the_grasp_offset() -> None:
    rng = np.random.default_rng(6)
    q = _random_q(rng, 1)[0]
    flange = kin.forward_kinematics(q)
    grasp = np.array([0.02, -0.01, 0.12, np.cos(0.3), np.sin(0.3), 0.0, 0.0])
    tool = kin.matrix_to_pose(flange @ kin.poses_to_matrices(grasp)[0])
    np.testing.assert_allclose(kin.tool_to_flange(tool[None], grasp)[0], flange, atol=1e-12)


def test_matrix_to_pose_round_trips_through_quaternions() -> None:
    rng = np.random.default_rng(7)
    quaternions = rng.normal(size=(200, 4))
    quaternions /= np.linalg.norm(quaternions, axis=1, keepdims=True)
    poses = np.concatenate([rng.normal(size=(200, 3)), quaternions], axis=1)
    for pose, matrix in zip(poses, kin.poses_to_matrices(poses), strict=True):
        back = kin.matrix_to_pose(matrix)
        np.testing.assert_allclose(back[:3], pose[:3])
        assert abs(abs(np.dot(back[3:], pose[3:])) - 1.0) < 1e-12  # q and -q: same rotation


def test_bad_poses_are_refused_with_the_sample_named() -> None:
    poses = np.tile([0.3, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0], (4, 1))
    poses[2, 1] = np.nan
    with pytest.raises(ValueError, match="sample 2"):
        kin.reachable(poses, [0, 0, 0, 1, 0, 0, 0])
    with pytest.raises(ValueError, match="shape"):
        kin.reachable(np.zeros((4, 6)), [0, 0, 0, 1, 0, 0, 0])


def test_arm_points_lie_on_the_mjcf_bodies(robot) -> None:
    model, data = robot
    q = _random_q(np.random.default_rng(10), 20)
    points = kin.arm_points(q)
    for joints, expected in zip(q, points, strict=True):
        data.qpos[:6] = joints
        mujoco.mj_kinematics(model, data)
        np.testing.assert_allclose(expected[0], data.xpos[model.body("link2").id], atol=1e-9)
        np.testing.assert_allclose(expected[1], data.xpos[model.body("link3").id], atol=1e-9)
        np.testing.assert_allclose(expected[2], data.xpos[model.body("link4").id], atol=1e-9)
        np.testing.assert_allclose(expected[3], data.xpos[model.body("link5").id], atol=1e-9)
        np.testing.assert_allclose(expected[4], data.site_xpos[model.site("flange").id], atol=1e-9)


def test_table_clearance_rejects_poses_that_put_the_wrist_on_the_table() -> None:
    low_q = np.deg2rad([0.0, 100.0, 120.0, 0.0, 30.0, 0.0])  # wrist centre 3 cm above the table
    low = kin.forward_kinematics(low_q)
    high = kin.forward_kinematics(kin.HOME)
    poses = np.array([kin.matrix_to_pose(low), kin.matrix_to_pose(high)])
    identity = [0, 0, 0, 1, 0, 0, 0]
    wrist_z = kin.arm_points(low_q[None])[0, 3, 2]
    assert wrist_z < kin.ARM_POINT_RADII[3]  # the wrist housing reaches into the table
    assert kin.reachable(poses, identity).all_reachable
    report = kin.reachable(poses, identity, table_clearance=0.01)
    assert report.reachable.tolist() == [False, True]
    assert report.reasons[0] == kin.BELOW_TABLE
