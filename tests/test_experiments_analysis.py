import numpy as np
import pytest

from deduction import Segment
from experiments.analysis import (
    acting_events,
    action_sequence,
    derived_order,
    expected_derived_order,
    label_runs,
    merged_order,
    object_order,
    path_length,
    tilt_angle,
)


def _pose(quaternion, position=(0.0, 0.0, 0.0)):
    return np.array([*position, *quaternion], dtype=float)


def test_tilt_angle_of_known_rotations():
    half = np.sqrt(0.5)
    poses = np.stack([
        _pose((1, 0, 0, 0)),                 # upright
        _pose((half, half, 0, 0)),           # 90 deg about x
        _pose((half, 0, half, 0)),           # 90 deg about y
        _pose((0, 1, 0, 0)),                 # upside down
        _pose((half, 0, 0, half)),           # yaw only: still upright
        _pose((-1, 0, 0, 0)),                # q and -q are the same rotation
    ])
    np.testing.assert_allclose(tilt_angle(poses), [0, 90, 90, 180, 0, 0], atol=1e-9)


def test_tilt_angle_matches_the_rotation_matrix_on_random_quaternions():
    rng = np.random.default_rng(3)
    q = rng.normal(size=(50, 4))
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    w, x, y, z = q.T
    tool_z = np.stack([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)], 1)
    expected = np.degrees(np.arccos(np.clip(tool_z[:, 2], -1, 1)))
    poses = np.hstack([np.zeros((50, 3)), q])
    np.testing.assert_allclose(tilt_angle(poses), expected, atol=1e-9)


def test_path_length_sums_the_steps():
    poses = np.zeros((4, 7))
    poses[:, 3] = 1
    poses[:, :3] = [[0, 0, 0], [3, 4, 0], [3, 4, 12], [3, 4, 12]]
    assert path_length(poses) == pytest.approx(5 + 12)


def test_label_runs_and_action_sequence():
    labels = ["", "pour:C", "pour:C", "", "pour:C", "pour:B", "", "scoop:C"]
    assert label_runs(labels) == [(1, 2, "pour:C"), (4, 4, "pour:C"), (5, 5, "pour:B"),
                                  (7, 7, "scoop:C")]
    assert action_sequence(labels) == (("pour", "C"), ("pour", "B"), ("scoop", "C"))
    assert object_order(labels) == ("C", "B", "C")
    assert label_runs(["", ""]) == []
    with pytest.raises(ValueError, match="'nonsense'"):
        action_sequence(["nonsense"])


def test_acting_events_drop_the_resting_pieces():
    labels = np.array([""] * 5 + ["pour:B"] * 5 + [""] * 5 + ["pour:C"] * 5 + [""] * 5)
    events = (Segment(0, 3, "D"), Segment(5, 9, "B"), Segment(13, 19, "C"),
              Segment(21, 24, "E"))
    assert acting_events(events, labels) == events[1:3]
    assert derived_order(events, labels) == ("B", "C")
    # a wrong object on the right samples is still reported, as the robot would act on it
    assert derived_order((Segment(5, 9, "D"),), labels) == ("D",)


def test_expected_order_renames_the_fixed_jars_to_background():
    labels = ["scoop:C", "pour:B", "", "scoop:D", "pour:B", "", "stir:B"]
    assert expected_derived_order(labels) == ("C", "B", "D", "B")
    assert expected_derived_order(labels, ("C", "D", "E")) == \
        ("background", "B", "background", "B")
    assert merged_order(["B", "B", "C", "B"]) == ("B", "C", "B")


def test_strictly_found_refuses_an_event_on_an_object_not_acted_on():
    from deduction import BACKGROUND, Segment
    from experiments.analysis import strictly_found

    labels = np.array([""] * 3 + ["pour:B"] * 5 + [""] * 3 + ["pour:C"] * 5 + [""] * 3)
    right = [Segment(3, 7, "B"), Segment(11, 15, "C")]
    assert strictly_found(right, labels, ("B", "C"))
    resting = [Segment(0, 2, BACKGROUND), *right]
    assert strictly_found(resting, labels, ("B", "C"))
    stray = [Segment(0, 2, "D"), *right]  # D is not acted on: found as today, not strictly
    assert not strictly_found(stray, labels, ("B", "C"))
    assert not strictly_found(right, labels, ("C", "B"))
