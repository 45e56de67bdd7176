"""Tests of deduction.events: merging adjacent pieces on one object."""

from deduction import Segment
from deduction.events import merge_events


def test_pieces_on_one_object_with_short_gaps_merge():
    segments = [Segment(0, 9, "B"), Segment(10, 19, "B"), Segment(28, 40, "B")]
    assert merge_events(segments, 9) == (Segment(0, 40, "B"),)


def test_a_gap_of_m_samples_separates():
    segments = [Segment(0, 9, "B"), Segment(19, 30, "B")]
    assert merge_events(segments, 9) == tuple(segments)
    assert merge_events(segments, 10) == (Segment(0, 30, "B"),)


def test_another_object_in_between_separates():
    segments = [Segment(0, 9, "B"), Segment(10, 19, "C"), Segment(20, 29, "B")]
    assert merge_events(segments, 9) == tuple(segments)
    assert merge_events([], 9) == ()
