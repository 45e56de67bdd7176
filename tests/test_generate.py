"""Tests of deduction.generate: trajectories for a new environment."""

import numpy as np
import pytest
import spec_reference as ref
from benchmarks.synthetic_pouring import pouring_demonstrations

from deduction import BACKGROUND, deduce, generate
from deduction.transform import transform_by_object


@pytest.fixture(scope="module")
def deduced():
    demos = pouring_demonstrations(3, np.random.default_rng(0), targets=2, duration=2.5)
    return demos, deduce(demos)


def _new_environment(rng, names):
    return {n: (rng.uniform(0.28, 0.48), rng.uniform(-0.25, 0.25), 0.0, 0.0) for n in names}


def test_equals_the_reference_generation(deduced):
    demos, result = deduced
    rng = np.random.default_rng(1)
    objects = _new_environment(rng, "BCDE")
    start, end = demos[0].poses[0], demos[1].poses[-1]
    prepared = ref.prepare(demos, 0.3, True)
    expected = ref.generate(prepared, result.validating_index, result.segments, objects, start, end)
    np.testing.assert_allclose(generate(result, objects, start, end), expected, atol=1e-12)


def test_pieces_move_with_their_objects_and_ends_rest(deduced):
    demos, result = deduced
    objects = _new_environment(np.random.default_rng(2), "BCDE")
    start, end = demos[2].poses[0], demos[2].poses[-1]
    trajectory = generate(result, objects, start, end)
    assert trajectory.shape == (result.validating.length, 7)
    np.testing.assert_allclose(np.linalg.norm(trajectory[:, 3:], axis=1), 1.0, atol=1e-12)
    np.testing.assert_allclose(trajectory[-1], end, atol=1e-12)
    for segment in result.segments:
        target = np.zeros(4) if segment.obj == BACKGROUND else np.asarray(objects[segment.obj])
        piece = transform_by_object(
            result.validating.poses[segment.start : segment.end + 1],
            np.asarray(result.validating.objects[segment.obj]),
            target,
        )
        piece[:, 3:] /= np.linalg.norm(piece[:, 3:], axis=1, keepdims=True)
        np.testing.assert_allclose(trajectory[segment.start : segment.end + 1], piece, atol=1e-12)


def test_same_environment_reproduces_the_validating_pieces(deduced):
    _, result = deduced
    validating = result.validating
    trajectory = generate(result, validating.objects, validating.poses[0], validating.poses[-1])
    for segment in result.segments:
        np.testing.assert_allclose(
            trajectory[segment.start : segment.end + 1],
            validating.poses[segment.start : segment.end + 1],
            atol=1e-12,
        )


def test_missing_object_and_bad_pose_are_named(deduced):
    demos, result = deduced
    used = sorted({s.obj for s in result.segments} - {BACKGROUND})
    objects = _new_environment(np.random.default_rng(3), "BCDE")
    del objects[used[0]]
    with pytest.raises(ValueError, match=repr(used[0])):
        generate(result, objects, demos[0].poses[0], demos[0].poses[-1])
    with pytest.raises(ValueError, match="start"):
        generate(result, _new_environment(np.random.default_rng(4), "BCDE"), [0, 0, 0],
                 demos[0].poses[-1])  # fmt: skip


# --------------------------------------------------------------------- another order (issue 12)
from deduction import ordered_trajectory, plan_order  # noqa: E402
from deduction.generate import move_speed, path_length  # noqa: E402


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
    objects = _new_environment(np.random.default_rng(4), "BCDE")
    start, end = demos[1].poses[0], demos[1].poses[-1]
    today = generate(result, objects, start, end)
    prepared = ref.prepare(demos, 0.3, True)
    expected = ref.generate(prepared, result.validating_index, result.segments, objects, start, end)
    np.testing.assert_allclose(today, expected, atol=1e-12)
    identity = list(range(len(result.events)))
    for other in (generate(result, objects, start, end, order=identity),
                  ordered_trajectory(result, objects, start, end).poses,
                  ordered_trajectory(result, objects, start, end, identity,
                                     motions="by-position").poses):
        assert other.tobytes() == today.tobytes()


def test_a_reversed_order_pours_in_that_order_each_motion_moved_with_its_object(four_cups):
    demos, result = four_cups
    objects = _new_environment(np.random.default_rng(5), "BCDE")
    start, end = demos[2].poses[0], demos[2].poses[-1]
    actions = [a for a in _actions(result) if result.events[a[0]].obj in "BCDE"]
    assert len({result.events[a[0]].obj for a in actions}) == 4
    order = [e for action in reversed(_actions(result)) for e in action]
    done = ordered_trajectory(result, objects, start, end, order, strict=False)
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
    done = ordered_trajectory(result, objects, start, end, order, strict=False)
    speed = move_speed(result)
    assert 0.01 < speed < 2.0  # m/s, a person's arm
    first = done.segments[0]  # the start to the first (re-planned unless V*'s first)
    if order[0] != 0:
        distance = np.linalg.norm(done.poses[first.start, :3] - np.asarray(start)[:3])
        assert first.start == max(2, int(np.ceil(distance / speed * result.rate)))


def test_strict_refuses_an_order_against_the_precedence(four_cups):
    demos, result = four_cups
    objects = _new_environment(np.random.default_rng(6), "BCDE")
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


def test_plan_order_is_never_longer_than_v_stars_order(four_cups):
    demos, result = four_cups
    rng = np.random.default_rng(7)
    for _ in range(5):
        objects = _new_environment(rng, "BCDE")
        start, end = demos[0].poses[0], demos[0].poses[-1]
        plan = plan_order(result, objects, start, end)
        assert plan.path_length <= plan.validating_path_length + 1e-12
        assert plan.validating_path_length == pytest.approx(
            path_length(generate(result, objects, start, end)))
        assert result.precedence.violation(plan.order) is None
        assert plan.exact and plan.candidates == len(list(result.precedence.allowed_orders()))
        lengths = [ordered_trajectory(result, objects, start, end, o).path_length
                   for o in result.precedence.allowed_orders()]
        assert plan.path_length == pytest.approx(min(lengths))


def test_plan_orders_heuristic_beyond_the_exact_limit(four_cups, monkeypatch):
    import deduction.plan as plan_module

    demos, result = four_cups
    objects = _new_environment(np.random.default_rng(8), "BCDE")
    start, end = demos[0].poses[0], demos[0].poses[-1]
    if len(list(result.precedence.allowed_orders())) < 2:
        pytest.skip("a single allowed order")
    monkeypatch.setattr(plan_module, "EXACT_ORDERS", 1)
    plan = plan_order(result, objects, start, end)
    assert not plan.exact
    assert plan.path_length <= plan.validating_path_length + 1e-12
    assert result.precedence.violation(plan.order) is None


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
