"""Tests of deduction.similar (and its dense form, deduction.similar_dense): the shared-pass
tables against the per-candidate reference."""

import numpy as np
import pytest
import spec_reference as ref

from deduction.distances import squared_distances
from deduction.similar import similar_rows
from deduction.similar_dense import invalid_candidates, similar_lockstep, similar_tables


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


@pytest.mark.parametrize("seed", range(5))
def test_shared_limit_and_pruned_cells_give_the_maximum_below_the_bound(seed):
    # E_D = max over training paths; cells and candidates above the bound are cut, and a path's
    # cut ends the passes of the others: below the bound the values must be exact.
    rng = np.random.default_rng(100 + seed)
    phases = rng.uniform(0, 6, 7)

    def smooth(length, speed):  # the same smooth curve at another speed: many near-ties
        t = np.arange(length)[:, None] * speed
        return np.sin(0.25 * t + phases) + rng.normal(scale=0.05, size=(length, 7))

    validating = smooth(24, 1.0)
    paths = [smooth(int(rng.integers(30, 50)), float(rng.uniform(0.3, 0.5))) for _ in range(3)]
    m = 2
    tables = [similar_tables(p, validating, m, 10**6, np.inf) for p in paths]
    worst = np.max([t[0] for t in tables], axis=0)
    bound = float(np.quantile(worst[np.isfinite(worst)], 0.3))
    length = len(validating)
    limit = np.full(length, length, np.int64)
    delicate = np.zeros((length, length))
    indices = np.full((4, 3, length, length), -1, np.int32)
    lengths = np.array([len(p) for p in paths], np.int64)
    cost = np.full((3, length, lengths.max()), np.nan)  # padding must never be read
    for i, p in enumerate(paths):
        cost[i, :, : len(p)] = squared_distances(p, validating)
    similar_lockstep(cost, lengths, m, bound, limit, delicate, *indices)
    invalid_candidates(delicate, limit, m)
    expected = np.where(worst <= bound, worst, np.inf)
    np.testing.assert_array_equal(delicate, expected)
    kept = np.isfinite(expected)
    assert kept.sum() > 5 and (~kept & np.isfinite(worst)).sum() > 5
    for i in range(3):
        for j in range(4):
            np.testing.assert_array_equal(indices[j, i][kept], tables[i][1 + j][kept])


def test_a_bounded_column_reaches_four_half_samples_past_its_last_cell_below_the_bound():
    # P: 0 at rho 0..3, 0.5 at 4..6, 1 at 7; V: 0 then 1. With the bound 0.5 the first column
    # keeps rho 0..3; the only candidate within it jumps from rho 3 to 7 (the widest step).
    path = np.zeros((8, 7))
    path[4:7], path[7] = 0.5, 1.0
    validating = np.array([np.zeros(7), np.ones(7)])
    error, first, second, before_last, last = similar_tables(path, validating, 2, 10, 0.5)
    assert error[0, 1] == 0.0
    assert (first[0, 1], second[0, 1], before_last[0, 1], last[0, 1]) == (3, 7, 3, 7)


@pytest.mark.parametrize("seed", range(4))
def test_long_passes_with_exact_ties_follow_the_reference(seed):
    # Poses on a coarse integer grid, each held for 1-3 samples: equal costs everywhere, so the
    # four-wide window minima, the column argmins and the walk back along the path all meet
    # exact ties, in columns wide enough for the vector loop of whole windows.
    rng = np.random.default_rng(200 + seed)

    def held_grid(length):
        values = rng.integers(-1, 2, size=(length, 7)).astype(float)
        return np.repeat(values, rng.integers(1, 4, size=length), axis=0)

    validating, path = held_grid(8)[:16], held_grid(14)
    m = int(rng.integers(1, 4))
    error, first, second, before_last, last = similar_tables(path, validating, m, 10**6, np.inf)
    for n in range(len(validating)):
        for l in range(n + m - 1, len(validating)):
            found = ref.match(path, validating[n : l + 1])
            if not np.isfinite(found.error):
                assert error[n, l] == np.inf
                continue
            assert error[n, l] == found.error  # small integers: exact in floating point
            expected = (found.path[0], found.path[min(1, l - n)], found.path[max(-2, n - l - 1)],
                        found.path[-1])  # fmt: skip
            assert (first[n, l], second[n, l], before_last[n, l], last[n, l]) == expected


def test_a_pass_s_candidates_share_a_start_only_where_their_paths_meet():
    # Long passes over winding paths: later candidates of one start sample re-route their
    # optimal path to another start, or keep it; the start each cell carries forward must be
    # the reference path's start (first, second) either way.
    kept = rerouted = 0
    for seed in range(300, 304):
        rng = np.random.default_rng(seed)
        validating, path = _trajectory(rng, 24), _trajectory(rng, 30)
        error, first, second, _, _ = similar_tables(path, validating, 2, 10**6, np.inf)
        for n in range(len(validating)):
            for l in range(n + 1, len(validating)):
                found = ref.match(path, validating[n : l + 1])
                if not np.isfinite(found.error):
                    assert error[n, l] == np.inf
                    continue
                assert (first[n, l], second[n, l]) == (found.path[0], found.path[1])
                if l > n + 1 and np.isfinite(error[n, l - 1]):
                    same = (first[n, l], second[n, l]) == (first[n, l - 1], second[n, l - 1])
                    kept, rerouted = kept + same, rerouted + (not same)
    assert kept > 0 and rerouted > 0  # both happened


@pytest.fixture(scope="module")
def checked_rows():
    """:func:`similar_rows` compiled with bounds checks (the cached kernel has none)."""
    from numba import njit

    return njit(boundscheck=True)(similar_rows.py_func)


def test_a_column_left_empty_at_the_last_cell_reads_nothing_past_its_row(checked_rows):
    # The only cell of column 1 within the bound is the path's last one, so column 2's range
    # starts one past the row and is empty: the pass must end without reading there. Compiled
    # with bounds checks (the cached kernel has none), a read past the row raises IndexError.
    def checked(cost, lengths, m, bound, limit, delicate, *indices):  # the dense writes of it
        offsets, values, *rows = checked_rows(cost, lengths, m, bound, limit)
        for n in range(len(limit)):
            for at in range(offsets[n], offsets[n + 1]):
                l = n + m - 1 + at - offsets[n]
                delicate[n, l] = values[at]
                for dense, row in zip(indices, rows, strict=True):
                    dense[:, n, l] = row[:, at]

    path = np.array([[5.0] * 7, [4.0] * 7, [3.0] * 7, [0.0] * 7])  # only the last is near V[0]
    validating = np.array([[0.0] * 7, [9.0] * 7, [9.0] * 7])
    cost = squared_distances(path, validating)[None]
    lengths = np.array([len(path)], np.int64)
    limit = np.full(len(validating), len(validating), np.int64)
    delicate = np.full((3, 3), np.inf)
    indices = [np.full((1, 3, 3), -1, np.int32) for _ in range(4)]
    checked(cost, lengths, 1, 1.0, limit, delicate, *indices)
    assert delicate[0, 0] == 0.0 and indices[3][0, 0, 0] == 3  # V[0] on P[3]
    assert limit[0] == 1  # V[0..1] is above the bound: the pass ended after one sample


def test_still_due_sums_the_row_minima_up_to_the_first_candidate():
    from deduction.distances import row_minima
    from deduction.similar import still_due

    rng = np.random.default_rng(7)
    cost = rng.uniform(size=(2, 9, 6))
    lengths = np.array([6, 4], np.int64)
    cost[1, :, 4:] = np.nan  # padding: never read
    floor = row_minima(cost, lengths, np.ones(9, np.bool_))
    np.testing.assert_array_equal(floor[0], cost[0].min(axis=1))
    np.testing.assert_array_equal(floor[1], cost[1, :, :4].min(axis=1))
    rows = np.arange(9) % 3 == 0
    some = row_minima(cost, lengths, rows)
    np.testing.assert_array_equal(some[:, rows], floor[:, rows])
    assert (some[:, ~rows] == 0).all()
    m = 4
    ahead = np.full((2, m), -1.0)
    for n in (0, 3, 7, 8):  # the last two: samples past the end are cut off
        still_due(floor, n, m, ahead)
        for j in range(m):
            due = floor[:, n + j + 1 : min(n + m, 9)].sum(axis=1)
            np.testing.assert_allclose(ahead[:, j], due, rtol=1e-15, atol=0)


@pytest.mark.parametrize("seed", range(6))
def test_the_cut_before_m_samples_keeps_every_candidate_below_the_bound_exact(seed):
    # m of 3-7 samples and a bound in the lower part of the candidates: cells of the first m
    # columns are cut against the bound minus the least cost still due, which must drop no
    # candidate at or below the bound nor change its value or path (near-ties everywhere).
    rng = np.random.default_rng(400 + seed)
    phases = rng.uniform(0, 6, 7)

    def smooth(length, speed):
        t = np.arange(length)[:, None] * speed
        return np.sin(0.25 * t + phases) + rng.normal(scale=0.05, size=(length, 7))

    validating = smooth(30, 1.0)
    paths = [smooth(int(rng.integers(30, 60)), float(rng.uniform(0.3, 0.6))) for _ in range(3)]
    m = int(rng.integers(3, 8))
    tables = [similar_tables(p, validating, m, 10**6, np.inf) for p in paths]
    worst = np.max([t[0] for t in tables], axis=0)
    for quantile in (0.05, 0.3):
        bound = float(np.quantile(worst[np.isfinite(worst)], quantile))
        length = len(validating)
        limit = np.full(length, length, np.int64)
        delicate = np.zeros((length, length))
        indices = np.full((4, 3, length, length), -1, np.int32)
        lengths = np.array([len(p) for p in paths], np.int64)
        cost = np.full((3, length, lengths.max()), np.nan)
        for i, p in enumerate(paths):
            cost[i, :, : len(p)] = squared_distances(p, validating)
        similar_lockstep(cost, lengths, m, bound, limit, delicate, *indices)
        invalid_candidates(delicate, limit, m)
        expected = np.where(worst <= bound, worst, np.inf)
        np.testing.assert_array_equal(delicate, expected)
        kept = np.isfinite(expected)
        assert kept.sum() > 3 and (~kept & np.isfinite(worst)).sum() > 3
        for i in range(3):
            for j in range(4):
                np.testing.assert_array_equal(indices[j, i][kept], tables[i][1 + j][kept])


@pytest.mark.parametrize("seed", range(8))
def test_passes_in_blocks_give_the_rows_of_passes_one_at_a_time(seed, checked_rows):
    # Consecutive start samples advancing together (large tables) must give every output bit
    # for bit as one pass at a time: passes that start late, end early on the bound, on an
    # empty range or on their limit, or never start, in blocks that do not divide L. Near-ties
    # (one smooth curve at several speeds) and exact ties (a held integer grid) both; the
    # blocks run with bounds checks, so a read past a pass's own state fails.
    rng = np.random.default_rng(500 + seed)
    length = int(rng.integers(20, 40))
    if seed % 2:
        phases = rng.uniform(0, 6, 7)
        curve = lambda n, speed: np.sin(0.25 * speed * np.arange(n)[:, None] + phases)  # noqa: E731
        validating = curve(length, 1.0) + rng.normal(scale=0.05, size=(length, 7))
        paths = [curve(int(rng.integers(25, 60)), float(rng.uniform(0.3, 0.6)))
                 + rng.normal(scale=0.05, size=(1, 7)) for _ in range(3)]  # fmt: skip
    else:
        grid = lambda n: np.repeat(rng.integers(-1, 2, size=(n, 7)).astype(float),  # noqa: E731
                                   rng.integers(1, 4, size=n), axis=0)  # fmt: skip
        validating = grid(length)[:length]
        length = len(validating)
        paths = [grid(int(rng.integers(12, 30))) for _ in range(3)]
    lengths = np.array([len(p) for p in paths], np.int64)
    cost = np.full((3, length, lengths.max()), np.nan)  # padding must never be read
    for i, p in enumerate(paths):
        cost[i, :, : len(p)] = squared_distances(p, validating)
    m = int(rng.integers(1, 6))
    unbounded = similar_rows(cost, lengths, m, np.inf, np.full(length, length, np.int64), 1)
    finite = unbounded[1][np.isfinite(unbounded[1])]
    bound = float(np.quantile(finite, 0.4)) if seed % 4 < 2 and finite.size else np.inf
    limit = np.minimum(np.arange(length) + rng.integers(0, length, size=length), length)
    limit[rng.random(length) < 0.2] = 0  # passes that never start
    expected_limit = limit.astype(np.int64)
    expected = similar_rows(cost, lengths, m, bound, expected_limit, 1)
    for block in (2, 3, 8, length + 5):
        got_limit = limit.astype(np.int64)
        got = checked_rows(cost, lengths, m, bound, got_limit, block)
        np.testing.assert_array_equal(got_limit, expected_limit)
        for want, have in zip(expected, got, strict=True):
            np.testing.assert_array_equal(have, want)
    assert expected[0][-1] > 0  # some candidates were computed


def test_large_tables_advance_passes_in_blocks():
    from deduction.similar import BLOCK_FROM_BYTES, PASS_BLOCK, pass_block

    assert PASS_BLOCK > 1
    assert pass_block(BLOCK_FROM_BYTES - 1) == 1
    assert pass_block(BLOCK_FROM_BYTES) == PASS_BLOCK
