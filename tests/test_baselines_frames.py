import numpy as np
import pytest
from demo_factory import pouring_demonstrations

from baselines.frames import (
    continuous_quaternions,
    environment_distance,
    environment_frames,
    frame_of_object,
    frame_of_pose,
    object_names,
)
from deduction import Demonstration
from deduction.transform import transform_by_object


def test_moving_through_object_frames_is_the_deductions_transform():
    rng = np.random.default_rng(1)
    demo = pouring_demonstrations(rng, 1, yaw_spread=1.0)[0]
    old, new = np.array([0.1, -0.2, 0.01, 0.4]), np.array([-0.15, 0.05, 0.03, -0.7])
    moved = frame_of_object("B", new).to_global(frame_of_object("B", old).to_local(demo.poses))
    np.testing.assert_allclose(moved, transform_by_object(demo.poses, old, new), atol=1e-12)


def test_pose_frames_round_trip_and_put_their_own_pose_at_the_identity():
    rng = np.random.default_rng(2)
    q = rng.normal(size=4)
    q /= np.linalg.norm(q)
    pose = np.r_[0.3, -0.1, 0.2, q]
    frame = frame_of_pose("start", pose[:3], pose[3:])
    np.testing.assert_allclose(frame.to_local(pose[None])[0], [0, 0, 0, 1, 0, 0, 0], atol=1e-12)
    points = np.hstack([rng.normal(size=(5, 3)), rng.normal(size=(5, 4))])
    np.testing.assert_allclose(frame.to_global(frame.to_local(points)), points, atol=1e-12)


def test_environment_frames_name_the_missing_object():
    with pytest.raises(ValueError, match="no object 'C'"):
        environment_frames({"B": (0, 0, 0, 0)}, ["B", "C"])
    background = environment_frames({}, ["background"])[0]
    np.testing.assert_allclose(background.A, np.eye(7))


def test_continuous_quaternions_removes_sign_flips_and_follows_the_reference():
    poses = np.tile([0.0, 0, 0, 1, 0, 0, 0], (4, 1))
    poses[1:3, 3:] *= -1
    fixed = continuous_quaternions(poses, reference=np.array([-1.0, 0, 0, 0]))
    assert (fixed[:, 3] == -1).all()


def test_environment_distance_and_shared_object_names():
    a = {"B": (0.0, 0.0, 0.0, 0.0), "C": (1.0, 0.0, 0.0, 0.0)}
    b = {"B": (0.3, 0.4, 0.0, 0.0), "C": (1.0, 0.0, 0.0, 1.0)}
    assert environment_distance(a, b) == pytest.approx(0.5 + 0.1)
    poses = np.tile([0.0, 0, 0, 1, 0, 0, 0], (3, 1))
    demos = [Demonstration(poses, a), Demonstration(poses, {"C": a["C"]})]
    assert object_names(demos) == ("C",)
    with pytest.raises(ValueError, match="no training"):
        object_names([])
