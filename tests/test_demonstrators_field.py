"""The tracker's static metal field: its size, gradient, rotation and inverse."""

import dataclasses

import numpy as np
import pytest

from sim.demonstrators.field import (
    NO_FIELD,
    REALISTIC_GRADIENT,
    REALISTIC_RMS,
    STRESS,
    Field,
    displacement,
    distort,
    distort_objects,
    jacobian,
    rotation,
    undistort,
    undistort_objects,
)


def _table(count: int = 4000, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([rng.uniform(-1.0, 1.0, count), rng.uniform(-1.0, 1.0, count),
                            rng.uniform(0.0, 0.5, count)])


def test_the_field_has_its_rms_per_axis_and_its_gradient():
    field = Field(0.008, 1.0)
    np.testing.assert_allclose(np.sqrt(np.mean(displacement(_table(), field) ** 2, axis=0)),
                               0.008, rtol=0.2)
    grad = jacobian(_table(), field)
    # 2 pi RMS / wavelength is the RMS of the field's derivatives per axis (three unit waves)
    typical = np.sqrt(np.mean(np.sum(grad**2, axis=2), axis=0))
    np.testing.assert_allclose(typical, field.gradient, rtol=0.25)
    assert field.gradient == pytest.approx(2 * np.pi * 0.008)


def test_the_jacobian_is_the_derivative_of_the_displacement():
    field = STRESS
    points = _table(20, 1)
    step = 1e-6
    for axis in range(3):
        shift = np.zeros(3)
        shift[axis] = step
        numeric = (displacement(points + shift, field)
                   - displacement(points - shift, field)) / (2 * step)
        np.testing.assert_allclose(jacobian(points, field)[:, :, axis], numeric, atol=1e-6)


def test_realistic_limits_and_the_stress_field():
    assert Field(REALISTIC_RMS, 2 * np.pi * REALISTIC_RMS / REALISTIC_GRADIENT).realistic
    assert not Field(0.02, 10.0).realistic  # too large
    assert not Field(0.005, 0.3).realistic  # too steep: gradient 0.10
    assert STRESS.gradient == pytest.approx(0.30, abs=0.01) and not STRESS.realistic
    assert NO_FIELD.realistic and not NO_FIELD.present
    with pytest.raises(ValueError, match="wavelength"):
        Field(0.01, 0.0)


def test_a_field_rotates_orientations_by_half_its_curl():
    points = _table(50, 2)
    turn = rotation(points, STRESS)
    grad = jacobian(points, STRESS)
    antisymmetric = 0.5 * (grad - np.transpose(grad, (0, 2, 1)))
    np.testing.assert_allclose(turn[:, 0], antisymmetric[:, 2, 1])
    assert np.degrees(np.linalg.norm(turn, axis=1)).mean() > 3.0  # a steep field turns a lot
    poses = np.column_stack([points, np.ones(50), np.zeros((50, 3))])
    read = distort(poses, STRESS)
    assert np.abs(read[:, 3:] - poses[:, 3:]).max() > 0.01


@pytest.mark.parametrize("field", [STRESS, Field(0.008, 1.0)])
def test_undistort_inverts_distort(field):
    rng = np.random.default_rng(3)
    quaternions = rng.normal(size=(60, 4))
    quaternions /= np.linalg.norm(quaternions, axis=1, keepdims=True)
    poses = np.column_stack([_table(60, 3), quaternions])
    back = undistort(distort(poses, field), field)
    np.testing.assert_allclose(back[:, :3], poses[:, :3], atol=1e-6)
    np.testing.assert_allclose(np.abs(np.sum(back[:, 3:] * poses[:, 3:], axis=1)), 1.0,
                               atol=1e-9)
    objects = {"B": (0.3, -0.1, 0.0, 0.0), "C": (0.4, 0.2, 0.0, 0.3)}
    read = distort_objects(objects, field)
    assert all(read[n][2] == objects[n][2] for n in objects)  # z stays the table's
    restored = undistort_objects(read, field)
    for name in objects:
        np.testing.assert_allclose(restored[name], objects[name], atol=1e-6)


def test_without_a_field_nothing_moves_and_a_too_steep_one_is_refused():
    poses = np.column_stack([_table(10, 4), np.ones(10), np.zeros((10, 3))])
    np.testing.assert_array_equal(distort(poses, NO_FIELD), poses)
    np.testing.assert_array_equal(undistort(poses, NO_FIELD), poses)
    steep = dataclasses.replace(STRESS, rms=0.2)  # gradient 2: no fixed-point inverse
    with pytest.raises(ValueError, match="cannot be inverted"):
        undistort(poses, steep)
