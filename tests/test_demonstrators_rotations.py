"""Quaternion helpers of the demonstrators."""

import numpy as np
import pytest

from sim.demonstrators.rotations import (
    axis_angle,
    continuous,
    exp_map,
    log_map,
    tilt_angle,
    tool_axis,
    tool_pose,
    tool_quaternion,
)
from sim.tools import quaternion_multiply


def test_tool_quaternion_composes_yaw_then_pitch_then_roll():
    yaw, pitch, roll = 0.3, -0.7, 1.1
    expected = quaternion_multiply(
        quaternion_multiply(axis_angle((0, 0, 1), yaw), axis_angle((0, 1, 0), pitch)),
        axis_angle((1, 0, 0), roll),
    )
    np.testing.assert_allclose(tool_quaternion(yaw, pitch, roll), expected, atol=1e-12)


def test_positive_pitch_tips_the_opening_towards_the_lip():
    # Vessel A at yaw pi pours towards world -x: its +z must lean towards -x.
    z_axis = tool_axis(tool_quaternion(np.pi, np.radians(30.0)), 2)
    assert z_axis[0] < -0.49 and z_axis[2] == pytest.approx(np.cos(np.radians(30.0)))


@pytest.mark.parametrize("angle", [0.0, 0.4, 1.9, 3.0])
def test_tilt_angle_of_a_pitch_is_the_pitch(angle):
    assert tilt_angle(tool_quaternion(1.2, angle)) == pytest.approx(angle)


def test_exp_and_log_are_inverse_on_random_rotations():
    rng = np.random.default_rng(5)
    vectors = rng.normal(size=(200, 3))
    vectors *= (rng.uniform(0.0, 3.1, 200) / np.linalg.norm(vectors, axis=1))[:, None]
    np.testing.assert_allclose(log_map(exp_map(vectors)), vectors, atol=1e-10)
    q = exp_map(vectors)
    np.testing.assert_allclose(log_map(-q), vectors, atol=1e-10)  # q and -q: one rotation
    np.testing.assert_allclose(np.linalg.norm(q, axis=1), 1.0, atol=1e-12)


def test_exp_of_zero_is_identity():
    np.testing.assert_allclose(exp_map(np.zeros(3)), [1, 0, 0, 0])
    np.testing.assert_allclose(log_map(np.array([1.0, 0, 0, 0])), [0, 0, 0])


def test_continuous_flips_sign_jumps_only():
    q = np.array([tool_quaternion(a) for a in np.linspace(0, 1, 5)])
    flipped = q.copy()
    flipped[2:] *= -1.0
    np.testing.assert_allclose(continuous(flipped), q)


def test_tool_pose_is_position_then_quaternion():
    pose = tool_pose([1.0, 2.0, 3.0], 0.5)
    np.testing.assert_allclose(pose, [1, 2, 3, *tool_quaternion(0.5)])
