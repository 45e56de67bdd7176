"""Tests of deduction.demonstration: what a demonstration accepts and refuses."""

import numpy as np
import pytest

from deduction import Demonstration, DemonstrationError, Segment


def _poses(length: int = 5) -> np.ndarray:
    poses = np.zeros((length, 7))
    poses[:, 0] = np.linspace(0, 0.1, length)
    poses[:, 3] = 1.0
    return poses


def test_quaternions_close_to_unit_are_renormalised():
    poses = _poses()
    poses[2, 3] = 1.005
    demo = Demonstration(poses, {"B": (0.3, 0.1, 0.0, 0.0)})
    np.testing.assert_allclose(np.linalg.norm(demo.poses[:, 3:], axis=1), 1.0, rtol=0, atol=1e-15)


def test_quaternion_far_from_unit_names_the_sample():
    poses = _poses()
    poses[3, 3] = 1.2
    with pytest.raises(ValueError, match="sample 3"):
        Demonstration(poses, {})


def test_non_finite_pose_names_the_sample():
    poses = _poses()
    poses[4, 1] = np.nan
    with pytest.raises(DemonstrationError, match="sample 4"):
        Demonstration(poses, {})


@pytest.mark.parametrize("shape", [(5, 6), (5,), (2, 5, 7)])
def test_wrong_pose_shape_is_refused(shape):
    with pytest.raises(ValueError, match="shape"):
        Demonstration(np.ones(shape), {})


def test_bad_object_pose_names_the_object():
    with pytest.raises(ValueError, match="'C'"):
        Demonstration(_poses(), {"B": (0, 0, 0, 0), "C": (0, 0, 0)})
    with pytest.raises(ValueError, match="'D'"):
        Demonstration(_poses(), {"D": (0, np.inf, 0, 0)})


def test_labels_need_one_per_sample():
    with pytest.raises(ValueError, match="labels"):
        Demonstration(_poses(5), {}, labels=["pour:B"] * 4)


def test_values_are_read_only_and_copied():
    source = _poses()
    demo = Demonstration(source, {"B": (1, 2, 0, 0.5)}, rate=30, labels=[""] * 5)
    source[0, 0] = 9.0
    assert demo.poses[0, 0] == 0.0
    with pytest.raises(ValueError):
        demo.poses[0, 0] = 1.0
    with pytest.raises(TypeError):
        demo.objects["B"] = (0, 0, 0, 0)  # type: ignore[index]
    assert demo.object_names == ("B",)
    assert demo.duration == pytest.approx(4 / 30)
    np.testing.assert_array_equal(demo.object_array(), [[1, 2, 0, 0.5]])


def test_rate_must_be_positive():
    with pytest.raises(ValueError, match="rate"):
        Demonstration(_poses(), {}, rate=0.0)


def test_segment_length_and_order():
    assert Segment(3, 7, "B").length == 5
    assert sorted([Segment(5, 6, "B"), Segment(1, 2, "C")])[0] == Segment(1, 2, "C")
