"""Tests of deduction.recordings: tool offset, tracker frame and resampling of a recording."""

import math

import numpy as np
import pytest
from demo_factory import pouring_demonstrations, random_demonstration

from deduction import Demonstration
from deduction.recordings import in_frame, resampled, with_tool_offset


def _yaw(angle):
    return np.array([math.cos(angle / 2), 0.0, 0.0, math.sin(angle / 2)])


def test_tool_offset_moves_the_point_in_the_sensor_frame():
    poses = np.array([[0.1, 0.2, 0.3, *_yaw(math.pi / 2)]] * 2)
    demo = Demonstration(poses, {"B": (0, 0, 0, 0)}, 10.0)
    tool = with_tool_offset(demo, (0.1, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0))
    np.testing.assert_allclose(tool.poses[:, :3], [[0.1, 0.3, 0.3]] * 2, atol=1e-12)
    turned = with_tool_offset(demo, (0, 0, 0, *_yaw(math.pi / 2)))
    np.testing.assert_allclose(np.abs(turned.poses[0, 3:]), [0, 0, 0, 1], atol=1e-12)


def test_frame_moves_tool_and_objects_rigidly():
    demo = random_demonstration(np.random.default_rng(1), 12, ("B", "C"))
    frame = (0.5, -0.2, 0.1, *_yaw(0.7))
    moved = in_frame(demo, frame)
    rotation = np.array([[math.cos(0.7), -math.sin(0.7), 0.0], [math.sin(0.7), math.cos(0.7), 0.0],
                         [0.0, 0.0, 1.0]])  # a turn of 0.7 rad about +z
    for name, pose in demo.objects.items():
        expected = rotation @ np.array(pose[:3]) + [0.5, -0.2, 0.1]
        np.testing.assert_allclose(moved.objects[name][:3], expected, atol=1e-12)
        assert math.remainder(moved.objects[name][3] - pose[3] - 0.7, 2 * math.pi) == (
            pytest.approx(0.0, abs=1e-12))
    # the tool's pose relative to every object is unchanged
    for name in demo.objects:
        before = demo.poses[:, :3] - np.array(demo.objects[name][:3])
        after = moved.poses[:, :3] - np.array(moved.objects[name][:3])
        np.testing.assert_allclose(after, before @ rotation.T, atol=1e-12)


def test_frame_with_z_down_flips_yaw_and_refuses_a_tilt():
    demo = Demonstration(np.array([[0, 0, 0, 1, 0, 0, 0]] * 2, float), {"B": (1, 0, 0, 0.4)})
    down = in_frame(demo, (0, 0, 0, 0, 1, 0, 0))  # 180 deg about x: z down
    assert down.objects["B"][3] == pytest.approx(-0.4)
    tilt = math.radians(10)
    with pytest.raises(ValueError, match="off the vertical"):
        in_frame(demo, (0, 0, 0, math.cos(tilt / 2), math.sin(tilt / 2), 0, 0))
    with pytest.raises(ValueError, match="the frame must be 7"):
        in_frame(demo, (0, 0, 0))


def test_resampling_keeps_times_and_interpolates():
    demo = pouring_demonstrations(np.random.default_rng(2), 1, names=("B",), rate=100.0)[0]
    slower = resampled(demo, 30.0)
    assert slower.rate == 30.0
    assert slower.length == math.floor(demo.duration * 30.0 + 1e-9) + 1
    np.testing.assert_allclose(slower.poses[0], demo.poses[0], atol=1e-12)
    t = np.arange(slower.length) / 30.0
    for k in range(3):
        np.testing.assert_allclose(slower.poses[:, k],
                                   np.interp(t, np.arange(demo.length) / 100.0,
                                             demo.poses[:, k]), atol=1e-12)
    # every 10th sample at 100 Hz coincides with every 3rd at 30 Hz: quaternion equal up to sign
    dots = np.abs(np.sum(slower.poses[::3, 3:] * demo.poses[::10, 3:][: len(slower.poses[::3])],
                         axis=1))
    np.testing.assert_allclose(dots, 1.0, atol=1e-9)
    assert slower.labels is not None and slower.labels[0] == demo.labels[0]


def test_slerp_halfway_is_the_half_rotation():
    poses = np.array([[0, 0, 0, 1, 0, 0, 0], [1, 0, 0, *_yaw(1.0)]], float)
    twice = resampled(Demonstration(poses, {}, 1.0), 2.0)
    np.testing.assert_allclose(twice.poses[1, :3], [0.5, 0, 0], atol=1e-12)
    assert abs(twice.poses[1, 3:] @ _yaw(0.5)) == pytest.approx(1.0, abs=1e-12)
    with pytest.raises(ValueError, match="positive"):
        resampled(Demonstration(poses, {}, 1.0), 0.0)
