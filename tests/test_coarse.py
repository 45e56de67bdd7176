"""Tests of deduction.coarse: the upper bound of E*(V) from the search at a coarser rate."""

import demo_factory as factory
import numpy as np
import pytest
import spec_reference as ref

from deduction import validation
from deduction.coarse import (
    coarse_factor,
    decimated,
    mapped_segments,
    motion_index_error,
)
from deduction.preprocess import prepare
from deduction.validation import TrainingPaths, coarse_rate_error, validate


def test_the_factor_takes_the_rate_to_30_hz_or_just_above():
    assert [coarse_factor(r) for r in (10.0, 30.0, 59.9, 60.0, 100.0, 120.0, 240.0)] == [
        1, 1, 1, 2, 3, 4, 8]  # fmt: skip


@pytest.mark.parametrize("factor", [2, 3, 4])
def test_mapped_segments_are_a_motion_index_of_the_fine_samples(factor):
    rng = np.random.default_rng(factor)
    fine_m = 9
    coarse_m = -(-fine_m // factor)
    shifted = 0
    for _ in range(50):
        length = int(rng.integers(40, 80))
        coarse_length = -(-length // factor)
        segments, n = [], int(rng.integers(0, 3))
        while n + coarse_m - 1 < coarse_length:
            l = int(rng.integers(n + coarse_m - 1, min(n + 3 * coarse_m, coarse_length)))
            segments.append((n, l, int(rng.integers(0, 3))))
            n = l + 1 + int(rng.integers(0, 3))
        fine = mapped_segments(tuple(segments), factor, length, fine_m)
        assert [s for _, _, s in fine] == [s for _, _, s in segments]
        assert all(l - n + 1 >= fine_m and l < length for n, l, _ in fine)
        pairs = zip(fine[:-1], segments[:-1], strict=True)
        assert all(n == factor * cn for (n, _, _), (cn, _, _) in pairs)
        assert all(b[0] > a[1] for a, b in zip(fine[:-1], fine[1:-1], strict=False))
        if len(fine) > 1 and fine[-1][0] <= fine[-2][1]:  # the cut last one moved onto its
            shifted += 1  # predecessor: no motion index (its error is inf, tested below)
        else:
            assert all(b[0] > a[1] for a, b in zip(fine, fine[1:], strict=False))
    assert shifted < 25


def test_decimation_keeps_every_kth_sample_and_divides_m():
    demos = factory.pouring_demonstrations(np.random.default_rng(1), 3, ("B",), (20, 26), (8, 12),
                                           rate=60.0)  # fmt: skip
    prepared = prepare(demos, 0.3, True)
    coarse = decimated(prepared, 2)
    assert coarse.min_samples == -(-prepared.min_samples // 2) and coarse.rate == 30.0
    for fine, every in zip(prepared.scaled_poses, coarse.scaled_poses, strict=True):
        np.testing.assert_array_equal(every, fine[::2])


@pytest.mark.parametrize("seed", range(4))
def test_the_error_of_a_motion_index_is_the_reference_objective(seed):
    rng = np.random.default_rng(seed)
    demos = factory.pouring_demonstrations(rng, 3, ("B", "C"), (3, 5), (1, 3), True)
    prepared = prepare(demos, 0.2, True)
    reference = ref.prepare(demos, 0.2, True)
    for v in range(3):
        table = ref.delicate_table(reference, v)
        _, best = ref.optimum(reference, v, table)
        training = TrainingPaths.of(prepared, v)
        for segments in (tuple(best), tuple(best[:1])):
            expected = ref.objective(reference, v, segments, table)
            got = motion_index_error(prepared, v, segments, training.paths, training.lengths)
            assert got == pytest.approx(expected, rel=1e-9, abs=1e-12)


def test_an_error_is_infinite_for_what_is_no_motion_index():
    demos = factory.pouring_demonstrations(np.random.default_rng(3), 3, ("B",), (3, 5), (1, 3))
    prepared = prepare(demos, 0.2, True)
    training = TrainingPaths.of(prepared, 0)
    m = prepared.min_samples
    for segments in ((), ((0, m - 2, 0),), ((0, m, 0), (m, 2 * m + 1, 0))):
        assert motion_index_error(prepared, 0, segments, training.paths,
                                  training.lengths) == np.inf  # fmt: skip


@pytest.mark.parametrize("seed", range(3))
def test_the_coarse_bound_is_above_the_optimum_and_changes_no_choice(seed, monkeypatch):
    rng = np.random.default_rng(20 + seed)
    demos = factory.pouring_demonstrations(rng, 3, ("B", "C"), (20, 26), (8, 12), True,
                                           rate=60.0)  # fmt: skip
    prepared = prepare(demos, 0.3, True)
    monkeypatch.setattr(validation, "COARSE_FROM_FACTOR", 2)  # the coarse search at 60 Hz too
    with_bound = [validate(prepared, v) for v in range(3)]
    for v, result in enumerate(with_bound):
        upper = coarse_rate_error(prepared, v, TrainingPaths.of(prepared, v))
        assert np.isfinite(upper) and upper >= result.total_error * (1 - 1e-12)
    monkeypatch.setattr(validation, "coarse_rate_solution", lambda *args: None)
    for v, result in enumerate(with_bound):
        alone = validate(prepared, v)
        assert alone.total_error == pytest.approx(result.total_error, rel=1e-12)
        assert alone.segments == result.segments


def test_no_coarse_search_at_30_hz():
    demos = factory.pouring_demonstrations(np.random.default_rng(4), 3, ("B",), rate=30.0)
    prepared = prepare(demos, 0.3, True)
    assert coarse_rate_error(prepared, 0, TrainingPaths.of(prepared, 0)) == np.inf


def test_the_polish_looks_around_every_mapped_start_and_end():
    from deduction.coarse import polish_limits

    segments = ((3, 12, 0), (20, 30, 1))
    limit = polish_limits(segments, 40, 2, 3)
    assert set(np.nonzero(limit[0])[0]) == {1, 2, 3, 4, 5, 11, 12, 13, 14, 15}  # its object
    assert set(np.nonzero(limit[1])[0]) == {11, 12, 13, 14, 15, 18, 19, 20, 21, 22, 29, 30, 31,
                                            32, 33}  # fmt: skip
    assert not limit[2].any()  # no mapped segment on object 2
    assert limit[0, 3] == 15 and limit[0, 13] == 33 and limit[1, 13] == 33
    assert limit[1, 20] == 33 and limit[1, 31] == 40
    assert all(limit[s, n] >= l + 1 for n, l, s in segments)  # the mapped index is among them
    assert (polish_limits(((0, 5, 0),), 6, 3, 1) <= 6).all()


@pytest.mark.parametrize("seed", range(3))
def test_the_polished_bound_lies_between_the_optimum_and_the_mapped_error(seed):
    from deduction.validation import MoveTables, coarse_rate_solution, polished_error

    rng = np.random.default_rng(20 + seed)
    demos = factory.pouring_demonstrations(rng, 3, ("B", "C"), (20, 26), (8, 12), True,
                                           rate=60.0)  # fmt: skip
    prepared = prepare(demos, 0.3, True)
    for v in range(3):
        training = TrainingPaths.of(prepared, v)
        segments, mapped = coarse_rate_solution(prepared, v, training)
        moves = MoveTables.of(prepared.scaled_poses[v])
        polished = polished_error(prepared, v, segments, mapped * (1 + 1e-7), lambda: None,
                                  training, moves)  # fmt: skip
        exact = validate(prepared, v).total_error
        assert exact * (1 - 1e-12) <= polished <= mapped * (1 + 1e-7)
