"""Closed-form inverse kinematics of the RV-2A (sim/robot/inverse_kinematics.py): round trips,
branches, singularities, the joint limit that blocks a pose, and dm_control's numerical IK on
MuJoCo's own model as an independent reference."""

from __future__ import annotations

import numpy as np
import pytest

from sim.poses import matrix_to_pose
from sim.robot import inverse_kinematics as ik
from sim.robot.rv2a import A1, D1, D6, HOME, JOINT_LOWER, JOINT_UPPER, forward_kinematics

_POSITION_TOLERANCE = 1e-3  # m, the brief: at most 1 mm off
_ANGLE_TOLERANCE = np.deg2rad(0.5)  # rad, the brief: at most 0.5 degrees off


def _random_q(rng: np.random.Generator, count: int) -> np.ndarray:
    return rng.uniform(JOINT_LOWER, JOINT_UPPER, size=(count, 6))


def _rotation_angle(a: np.ndarray, b: np.ndarray) -> float:
    cos = (np.trace(a[:3, :3].T @ b[:3, :3]) - 1.0) / 2.0
    return float(np.arccos(np.clip(cos, -1.0, 1.0)))


def test_inverse_kinematics_round_trip_on_random_reachable_poses() -> None:
    rng = np.random.default_rng(2)
    for q in _random_q(rng, 1000):
        target = forward_kinematics(q)
        solution = ik.inverse_kinematics(matrix_to_pose(target), seed=HOME)
        reached = forward_kinematics(solution)
        assert np.linalg.norm(reached[:3, 3] - target[:3, 3]) <= _POSITION_TOLERANCE
        assert _rotation_angle(reached, target) <= _ANGLE_TOLERANCE
        assert np.all(solution >= JOINT_LOWER) and np.all(solution <= JOINT_UPPER)


def test_inverse_kinematics_returns_the_solution_nearest_the_seed() -> None:
    rng = np.random.default_rng(3)
    for q in _random_q(rng, 300):
        seed = q + rng.normal(0.0, 0.02, 6)
        solution = ik.inverse_kinematics(forward_kinematics(q), seed=seed)
        np.testing.assert_allclose(solution, q, atol=1e-7)


def test_other_branches_are_found_and_all_solve_the_pose() -> None:
    rng = np.random.default_rng(4)
    branch_counts = []
    for q in _random_q(rng, 200):
        target = forward_kinematics(q)
        solutions, reason = ik.ik_candidates(target, q)
        assert reason == ""
        assert any(np.allclose(s, q, atol=1e-7) for s in solutions)
        for solution in solutions:
            np.testing.assert_allclose(forward_kinematics(solution), target, atol=1e-9)
        branch_counts.append(len(solutions))
    assert max(branch_counts) >= 2  # the wrist flip (q4 + pi, -q5, q6 + pi) is found


def test_wrist_singularity_keeps_the_seed_joint4() -> None:
    q = np.deg2rad([10.0, 20.0, 100.0, 30.0, 0.0, -20.0])
    seed = np.deg2rad([10.0, 20.0, 100.0, 25.0, 0.0, -15.0])
    solution = ik.inverse_kinematics(forward_kinematics(q), seed=seed)
    np.testing.assert_allclose(
        forward_kinematics(solution), forward_kinematics(q), atol=1e-9
    )
    assert solution[3] == pytest.approx(seed[3])


def test_batch_marks_singular_samples_and_agrees_with_single_pose_ik() -> None:
    rng = np.random.default_rng(9)
    q = _random_q(rng, 40)
    q[::10, 4] = 0.0  # wrist singularity
    flanges = forward_kinematics(q)
    batch = ik.ik_batch(flanges, HOME)
    np.testing.assert_array_equal(batch.singular, np.arange(40) % 10 == 0)
    for index in range(40):
        solutions, reason = ik.ik_candidates(flanges[index], HOME)
        np.testing.assert_allclose(np.array(solutions), batch.q[index][batch.valid[index]])
        assert reason == batch.reasons[index] == ""


def test_pose_far_away_is_reported_out_of_reach() -> None:
    far = np.array([1.5, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0])
    with pytest.raises(ik.UnreachableError, match="out of reach"):
        ik.inverse_kinematics(far)


def test_pose_needing_elbow_beyond_joint3_limit_is_reported() -> None:
    # Wrist centre 12 cm from the shoulder axis, forward and down: the elbow would have to fold
    # to about 182 deg, beyond J3's 170 deg (the nearest the J3 limit allows is 17 cm).
    flange = forward_kinematics(np.deg2rad([0.0, 40.0, 160.0, 0.0, 30.0, 0.0]))
    wrist = np.array(
        [A1 + 0.12 * np.sin(np.pi * 0.75), 0.0, D1 + 0.12 * np.cos(np.pi * 0.75)]
    )
    flange[:3, 3] = wrist + D6 * flange[:3, 2]
    with pytest.raises(ik.UnreachableError, match="joint limit J3"):
        ik.inverse_kinematics(flange)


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
    with pytest.raises(ik.UnreachableError, match=reason):
        ik.inverse_kinematics(flange)


# --- dm_control's numerical IK as an independent reference ---------------------------------
# The targets are the flange site poses MuJoCo computes from assets/rv2a (not the DH chain the
# closed form is derived from); dm_control.utils.inverse_kinematics.qpos_from_site_pose solves
# them by damped Gauss-Newton on MuJoCo's site Jacobian.
_JOINTS = [f"joint{i}" for i in range(1, 7)]
# Measured on the 40 poses below: closed form 4e-16 m off MuJoCo's site, dm_control 4e-13 m
# (after 4-5 iterations), the two joint solutions 5e-12 rad apart.
_SITE_TOLERANCE = 1e-9  # m, and unit-quaternion distance: MJCF and DH agree to 1e-9
_SAME_BRANCH = 1e-8  # rad per joint: the same solution, away from singularities
_START_SPREAD = 0.05  # rad, standard deviation of dm_control's start about the closed form
_MARGIN = 0.15  # rad inside the limits, and |q5| above it (no wrist singularity)


@pytest.fixture(scope="module")
def physics():
    from dm_control import mujoco as dm_mujoco

    from sim.robot.execution import ROBOT_SCENE

    return dm_mujoco.Physics.from_xml_path(str(ROBOT_SCENE))


def _mujoco_flange(physics, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """MuJoCo's flange site position (3,) m and quaternion (4,) at joint angles ``q``."""
    import mujoco

    physics.named.data.qpos[_JOINTS] = q
    mujoco.mj_kinematics(physics.model.ptr, physics.data.ptr)
    quaternion = np.empty(4)
    mujoco.mju_mat2Quat(quaternion, physics.named.data.site_xmat["flange"])
    return physics.named.data.site_xpos["flange"].copy(), quaternion


def _reference_poses(rng: np.random.Generator, count: int) -> np.ndarray:
    """Joint angles away from the limits, the wrist singularity and the J1 axis."""
    q = rng.uniform(JOINT_LOWER + _MARGIN, JOINT_UPPER - _MARGIN, size=(4 * count, 6))
    wrist = forward_kinematics(q)[:, :3, 3] - D6 * forward_kinematics(q)[:, :3, 2]
    keep = (np.abs(q[:, 4]) > _MARGIN) & (np.hypot(wrist[:, 0], wrist[:, 1]) > 0.05)
    return q[keep][:count]


def _quaternion_distance(a: np.ndarray, b: np.ndarray) -> float:
    """Distance of unit quaternions up to sign (about half the angle between them, rad)."""
    return float(min(np.linalg.norm(a - b), np.linalg.norm(a + b)))


def test_closed_form_solutions_reach_mujocos_flange_pose_and_dm_control_agrees(physics) -> None:
    from dm_control.utils.inverse_kinematics import qpos_from_site_pose

    rng = np.random.default_rng(25)
    same_branch = 0
    for q in _reference_poses(rng, 40):
        position, quaternion = _mujoco_flange(physics, q)
        solution = ik.inverse_kinematics(np.r_[position, quaternion], seed=HOME)  # any branch
        reached, reached_quaternion = _mujoco_flange(physics, solution)
        assert np.linalg.norm(reached - position) <= _SITE_TOLERANCE
        assert _quaternion_distance(reached_quaternion, quaternion) <= _SITE_TOLERANCE

        start = solution + rng.normal(0.0, _START_SPREAD, 6)
        physics.named.data.qpos[_JOINTS] = start
        result = qpos_from_site_pose(physics, "flange", target_pos=position,
                                     target_quat=quaternion, joint_names=_JOINTS, tol=1e-12,
                                     max_steps=100)
        assert result.success, f"dm_control's IK did not converge from {start} ({result})"
        numeric, numeric_quaternion = _mujoco_flange(physics, result.qpos[:6])
        assert np.linalg.norm(numeric - position) <= _SITE_TOLERANCE
        assert _quaternion_distance(numeric_quaternion, quaternion) <= _SITE_TOLERANCE
        np.testing.assert_allclose(result.qpos[:6], solution, rtol=0.0, atol=_SAME_BRANCH)
        if np.allclose(solution, q, atol=_SAME_BRANCH):  # HOME's branch is the generator's
            same_branch += 1
    assert 0 < same_branch < 40  # both cases occur: other branches solve the pose too


def test_seeded_near_the_generator_both_solvers_return_its_joints(physics) -> None:
    from dm_control.utils.inverse_kinematics import qpos_from_site_pose

    rng = np.random.default_rng(52)
    for q in _reference_poses(rng, 40):
        position, quaternion = _mujoco_flange(physics, q)
        start = q + rng.normal(0.0, _START_SPREAD, 6)
        closed_form = ik.inverse_kinematics(np.r_[position, quaternion], seed=start)
        physics.named.data.qpos[_JOINTS] = start
        numeric = qpos_from_site_pose(physics, "flange", target_pos=position,
                                      target_quat=quaternion, joint_names=_JOINTS, tol=1e-12,
                                      max_steps=100)
        assert numeric.success
        np.testing.assert_allclose(closed_form, q, rtol=0.0, atol=_SAME_BRANCH)
        np.testing.assert_allclose(numeric.qpos[:6], q, rtol=0.0, atol=_SAME_BRANCH)
