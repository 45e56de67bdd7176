"""Tests of deduction.distances: the squared-distance tables and the samples passes read."""

import numpy as np

from deduction.distances import rows_read, squared_distances, squared_distances_into


def test_squared_distances_into_writes_the_table_in_place_and_leaves_the_padding():
    rng = np.random.default_rng(11)
    path, validating = rng.normal(size=(9, 7)), rng.normal(size=(5, 7))
    out = np.full((5, 12), -1.0)
    squared_distances_into(path, validating, out)
    expected = ((path[None, :, :] - validating[:, None, :]) ** 2).sum(axis=2)
    np.testing.assert_allclose(out[:, :9], expected, rtol=1e-15, atol=0)
    np.testing.assert_array_equal(out[:, :9], squared_distances(path, validating))
    assert (out[:, 9:] == -1.0).all()


def test_rows_read_are_those_of_every_pass_up_to_its_limit_or_reach():
    limit = np.array([0, 3, 0, 0, 0, 9, 0, 0, 0, 0], np.int64)
    np.testing.assert_array_equal(np.flatnonzero(rows_read(limit, 4)), [1, 2, 5, 6, 7, 8])
    np.testing.assert_array_equal(np.flatnonzero(rows_read(limit, 2)), [1, 2, 5, 6])
    assert rows_read(np.arange(1, 6, dtype=np.int64), 3).all()
