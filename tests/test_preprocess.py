"""deduction.preprocess: the preprocessing of docs/method.md, checks across demonstrations."""

import numpy as np
import pytest

from deduction import BACKGROUND, Demonstration, DemonstrationError
from deduction.preprocess import continuous_quaternions, min_samples_for, prepare


def _demo(rng, length=10, names=("B",), rate=10.0):
    poses = np.hstack([rng.normal(size=(length, 3)), rng.normal(size=(length, 4))])
    poses[:, 3:] /= np.linalg.norm(poses[:, 3:], axis=1, keepdims=True)
    return Demonstration(poses, {n: tuple(rng.normal(size=4)) for n in names}, rate)


def test_continuity_flips_against_the_already_flipped_previous():
    q = np.array([[1.0, 0, 0, 0], [-1.0, 0, 0, 0], [-1.0, 0, 0, 0], [0.6, 0.8, 0, 0]])
    fixed = continuous_quaternions(q)
    np.testing.assert_array_equal(fixed[:, 0], [1.0, 1.0, 1.0, 0.6])
    assert (np.sum(fixed[1:] * fixed[:-1], axis=1) >= 0).all()


def test_whole_demonstration_flipped_to_demonstration_zero():
    rng = np.random.default_rng(0)
    a = _demo(rng)
    flipped = a.poses.copy()
    flipped[:, 3:] *= -1
    prepared = prepare([a, Demonstration(flipped, a.objects, a.rate)], 0.3, True)
    np.testing.assert_allclose(prepared.poses[1], prepared.poses[0])


def test_sigma_and_scaling_follow_spec():
    rng = np.random.default_rng(1)
    demos = [_demo(rng, 8), _demo(rng, 12)]
    prepared = prepare(demos, 0.3, True)
    positions = np.concatenate([d.poses[:, :3] for d in demos])
    centre = positions.mean(axis=0)
    sigma = np.sqrt(np.mean(np.sum((positions - centre) ** 2, axis=1)) / 3)
    assert prepared.sigma == pytest.approx(sigma, rel=1e-14)
    restored = prepared.scaled_poses[1][:, :3] * sigma + centre
    np.testing.assert_allclose(restored, demos[1].poses[:, :3])
    obj = demos[0].objects["B"]
    np.testing.assert_allclose(
        prepared.scaled_objects[0, 0, :3] * sigma + centre, obj[:3], rtol=0, atol=1e-12
    )
    assert prepared.scaled_objects[0, 0, 3] == obj[3]


def test_background_appended_once_at_origin():
    rng = np.random.default_rng(2)
    demos = [_demo(rng), _demo(rng)]
    assert prepare(demos, 0.3, True).names == ("B", BACKGROUND)
    assert prepare(demos, 0.3, False).names == ("B",)
    with_bg = [d.with_objects({**d.objects, BACKGROUND: (0, 0, 0, 0)}) for d in demos]
    prepared = prepare(with_bg, 0.3, True)
    assert prepared.names == ("B", BACKGROUND)
    np.testing.assert_array_equal(prepared.objects[:, 1], 0.0)


def test_object_index_is_the_order_of_the_first_demonstration():
    rng = np.random.default_rng(3)
    a = _demo(rng, names=("C", "B"))
    b = _demo(rng, names=("B", "C"))
    prepared = prepare([a, b], 0.3, False)
    assert prepared.names == ("C", "B")
    np.testing.assert_array_equal(prepared.objects[1, 0], b.objects["C"])


def test_m_is_the_ceiling_without_float_noise():
    assert min_samples_for(0.3, 30.0) == 9
    assert min_samples_for(0.3, 10.0) == 3
    assert min_samples_for(0.31, 10.0) == 4
    with pytest.raises(ValueError, match="min_duration"):
        min_samples_for(0.0, 30.0)


def test_refusals_name_the_demonstration():
    rng = np.random.default_rng(4)
    good = _demo(rng)
    with pytest.raises(ValueError, match="at least 2"):
        prepare([good], 0.3, True)
    with pytest.raises(ValueError, match="demonstration 1 .* Hz"):
        prepare([good, _demo(rng, rate=30.0)], 0.3, True)
    with pytest.raises(ValueError, match=r"demonstration 2 .*missing \['B'\]"):
        prepare([good, good, _demo(rng, names=("C",))], 0.3, True)
    with pytest.raises(DemonstrationError, match="demonstration 1 has 2 samples"):
        prepare([good, _demo(rng, length=2)], 0.3, True)
    with pytest.raises(ValueError, match="demonstration 1 is a"):
        prepare([good, "not a demonstration"], 0.3, True)  # type: ignore[list-item]
