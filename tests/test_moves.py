"""Tests of deduction.moves: Hermite curves and move errors from the tables."""

import numpy as np
import pytest

from deduction.moves import gram_tables, hermite_curve, moment_tables, move_error, move_error_rows


def test_hermite_meets_its_ends_and_slopes():
    rng = np.random.default_rng(0)
    p0, v0, p1, v1 = rng.normal(size=(4, 7))
    curve = hermite_curve(p0, v0, p1, v1, 3, 11)
    np.testing.assert_allclose(curve[0], p0)
    np.testing.assert_allclose(curve[-1], p1)
    fine = hermite_curve(p0, v0 / 1000, p1, v1 / 1000, 0, 8000)  # 1000 times finer sampling
    np.testing.assert_allclose((fine[1] - fine[0]) * 1000, v0, atol=1e-2)
    np.testing.assert_allclose((fine[-1] - fine[-2]) * 1000, v1, atol=1e-2)


@pytest.mark.parametrize("seed", range(4))
def test_table_move_error_equals_the_direct_sum(seed):
    rng = np.random.default_rng(seed)
    validating = rng.normal(size=(15, 7))
    b, c = moment_tables(validating)
    gram = gram_tables(15)
    for t0, t1 in [(0, 14), (2, 5), (3, 4), (6, 7), (1, 13), (4, 6)]:
        p0, v0, p1, v1 = rng.normal(size=(4, 7))
        direct = 0.0
        for t in range(t0 + 1, t1):
            tau, h = (t - t0) / (t1 - t0), t1 - t0
            curve = ((2 * tau**3 - 3 * tau**2 + 1) * p0 + (tau**3 - 2 * tau**2 + tau) * h * v0
                     + (-2 * tau**3 + 3 * tau**2) * p1 + (tau**3 - tau**2) * h * v1)  # fmt: skip
            direct += float(np.sum((validating[t] - curve) ** 2))
        assert move_error(b, c, gram, t0, t1, p0, v0, p1, v1) == pytest.approx(
            direct, rel=1e-10, abs=1e-12
        )


def test_a_move_along_the_curve_has_no_error():
    rng = np.random.default_rng(5)
    p0, v0, p1, v1 = rng.normal(size=(4, 7))
    validating = hermite_curve(p0, v0, p1, v1, 0, 9)
    b, c = moment_tables(validating)
    assert abs(move_error(b, c, gram_tables(10), 0, 9, p0, v0, p1, v1)) < 1e-12


def test_move_error_from_rows_is_the_same_number():
    rng = np.random.default_rng(7)
    validating = rng.normal(size=(12, 7))
    b, c = moment_tables(validating)
    gram = gram_tables(12)
    starts, ends = rng.normal(size=(2, 3, 7)), rng.normal(size=(2, 4, 7))
    for t0, t1 in [(0, 11), (2, 9), (5, 6), (3, 5)]:
        for r0 in range(3):
            for r1 in range(4):
                exact = move_error(b, c, gram, t0, t1, starts[0, r0], starts[1, r0], ends[0, r1],
                                   ends[1, r1])  # fmt: skip
                rows = move_error_rows(b, c, gram, t0, t1, starts[0], starts[1], r0, ends[0],
                                       ends[1], r1)  # fmt: skip
                assert rows == exact
