"""DH kinematics of the RV-2A (sim/robot/rv2a.py) against its MJCF model and Table 4.2."""

from __future__ import annotations

from pathlib import Path

import mujoco
import numpy as np
import pytest

from sim.robot import rv2a

_SCENE = Path(__file__).resolve().parents[1] / "assets" / "rv2a" / "scene_robot.xml"


def _random_q(rng: np.random.Generator, count: int) -> np.ndarray:
    return rng.uniform(rv2a.JOINT_LOWER, rv2a.JOINT_UPPER, size=(count, 6))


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
        expected = rv2a.forward_kinematics(q)
        np.testing.assert_allclose(data.site_xpos[flange], expected[:3, 3], rtol=0, atol=1e-9)
        np.testing.assert_allclose(
            data.site_xmat[flange].reshape(3, 3), expected[:3, :3], rtol=0, atol=1e-9
        )


def test_batched_forward_kinematics_equals_one_at_a_time() -> None:
    q = _random_q(np.random.default_rng(8), 50)
    single = np.array([rv2a.forward_kinematics(x) for x in q])
    np.testing.assert_allclose(rv2a.forward_kinematics(q), single, rtol=0, atol=1e-15)


def test_mjcf_limits_and_home_match_table_4_2(robot) -> None:
    model, _ = robot
    for i in range(6):
        joint = model.joint(f"joint{i + 1}")
        np.testing.assert_allclose(
            joint.range, [rv2a.JOINT_LOWER[i], rv2a.JOINT_UPPER[i]], atol=1e-12
        )
        np.testing.assert_allclose(model.actuator(f"joint{i + 1}").ctrlrange, joint.range)
        np.testing.assert_allclose(
            model.actuator(f"joint{i + 1}_velocity").ctrlrange,
            [-rv2a.MAX_JOINT_SPEED[i], rv2a.MAX_JOINT_SPEED[i]],
            atol=1e-12,
        )
    np.testing.assert_allclose(model.key("home").qpos, rv2a.HOME)


def test_home_flange_points_down_in_front_of_the_base() -> None:
    flange = rv2a.forward_kinematics(rv2a.HOME)
    np.testing.assert_allclose(
        flange[:3, 3], [rv2a.A1 + rv2a.D4, 0.0, rv2a.D1 + rv2a.A2 + rv2a.A3 - rv2a.D6], atol=1e-12
    )
    np.testing.assert_allclose(flange[:3, 2], [0.0, 0.0, -1.0], atol=1e-12)


def test_wrist_centre_reach_is_table_4_2s_621_mm() -> None:
    # Independent check of the DH reading: with J3 at its 50 deg limit (arm most stretched) the
    # wrist centre's largest distance from the J1 axis is the 621 mm reach radius of Table 4.2.
    q = np.zeros((20001, 6))
    q[:, 1] = np.linspace(rv2a.JOINT_LOWER[1], rv2a.JOINT_UPPER[1], 20001)
    q[:, 2] = rv2a.JOINT_LOWER[2]
    wrist = rv2a.arm_points(q)[:, 3]
    assert np.hypot(wrist[:, 0], wrist[:, 1]).max() == pytest.approx(0.621, abs=1e-3)


def test_arm_points_lie_on_the_mjcf_bodies(robot) -> None:
    model, data = robot
    q = _random_q(np.random.default_rng(10), 20)
    points = rv2a.arm_points(q)
    for joints, expected in zip(q, points, strict=True):
        data.qpos[:6] = joints
        mujoco.mj_kinematics(model, data)
        np.testing.assert_allclose(expected[0], data.xpos[model.body("link2").id], atol=1e-9)
        np.testing.assert_allclose(expected[1], data.xpos[model.body("link3").id], atol=1e-9)
        np.testing.assert_allclose(expected[2], data.xpos[model.body("link4").id], atol=1e-9)
        np.testing.assert_allclose(expected[3], data.xpos[model.body("link5").id], atol=1e-9)
        np.testing.assert_allclose(expected[4], data.site_xpos[model.site("flange").id], atol=1e-9)
