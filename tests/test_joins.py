"""deduction.joins: timed moves between objects, V*'s own samples between pieces on one object."""

import dataclasses

import numpy as np
import pytest
from benchmarks.synthetic_pouring import pouring_demonstrations
from demo_factory import new_table

from deduction import BACKGROUND, deduce, generate, ordered_trajectory
from deduction import joins as j
from deduction.transform import transform_by_object


@pytest.fixture(scope="module")
def deduced():
    demos = pouring_demonstrations(3, np.random.default_rng(0), targets=2, duration=2.5)
    return demos, deduce(demos)


def _steps(poses):
    return np.linalg.norm(np.diff(poses[:, :3], axis=0), axis=1)


def _moved(result, seg, objects):
    target = np.zeros(4) if seg.obj == BACKGROUND else np.asarray(objects[seg.obj], float)
    piece = transform_by_object(result.validating.poses[seg.start : seg.end + 1],
                                np.asarray(result.validating.objects[seg.obj]), target)
    piece[:, 3:] /= np.linalg.norm(piece[:, 3:], axis=1, keepdims=True)
    return piece


def test_no_jump_where_the_faithful_form_jumps(deduced):
    demos, result = deduced
    worst_faithful, worst_own = 0.0, 0.0
    for seed in range(6):
        objects = new_table(np.random.default_rng(10 + seed), "BCDE")
        start, end = demos[0].poses[0], demos[0].poses[-1]
        faithful = generate(result, objects, start, end, joins="faithful")
        own = generate(result, objects, start, end)
        worst_faithful = max(worst_faithful, _steps(faithful).max())
        worst_own = max(worst_own, _steps(own).max())
        np.testing.assert_allclose(own[0], start, atol=1e-12)
        np.testing.assert_allclose(own[-1], end, atol=1e-12)
    person = max(_steps(np.asarray(d.poses)).max() for d in demos)
    assert worst_own <= max(person, j.MOVE_SPEED / result.rate) * 1.05
    assert worst_faithful > worst_own  # the faithful form does jump somewhere here


def test_pieces_move_with_their_objects_and_same_object_gaps_keep_v_stars_samples(deduced):
    demos, result = deduced
    objects = new_table(np.random.default_rng(3), "BCDE")
    done = ordered_trajectory(result, objects, demos[1].poses[0], demos[1].poses[-1])
    runs = [s for s in done.segments]
    assert [s.obj for s in runs] == [obj for k, obj in enumerate(s.obj for s in result.segments)
                                     if k == 0 or result.segments[k - 1].obj != obj]
    cursor = 0
    for run in runs:  # each run: V*'s samples from its first piece's start to its last's end
        members = []
        while cursor < len(result.segments) and result.segments[cursor].obj == run.obj:
            members.append(result.segments[cursor])
            cursor += 1
            if cursor < len(result.segments) and result.segments[cursor].obj != run.obj:
                break
        stays = j.stays(result)
        first = stays[result.segments.index(members[0])][0]
        last = stays[result.segments.index(members[-1])][1]
        span = type(members[0])(first, last, run.obj)
        assert run.length == span.length
        np.testing.assert_allclose(done.poses[run.start : run.end + 1],
                                   _moved(result, span, objects), atol=1e-12)


def test_cubic_joins_fill_a_same_object_gap_with_the_hermite_curve_over_v_stars_time(deduced):
    demos, result = deduced
    objects = new_table(np.random.default_rng(4), "BCDE")
    own = ordered_trajectory(result, objects, demos[1].poses[0], demos[1].poses[-1])
    cubic = ordered_trajectory(result, objects, demos[1].poses[0], demos[1].poses[-1],
                               joins="cubic")
    assert len(cubic.poses) == len(own.poses)
    assert len(cubic.segments) == len(result.segments)
    segments, stays = result.segments, j.stays(result)
    for k, (seg, moved) in enumerate(zip(segments, cubic.segments, strict=True)):
        # widened by its stays only where a timed move meets it
        first = seg.start if k and segments[k - 1].obj == seg.obj else stays[k][0]
        last = seg.end if k + 1 < len(segments) and segments[k + 1].obj == seg.obj \
            else stays[k][1]
        span = type(seg)(first, last, seg.obj)
        assert moved.obj == seg.obj and moved.length == span.length
        np.testing.assert_allclose(cubic.poses[moved.start : moved.end + 1],
                                   _moved(result, span, objects), atol=1e-12)


def test_stays_widen_a_piece_while_the_tool_stays_within_the_radius(deduced):
    _, result = deduced
    poses, segments = np.asarray(result.validating.poses), result.segments
    stays = j.stays(result)
    assert len(stays) == len(segments)

    def away(k, boundary):
        return np.linalg.norm(poses[k, :2] - poses[boundary, :2])

    widened = 0
    for k, (seg, (first, last)) in enumerate(zip(segments, stays, strict=True)):
        assert first <= seg.start and seg.end <= last
        assert k == 0 or stays[k - 1][1] < first  # never into the stay before
        assert k + 1 == len(segments) or last < segments[k + 1].start
        assert all(away(t, seg.start) <= j.STAY_RADIUS for t in range(first, seg.start))
        assert all(away(t, seg.end) <= j.STAY_RADIUS for t in range(seg.end + 1, last + 1))
        floor = stays[k - 1][1] + 1 if k else 0
        if first > floor:  # it stopped where the tool had left
            assert away(first - 1, seg.start) > j.STAY_RADIUS
        ceiling = segments[k + 1].start - 1 if k + 1 < len(segments) else len(poses) - 1
        if last < ceiling:
            assert away(last + 1, seg.end) > j.STAY_RADIUS
        widened += (seg.start - first) + (last - seg.end)
    assert widened > 0  # these pours do stay over their vessels beyond the pieces


def test_a_piece_on_the_background_is_not_widened(deduced):
    _, result = deduced
    widened = j.stays(result)
    k = next(k for k, (seg, (first, last)) in enumerate(zip(result.segments, widened,
                                                              strict=True))
             if (first, last) != (seg.start, seg.end))  # a piece its stay widens on a vessel
    segments = list(result.segments)
    segments[k] = dataclasses.replace(segments[k], obj=BACKGROUND)
    relabelled = dataclasses.replace(result, segments=tuple(segments))
    again = j.stays(relabelled)
    assert again[k] == (segments[k].start, segments[k].end)
    assert all(again[i] == widened[i] for i in range(k))  # the pieces before: as they were


def test_bounded_move_samples_is_the_fewest_that_fit():
    p0 = np.array([0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    p1 = np.array([0.5, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0])
    zero = np.zeros(7)
    h = j.bounded_move_samples(p0, zero, p1, zero, 30.0)
    # rest to rest: peak speed 1.5 d / T, peak acceleration 6 d / T^2
    needed = max(1.5 * 0.5 / j.MOVE_SPEED, np.sqrt(6 * 0.5 / j.MOVE_ACCELERATION)) * 30.0
    assert h == int(np.ceil(needed - 1e-6))
    assert j.bounded_move_samples(p0, zero, p1, zero, 30.0, minimum=h + 7) == h + 7


def test_cap_tilt_turns_only_what_is_too_tilted_towards_upright():
    angles = np.radians([10.0, 60.0, 120.0])
    axis = np.array([0.6, 0.8, 0.0])
    q = np.stack([np.concatenate([[np.cos(a / 2)], np.sin(a / 2) * axis]) for a in angles])
    capped = j.cap_tilt(q, np.radians([30.0, 30.0, 30.0]))
    np.testing.assert_allclose(np.degrees(j.tilts(capped)), [10.0, 30.0, 30.0], atol=1e-9)
    np.testing.assert_allclose(capped[0], q[0], atol=1e-12)
    np.testing.assert_allclose(np.linalg.norm(capped, axis=1), 1.0, atol=1e-12)


def test_a_timed_move_tilts_no_further_than_v_stars_moves_or_its_ends(deduced):
    _, result = deduced
    limit = j.carry_tilt_limit(result)
    tilted = np.concatenate([[0.2, 0.1, 0.3], [np.cos(0.2), np.sin(0.2), 0.0, 0.0]])
    other = np.concatenate([[0.5, -0.1, 0.3], [np.cos(0.1), 0.0, np.sin(0.1), 0.0]])
    spin = np.zeros(7)
    spin[4] = 0.2  # a fast turn at the start: the cubic overshoots its ends' tilts
    inner = j.timed_move(tilted, spin, other, np.zeros(7), 30.0, 10, limit)
    ends = j.tilts(np.stack([tilted[3:], other[3:]]))
    assert j.tilts(inner[:, 3:]).max() <= max(limit, ends.max()) + 1e-9
    free = j.timed_move(tilted, spin, other, np.zeros(7), 30.0, 10, np.pi)
    assert j.tilts(free[:, 3:]).max() > max(limit, ends.max())  # the cap did something


def test_unknown_joins_are_refused(deduced):
    demos, result = deduced
    with pytest.raises(ValueError, match="joins must be one of"):
        generate(result, dict(demos[0].objects), demos[0].poses[0], demos[0].poses[-1],
                 joins="straight")
