"""Tests of deduction.intention: the public deduce() on realistic and bad input."""

import numpy as np
import pytest
import spec_reference as ref
from benchmarks.synthetic_pouring import pouring_demonstrations
from demo_factory import random_demonstrations

from deduction import BACKGROUND, Deduction, Demonstration, Segment, deduce


def test_finds_the_pours_on_the_right_vessels():
    demos = pouring_demonstrations(3, np.random.default_rng(5), targets=2, duration=2.5)
    result = deduce(demos)
    assert isinstance(result, Deduction)
    assert {e.obj for e in result.events if e.length >= 9} == {"B", "C"}
    assert result.error == min(result.scores) == result.scores[result.validating_index]
    assert len(result.scores) == 3 and len(result.motion_indices) == 3
    assert result.object_names == ("B", "C", "D", "E", BACKGROUND)
    assert result.motion_indices[result.validating_index] == result.segments


def test_segments_form_a_valid_motion_index_achieving_the_score():
    demos = random_demonstrations(np.random.default_rng(6), 3, (7, 10), names=("B", "C"))
    result = deduce(demos, min_duration=0.3)
    prepared = ref.prepare(demos, 0.3, True)
    v = result.validating_index
    states = tuple(
        (s.start, s.end, prepared.object_names.index(s.obj)) for s in result.segments
    )
    total = ref.objective(prepared, v, states)
    assert total / len(prepared.scaled[v]) == pytest.approx(result.error, rel=1e-9)
    for a, b in zip(result.segments, result.segments[1:], strict=False):
        assert b.start > a.end
    assert all(isinstance(s, Segment) and s.length >= result.min_samples for s in result.segments)


def test_pieces_by_event_are_the_segments_each_event_merges():
    demos = pouring_demonstrations(3, np.random.default_rng(5), targets=2, duration=2.5)
    result = deduce(demos)
    pieces = result.pieces_by_event
    assert len(pieces) == len(result.events)
    assert tuple(seg for inside in pieces for seg in inside) == result.segments  # each once
    for event, inside in zip(result.events, pieces, strict=True):
        assert inside[0].start == event.start and inside[-1].end == event.end
        assert all(seg.obj == event.obj for seg in inside)


def test_bad_sets_are_refused_naming_the_demonstration():
    demos = random_demonstrations(np.random.default_rng(7), 3, (6, 8), names=("B",))
    with pytest.raises(ValueError, match="at least 2"):
        deduce(demos[:1])
    other_rate = Demonstration(demos[1].poses, demos[1].objects, rate=demos[0].rate * 2)
    with pytest.raises(ValueError, match="demonstration 1"):
        deduce([demos[0], other_rate])
    renamed = demos[2].with_objects({"Z": (0, 0, 0, 0)})
    with pytest.raises(ValueError, match="demonstration 2"):
        deduce([demos[0], demos[1], renamed])


def test_threads_give_the_same_result():
    demos = random_demonstrations(np.random.default_rng(8), 3, (7, 9), names=("B",))
    one, two = deduce(demos, workers=1), deduce(demos, workers=2)
    assert one.scores == two.scores and one.motion_indices == two.motion_indices
    with pytest.raises(ValueError, match="workers"):
        deduce(demos, workers=0)


def test_matches_are_the_similar_functions_best_paths_in_each_training_demonstration():
    demos = pouring_demonstrations(3, np.random.default_rng(5), targets=2, duration=2.5)
    result = deduce(demos)
    prepared = ref.prepare(demos, 0.3, True)
    v = result.validating_index
    training = [r for r in range(len(demos)) if r != v]
    assert len(result.matches) == len(result.segments)
    for segment, per in zip(result.segments, result.matches, strict=True):
        assert [m.demonstration for m in per] == training
        s = prepared.object_names.index(segment.obj)
        candidate = prepared.scaled[v][segment.start : segment.end + 1]
        for m in per:
            expected = ref.match(ref.resample(ref.training_in(prepared, m.demonstration, v, s)),
                                 candidate)
            assert m.error == pytest.approx(expected.error, rel=1e-9, abs=1e-12)
            assert (m.start, m.end) == (expected.path[0] / 2, expected.path[-1] / 2)
