"""deduction.reorder: V*'s events in another order the demonstrations allow."""

import numpy as np
import pytest
import spec_reference as ref
from benchmarks.synthetic_pouring import pouring_demonstrations
from demo_factory import new_table

from deduction import BACKGROUND, deduce, generate, ordered_trajectory
from deduction.reorder import move_speed, path_length
from deduction.transform import transform_by_object


@pytest.fixture(scope="module")
def four_cups():
    demos = pouring_demonstrations(4, np.random.default_rng(3), targets=4, duration=5.0)
    return demos, deduce(demos)


def _actions(result):
    """V*'s events grouped into actions (events the precedence keeps together)."""
    follower = dict(result.precedence.together)
    groups = []
    for e in range(len(result.events)):
        if groups and follower.get(groups[-1][-1]) == e:
            groups[-1].append(e)
        else:
            groups.append([e])
    return groups


def test_order_none_is_todays_generation_byte_for_byte(four_cups):
    demos, result = four_cups
    objects = new_table(np.random.default_rng(4), "BCDE")
    start, end = demos[1].poses[0], demos[1].poses[-1]
    today = generate(result, objects, start, end, joins="faithful")
    prepared = ref.prepare(demos, 0.3, True)
    expected = ref.generate(prepared, result.validating_index, result.segments, objects, start, end)
    np.testing.assert_allclose(today, expected, atol=1e-12)
    identity = list(range(len(result.events)))
    for other in (generate(result, objects, start, end, order=identity, joins="faithful"),
                  ordered_trajectory(result, objects, start, end, joins="faithful").poses,
                  ordered_trajectory(result, objects, start, end, identity,
                                     motions="by-position", joins="faithful").poses):
        assert other.tobytes() == today.tobytes()


def test_a_reversed_order_pours_in_that_order_each_motion_moved_with_its_object(four_cups):
    demos, result = four_cups
    objects = new_table(np.random.default_rng(5), "BCDE")
    start, end = demos[2].poses[0], demos[2].poses[-1]
    actions = [a for a in _actions(result) if result.events[a[0]].obj in "BCDE"]
    assert len({result.events[a[0]].obj for a in actions}) == 4
    order = [e for action in reversed(_actions(result)) for e in action]
    done = ordered_trajectory(result, objects, start, end, order, strict=False,
                              joins="faithful")
    assert done.order == tuple(order)
    firsts = {}
    for segment in done.segments:
        firsts.setdefault(segment.obj, segment.start)
    poured = sorted((t, obj) for obj, t in firsts.items() if obj in "BCDE")
    expected = [result.events[a[0]].obj for a in reversed(actions)]
    assert [obj for _, obj in poured] == list(dict.fromkeys(expected))
    originals = [s for e in order for s in result.segments
                 if result.events[e].start <= s.start and s.end <= result.events[e].end]
    assert len(originals) == len(done.segments)
    for original, moved in zip(originals, done.segments, strict=True):
        assert moved.obj == original.obj and moved.length == original.length
        target = np.zeros(4) if original.obj == BACKGROUND else np.asarray(objects[original.obj])
        piece = transform_by_object(result.validating.poses[original.start : original.end + 1],
                                    np.asarray(result.validating.objects[original.obj]), target)
        piece[:, 3:] /= np.linalg.norm(piece[:, 3:], axis=1, keepdims=True)
        np.testing.assert_allclose(done.poses[moved.start : moved.end + 1], piece, atol=1e-12)
    np.testing.assert_allclose(done.poses[0], start, atol=1e-12)
    np.testing.assert_allclose(done.poses[-1], end, atol=1e-12)
    assert done.path_length == pytest.approx(path_length(done.poses))


def test_a_replanned_move_takes_its_length_at_v_stars_mean_move_speed(four_cups):
    demos, result = four_cups
    objects = dict(result.validating.objects)
    start, end = demos[0].poses[0], demos[0].poses[-1]
    order = [e for action in reversed(_actions(result)) for e in action]
    done = ordered_trajectory(result, objects, start, end, order, strict=False,
                              joins="faithful")
    speed = move_speed(result)
    assert 0.01 < speed < 2.0  # m/s, a person's arm
    first = done.segments[0]  # the start to the first (re-planned unless V*'s first)
    if order[0] != 0:
        distance = np.linalg.norm(done.poses[first.start, :3] - np.asarray(start)[:3])
        assert first.start == max(2, int(np.ceil(distance / speed * result.rate)))


def test_strict_refuses_an_order_against_the_precedence(four_cups):
    demos, result = four_cups
    objects = new_table(np.random.default_rng(6), "BCDE")
    start, end = demos[0].poses[0], demos[0].poses[-1]
    precedence = result.precedence
    if not precedence.before:
        pytest.skip("these demonstrations constrain no pair")
    a, b = sorted(precedence.before)[0]
    order = [b, a] + [e for e in range(len(result.events)) if e not in (a, b)]
    with pytest.raises(ValueError, match=f"breaks the learned precedence: event {b} "):
        generate(result, objects, start, end, order=order)
    assert generate(result, objects, start, end, order=order, strict=False).ndim == 2
    with pytest.raises(ValueError, match="drops event"):
        generate(result, objects, start, end, order=[0])


@pytest.mark.slow
def test_coffee_with_the_stir_first_is_refused():
    from sim.demonstrators import coffee

    demos = coffee(task=1, count=3, rng=np.random.default_rng(0))
    result = deduce(demos)
    stir = len(result.events) - 1  # the stir in B ends the task
    assert result.events[stir].obj == "B"
    order = [stir] + list(range(stir))
    with pytest.raises(ValueError, match=f"event {stir} \\(B, samples"):
        generate(result, dict(demos[0].objects), demos[0].poses[0], demos[0].poses[-1],
                 order=order)
    assert list(result.precedence.allowed_orders()) == [tuple(range(len(result.events)))]


def test_by_position_pairs_the_actions_on_objects_and_leaves_background_ones_their_own():
    from deduction.reorder import _slots

    # events 0 (background lift), 1 (B), 2 (C); C first: C does V*'s first pour (event 1's
    # motions), the lift stays the lift, B does V*'s second pour (event 2's)
    assert _slots((2, 0, 1), (), "by-position", {0}) == [((1,), (2,)), ((0,), (0,)),
                                                          ((2,), (1,))]
    assert _slots((2, 0, 1), (), "by-position") == [((0,), (2,)), ((1,), (0,)), ((2,), (1,))]
    assert _slots((2, 0, 1), (), "own", {0}) == [((2,), (2,)), ((0,), (0,)), ((1,), (1,))]


def test_delicate_and_on_background_are_the_segments_samples():
    from deduction import OrderedTrajectory, Segment

    done = OrderedTrajectory(np.zeros((40, 7)), (Segment(2, 6, BACKGROUND), Segment(10, 18, "B"),
                                                 Segment(25, 30, "C")), (0, 1, 2))
    assert done.delicate == ((2, 6), (10, 18), (25, 30))
    assert done.on_background == ((2, 6),)
