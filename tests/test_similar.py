"""Tests of deduction.similar: the shared-pass tables against the per-candidate reference."""

import numpy as np
import pytest
import spec_reference as ref

from deduction.similar import similar_tables


def _trajectory(rng, length):
    poses = np.cumsum(rng.normal(scale=0.3, size=(length, 7)), axis=0)
    return poses


@pytest.mark.parametrize("seed", range(6))
def test_tables_equal_the_reference_recursion(seed):
    rng = np.random.default_rng(seed)
    validating = _trajectory(rng, int(rng.integers(5, 12)))
    path = _trajectory(rng, int(rng.integers(3, 14)))
    m = int(rng.integers(1, 4))
    error, first, second, before_last, last = similar_tables(path, validating, m, 10**6, np.inf)
    for n in range(len(validating)):
        for l in range(len(validating)):
            if l - n + 1 < m:
                assert error[n, l] == np.inf
                continue
            found = ref.match(path, validating[n : l + 1])
            if not np.isfinite(found.error):
                assert error[n, l] == np.inf
                continue
            assert error[n, l] == pytest.approx(found.error, rel=1e-12)
            assert first[n, l] == found.path[0] and last[n, l] == found.path[-1]
            if l > n:
                assert second[n, l] == found.path[1] and before_last[n, l] == found.path[-2]
            else:
                assert second[n, l] == first[n, l] and before_last[n, l] == last[n, l]


def test_ties_go_to_the_smallest_index():
    validating = np.zeros((3, 7))
    path = np.zeros((6, 7))  # every cell costs 0: every path ties
    error, first, second, before_last, last = similar_tables(path, validating, 2, 10, np.inf)
    assert error[0, 2] == 0.0
    assert (first[0, 2], second[0, 2], before_last[0, 2], last[0, 2]) == (0, 1, 1, 2)
    np.testing.assert_array_equal(ref.match(path, validating).path, (0, 1, 2))


def test_bound_and_length_limit_only_drop_candidates_above_them():
    rng = np.random.default_rng(11)
    validating, path = _trajectory(rng, 14), _trajectory(rng, 16)
    full = similar_tables(path, validating, 2, 100, np.inf)[0]
    bound = float(np.median(full[np.isfinite(full)]))
    pruned = similar_tables(path, validating, 2, 6, bound)[0]
    kept = np.isfinite(pruned)
    np.testing.assert_array_equal(pruned[kept], full[kept])
    lengths = np.arange(14)[None, :] - np.arange(14)[:, None] + 1
    assert (full[~kept & (lengths <= 6) & (lengths >= 2)] > bound).all()
    assert not kept[lengths > 6].any()
    for row in full:
        assert np.all(np.diff(row[np.isfinite(row)]) >= 0)  # E_sim never decreases with l


def test_candidate_longer_than_the_training_cannot_be_followed():
    validating = np.zeros((9, 7))
    path = np.zeros((4, 7))
    error = similar_tables(path, validating, 2, 100, np.inf)[0]
    assert np.isfinite(error[0, 3]) and error[0, 4] == np.inf
