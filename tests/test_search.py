"""Tests of deduction.search and deduction.move_bounds: the free-start and cubic move bounds, the
early stop and the shared terms."""

import demo_factory as factory
import numpy as np
import pytest

from deduction.keys import end_keys_rows, key_poses_rows, shared_ends_rows, start_keys_rows
from deduction.move_bounds import (
    MIN_BOUND_SAMPLES,
    MOVE_BOUND_MARGIN,
    _free_start_bound,
    cubic_bound,
    cubic_inverses,
    free_start_terms,
)
from deduction.moves import gram_tables, moment_tables, move_error
from deduction.preprocess import prepare
from deduction.search import dynamic_program
from deduction.validation import MoveTables, similar_for

N_TRAINING = 3


def _setup(seed: int, length: int = 30):
    rng = np.random.default_rng(seed)
    validating = np.cumsum(rng.normal(scale=0.2, size=(length, 7)), axis=0)
    b, c = moment_tables(validating)
    gram = gram_tables(length)
    p1 = rng.normal(size=(N_TRAINING, 7))
    v1 = rng.normal(scale=0.1, size=(N_TRAINING, 7))
    return rng, validating, b, c, gram, p1, v1


def _bound(b, c, gram, t0, t1, p1, v1, so_far=0.0, best=np.inf):
    side = np.empty(N_TRAINING)
    g_side = np.empty((N_TRAINING, 7, 2))
    value = _free_start_bound(b, c, gram, t0, t1, p1, v1, side, g_side, so_far, best)
    return value, side, g_side


def _least_free_start(b, c, gram, t0, t1, p1, v1) -> float:
    """Least error over (p0, v0) by least squares on the 2x2 normal equations per component."""
    g = gram[t1 - t0]
    total = c[t0, t1]
    for k in range(7):
        x = np.array([p1[k], v1[k]])
        bk = b[t0, t1, k]
        rhs = bk[:2] - g[:2, 2:] @ x
        y = np.linalg.solve(g[:2, :2], rhs)
        total += -2.0 * x @ bk[2:] + x @ g[2:, 2:] @ x - rhs @ y
    return total


@pytest.mark.parametrize("seed", range(5))
def test_bound_is_the_maximum_of_the_least_free_start_errors(seed):
    _, _, b, c, gram, p1, v1 = _setup(seed)
    t0, t1 = 3, 3 + MIN_BOUND_SAMPLES + 2 * seed
    value, _, _ = _bound(b, c, gram, t0, t1, p1, v1)
    wanted = max(_least_free_start(b, c, gram, t0, t1, p1[i], v1[i]) for i in range(N_TRAINING))
    # lowered by the margin, which covers rounding: the least squares' value less margin · c
    assert value == pytest.approx(wanted - MOVE_BOUND_MARGIN * c[t0, t1], rel=1e-9, abs=1e-12)
    assert value < wanted


@pytest.mark.parametrize("seed", range(5))
def test_free_start_terms_give_the_least_error_of_each_end(seed):
    # the quadratic in (p1, v1) is the least squares' least error, for any end
    rng, _, b, c, gram, p1, v1 = _setup(seed)
    t0, t1 = 2, 2 + MIN_BOUND_SAMPLES + 3 * seed
    linear = np.empty((7, 2))
    usable, s00, s01, s11, constant = free_start_terms(b, c, gram, t0, t1, linear)
    assert usable
    for i in range(N_TRAINING):
        x, v = p1[i], v1[i]
        value = constant + np.sum(s00 * x * x + 2 * s01 * x * v + s11 * v * v
                                  - 2 * (linear[:, 0] * x + linear[:, 1] * v))  # fmt: skip
        wanted = _least_free_start(b, c, gram, t0, t1, x, v) - MOVE_BOUND_MARGIN * c[t0, t1]
        assert value == pytest.approx(wanted, rel=1e-9, abs=1e-12)
    assert not free_start_terms(b, c, gram, t0, t0 + MIN_BOUND_SAMPLES - 1, linear)[0]


@pytest.mark.parametrize("seed", range(5))
def test_bound_is_below_the_error_of_every_start(seed):
    rng, _, b, c, gram, p1, v1 = _setup(seed)
    t0, t1 = 2, 14
    value, _, _ = _bound(b, c, gram, t0, t1, p1, v1)
    for _ in range(20):
        p0, v0 = rng.normal(size=7), rng.normal(scale=0.1, size=7)
        worst = max(move_error(b, c, gram, t0, t1, p0, v0, p1[i], v1[i]) for i in range(3))
        assert worst >= value - 1e-9


@pytest.mark.parametrize("seed", range(5))
def test_the_cubic_bound_is_the_least_squares_cubic_below_every_move(seed):
    # the best cubic through the move's samples (numpy's least squares on the samples
    # themselves), lowered by the margin; below the free-start bound of any end, so below
    # every move error; 0 for moves too short for a cubic to miss
    rng, validating, b, c, gram, p1, v1 = _setup(seed, length=60)
    inverses = cubic_inverses(gram)
    for t0, t1 in ((2, 2 + MIN_BOUND_SAMPLES + 1 + seed), (1, 40 + seed), (0, 59)):
        value = cubic_bound(b[t0], t1, c[t0, t1], inverses, t1 - t0)
        tau = np.arange(1, t1 - t0)[:, None] ** np.arange(4)[None, :]
        samples = validating[t0 + 1 : t1]
        residual = samples - tau @ np.linalg.lstsq(tau, samples, rcond=None)[0]
        wanted = float(np.sum(residual**2)) - MOVE_BOUND_MARGIN * c[t0, t1]
        assert value == pytest.approx(max(wanted, 0.0), rel=1e-7, abs=1e-10)
        free, _, _ = _bound(b, c, gram, t0, t1, p1, v1)
        assert value <= free + 1e-12
        for _ in range(10):
            p0, v0 = rng.normal(size=7), rng.normal(scale=0.1, size=7)
            assert move_error(b, c, gram, t0, t1, p0, v0, p1[0], v1[0]) >= value
    assert cubic_bound(b[3], 3 + MIN_BOUND_SAMPLES, c[3, 3 + MIN_BOUND_SAMPLES], inverses,
                       MIN_BOUND_SAMPLES) == pytest.approx(0.0, abs=1e-9)  # fmt: skip


def test_short_moves_have_no_bound_but_their_side_terms():
    _, _, b, c, gram, p1, v1 = _setup(0)
    t0 = 5
    value, side, g_side = _bound(b, c, gram, t0, t0 + MIN_BOUND_SAMPLES - 1, p1, v1)
    assert value == 0.0
    full, full_side, full_g = _bound(b, c, gram, t0, t0 + MIN_BOUND_SAMPLES + 3, p1, v1)
    assert full > 0.0 and np.all(np.isfinite(side)) and np.all(np.isfinite(g_side))


@pytest.mark.parametrize("seed", range(5))
def test_side_terms_rebuild_the_exact_move_error(seed):
    # what dynamic_program adds per predecessor: c + own terms of (p0, v0) + side + cross terms
    rng, _, b, c, gram, p1, v1 = _setup(seed)
    t0, t1 = 4, 19
    _, side, g_side = _bound(b, c, gram, t0, t1, p1, v1)
    g = gram[t1 - t0]
    p0, v0 = rng.normal(size=7), rng.normal(scale=0.1, size=7)
    for i in range(N_TRAINING):
        own = sum(-2.0 * (p0[k] * b[t0, t1, k, 0] + v0[k] * b[t0, t1, k, 1])
                  + g[0, 0] * p0[k] ** 2 + 2 * g[0, 1] * p0[k] * v0[k] + g[1, 1] * v0[k] ** 2
                  for k in range(7))  # fmt: skip
        cross = float(np.sum(p0 * g_side[i, :, 0] + v0 * g_side[i, :, 1]))
        exact = move_error(b, c, gram, t0, t1, p0, v0, p1[i], v1[i])
        assert c[t0, t1] + own + side[i] + cross == pytest.approx(exact, rel=1e-9, abs=1e-12)


@pytest.mark.parametrize("seed", range(5))
def test_early_stop_only_once_the_best_is_reached(seed):
    _, _, b, c, gram, p1, v1 = _setup(seed)
    t0, t1 = 1, 20
    full, _, _ = _bound(b, c, gram, t0, t1, p1, v1)
    alone = [np.repeat(x[:1], N_TRAINING, axis=0) for x in (p1, v1)]
    first_only = _bound(b, c, gram, t0, t1, *alone)[0]  # the first demonstration's own bound
    so_far = 1.5
    for best in (so_far + 0.5 * first_only, so_far + full, so_far + 2 * full + 1):
        value, _, _ = _bound(b, c, gram, t0, t1, p1, v1, so_far, best)
        if so_far + full >= best:  # the caller skips these predecessors: it must see so too
            assert so_far + value >= best and value <= full
        else:
            assert value == full


def _program_inputs(seed: int):
    """The dynamic program's inputs for demonstration 0 of a seeded 30 Hz pouring input."""
    rng = np.random.default_rng(seed)
    demos = factory.pouring_demonstrations(rng, 4, ("B", "C"), (6, 8), (3, 4), rate=30.0)
    prepared = prepare(demos, 0.2, True)
    validating = prepared.scaled_poses[0]
    tables = similar_for(prepared, 0, len(validating), np.inf)
    start_of, start_sample, start_object, start_candidate, start_offsets = start_keys_rows(
        tables.first, tables.second, tables.delicate, tables.row_offsets
    )
    end_of, end_sample, end_object, end_candidate, end_offsets = end_keys_rows(
        tables.before_last, tables.last, tables.delicate, tables.row_offsets, tables.row_start
    )
    start = key_poses_rows(tables.paths, tables.first, tables.second, start_object,
                           start_candidate, True)  # fmt: skip
    end = key_poses_rows(tables.paths, tables.before_last, tables.last, end_object,
                         end_candidate, False)  # fmt: skip
    ends = shared_ends_rows(tables.first, tables.second, start_object, start_sample,
                            start_candidate, *start)  # fmt: skip
    moves = MoveTables.of(validating)
    return (validating, tables.delicate, tables.row_offsets, start_of, start_offsets,
            *start), ends, (
        end_of, end_sample, end_offsets, *end, moves.gram, prepared.min_samples, np.inf,
    )  # fmt: skip


@pytest.mark.parametrize("seed", range(3))
def test_shared_bound_terms_change_no_choice(seed):
    # the same program with every (key, demonstration) end its own id: nothing shared
    head, ends, tail = _program_inputs(seed)
    shared = dynamic_program(*head, *ends, *tail)
    pose, velocity = head[-2], head[-1]
    alone = (np.arange(pose.shape[0] * pose.shape[1]).reshape(pose.shape[:2]),
             pose.reshape(-1, 7).copy(), velocity.reshape(-1, 7).copy())  # fmt: skip
    assert len(ends[1]) < len(alone[1])
    for a, b in zip(shared, dynamic_program(*head, *alone, *tail), strict=True):
        np.testing.assert_array_equal(a, b)


def test_last_totals_are_the_full_sums_at_or_below_the_bound_and_inf_above():
    from deduction.search import last_totals

    rng = np.random.default_rng(21)
    validating = rng.normal(size=(30, 7))
    b, c = moment_tables(validating)
    gram = gram_tables(30)
    end_sample = rng.integers(0, 28, size=40)
    end_pose, end_velocity = rng.normal(size=(40, 3, 7)), rng.normal(size=(40, 3, 7))
    accumulated = rng.random(40) * 50.0
    accumulated[::7] = np.inf  # unreachable keys
    rest = np.zeros(7)  # the last move ends at V[L-1] with velocity 0
    last = np.array([max(move_error(b, c, gram, int(end_sample[key]), 29, end_pose[key, i],
                                    end_velocity[key, i], validating[29], rest)
                         for i in range(3)) for key in range(40)])
    full = accumulated + last
    for bound in (np.inf, float(np.median(full[np.isfinite(full)])), float(full.min()), 0.0):
        totals = last_totals(validating, end_sample, end_pose, end_velocity, gram, accumulated,
                             bound)
        kept = full <= bound
        np.testing.assert_array_equal(totals[kept], full[kept])
        assert np.isinf(totals[~kept]).all()
        if kept.any():
            assert int(np.argmin(totals)) == int(np.argmin(full))
