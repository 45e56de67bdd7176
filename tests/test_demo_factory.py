"""Tests of the seeded demonstration generators used by the reference and exactness tests."""

from __future__ import annotations

import demo_factory as factory
import numpy as np
import spec_reference as ref


def test_the_same_seed_gives_the_same_demonstrations() -> None:
    first = factory.pouring_demonstrations(np.random.default_rng(1), 3, shuffle_order=True)
    again = factory.pouring_demonstrations(np.random.default_rng(1), 3, shuffle_order=True)
    other = factory.pouring_demonstrations(np.random.default_rng(2), 3, shuffle_order=True)
    for a, b in zip(first, again, strict=True):
        np.testing.assert_array_equal(a.poses, b.poses)
        assert dict(a.objects) == dict(b.objects)
    assert not np.array_equal(first[0].poses, other[0].poses)


def test_random_demonstrations_are_smooth_unit_poses_of_the_asked_lengths() -> None:
    demos = factory.random_demonstrations(np.random.default_rng(3), 6, (8, 12), ("B", "C"))
    for demo in demos:
        assert 8 <= demo.length <= 12
        assert demo.object_names == ("B", "C")
        np.testing.assert_allclose(np.linalg.norm(demo.poses[:, 3:], axis=1), 1.0, atol=1e-12)
        assert (np.sum(demo.poses[1:, 3:] * demo.poses[:-1, 3:], axis=1) > 0).all()


def test_pours_follow_their_object_position_and_yaw() -> None:
    rng = np.random.default_rng(4)
    names = ("B",)
    a, b = (
        factory.pouring_demonstration(rng, factory.random_objects(rng, names, 1.2), names, 5, 2)
        for _ in range(2)
    )
    pour_a, pour_b = (d.labels == "pour:B" for d in (a, b))
    assert pour_a.sum() == pour_b.sum() == 5
    moved = ref.transform(
        a.poses[pour_a], np.array(a.objects["B"]), np.array(b.objects["B"])
    )  # the pour of a, carried into b's environment, is b's pour up to tracker noise
    np.testing.assert_allclose(moved[:, :3], b.poses[pour_b, :3], atol=0.02)
    np.testing.assert_allclose(np.abs(np.sum(moved[:, 3:] * b.poses[pour_b, 3:], axis=1)), 1.0)


def test_pouring_labels_follow_the_order_of_the_visits() -> None:
    rng = np.random.default_rng(5)
    objects = factory.random_objects(rng, ("B", "C"))
    demo = factory.pouring_demonstration(rng, objects, ("C", "B"), 4, 3)
    runs = [
        str(label)
        for i, label in enumerate(demo.labels)
        if label and (i == 0 or demo.labels[i - 1] != label)
    ]
    assert runs == ["pour:C", "pour:B"]
    assert demo.length == 1 + 2 * (3 + 4) + 3


def test_flipped_signs_keep_the_rotations() -> None:
    rng = np.random.default_rng(6)
    demo = factory.random_demonstration(rng, 20, ("B",))
    flipped = factory.with_flipped_signs(rng, demo)
    np.testing.assert_array_equal(flipped.poses[:, :3], demo.poses[:, :3])
    signs = np.sum(flipped.poses[:, 3:] * demo.poses[:, 3:], axis=1)
    np.testing.assert_allclose(np.abs(signs), 1.0, atol=1e-12)
    assert (signs < 0).any() and (signs > 0).any()
    whole = factory.with_flipped_signs(rng, demo, whole=True)
    np.testing.assert_array_equal(whole.poses[:, 3:], -demo.poses[:, 3:])
