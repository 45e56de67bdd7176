"""Ground truth from labels."""

import numpy as np
import pytest

from deduction import BACKGROUND, Demonstration, Segment
from sim.demonstrators.labels import (
    Action,
    actions,
    deduction_object,
    ground_truth_segments,
    label_runs,
    parse_label,
)


def _demo(labels, objects):
    poses = np.zeros((len(labels), 7))
    poses[:, 3] = 1.0
    return Demonstration(poses, objects, 30.0, np.array(labels))


def test_runs_of_equal_labels_in_order():
    labels = np.array(["", "pour:C", "pour:C", "", "", "pour:B", "scoop:C", "scoop:C"])
    assert label_runs(labels) == [Action(1, 2, "pour", "C"), Action(5, 5, "pour", "B"),
                                  Action(6, 7, "scoop", "C")]
    assert label_runs(np.array(["", ""])) == []


def test_actions_of_a_demonstration():
    demo = _demo(["", "pour:C", "", "pour:B", "pour:B", ""], {"B": (0, 0, 0, 0), "C": (1, 0, 0, 0)})
    assert actions(demo) == [("pour", "C"), ("pour", "B")]
    with pytest.raises(ValueError, match="no labels"):
        actions(Demonstration(demo.poses, demo.objects))


def test_coffee_jars_are_the_background():
    names = ("B",)
    assert deduction_object("B", names) == "B"
    assert deduction_object("D", names) == BACKGROUND
    with pytest.raises(ValueError, match="'jar'"):
        deduction_object("jar", names)
    demo = _demo(["scoop:C", "scoop:C", "", "pour:B"], {"B": (0, 0, 0, 0)})
    assert ground_truth_segments(demo) == [Segment(0, 1, BACKGROUND), Segment(3, 3, "B")]


@pytest.mark.parametrize("bad", ["pour", "pour:", "dance:B", ":B"])
def test_malformed_labels_are_refused(bad):
    with pytest.raises(ValueError, match="is not"):
        parse_label(bad)
    assert parse_label("spread:toast") == ("spread", "toast")
