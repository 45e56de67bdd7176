"""Tests of deduction.generate: trajectories for a new environment."""

import numpy as np
import pytest
import spec_reference as ref
from benchmarks.synthetic_pouring import pouring_demonstrations
from demo_factory import new_table

from deduction import BACKGROUND, deduce, generate
from deduction.transform import transform_by_object


@pytest.fixture(scope="module")
def deduced():
    demos = pouring_demonstrations(3, np.random.default_rng(0), targets=2, duration=2.5)
    return demos, deduce(demos)


def test_equals_the_reference_generation(deduced):
    demos, result = deduced
    rng = np.random.default_rng(1)
    objects = new_table(rng, "BCDE")
    start, end = demos[0].poses[0], demos[1].poses[-1]
    prepared = ref.prepare(demos, 0.3, True)
    expected = ref.generate(prepared, result.validating_index, result.segments, objects, start, end)
    np.testing.assert_allclose(generate(result, objects, start, end, joins="faithful"), expected,
                               atol=1e-12)


def test_pieces_move_with_their_objects_and_ends_rest(deduced):
    demos, result = deduced
    objects = new_table(np.random.default_rng(2), "BCDE")
    start, end = demos[2].poses[0], demos[2].poses[-1]
    trajectory = generate(result, objects, start, end, joins="faithful")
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
    trajectory = generate(result, validating.objects, validating.poses[0], validating.poses[-1],
                          joins="faithful")
    for segment in result.segments:
        np.testing.assert_allclose(
            trajectory[segment.start : segment.end + 1],
            validating.poses[segment.start : segment.end + 1],
            atol=1e-12,
        )


def test_missing_object_and_bad_pose_are_named(deduced):
    demos, result = deduced
    used = sorted({s.obj for s in result.segments} - {BACKGROUND})
    objects = new_table(np.random.default_rng(3), "BCDE")
    del objects[used[0]]
    with pytest.raises(ValueError, match=repr(used[0])):
        generate(result, objects, demos[0].poses[0], demos[0].poses[-1])
    with pytest.raises(ValueError, match="start"):
        generate(result, new_table(np.random.default_rng(4), "BCDE"), [0, 0, 0],
                 demos[0].poses[-1])  # fmt: skip
