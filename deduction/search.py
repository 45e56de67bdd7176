"""The exact dynamic program over motion indices (eqs. 3.15, 3.16) with safe pruning.

States are delicate candidates ``(n, l, s)``; ``E_R(n, l, s) = E_D(n, l, s) + F(start key)``
where ``F`` is the best accumulated error of a predecessor plus the move into the key
(:mod:`deduction.keys`). Start samples are processed in increasing order, so every predecessor
(end sample ``l' < n``) is final when it is needed.

Predecessors are visited by end sample ``l'`` and, within one, in increasing accumulated error.
A lower bound of the move from ``l'`` that keeps the move's end pinned at the key's start pose
and velocity but frees its start (the best Hermite start for those samples) stops the visit as
soon as accumulated error plus bound reaches the best found; the per-demonstration maximum is
cut short the same way, and so is the bound itself (computed demonstration by demonstration, it
stops once the least accumulated error of that end sample plus its running maximum reaches the
best found). Before any key, a move whose best cubic through its samples (the same for every key,
:func:`deduction.move_bounds.cubic_bound`) plus the least accumulated error of its end sample
reaches every key's best is skipped whole: on a 120 Hz set this took a quarter off the
program. All only skip candidates that cannot be better: the optimum is exact. The free-start
bound is a quadratic in the key's start pose and velocity whose coefficients depend on the move
only (:mod:`deduction.move_bounds`, computed once per move), lowered by a margin far above its
rounding; the exact errors try first the demonstration whose bound was the largest, the
likeliest to end the maximum early (a maximum is the same in any order).

The keys of one start sample are visited together, end sample by end sample (each key still
sees the end samples in increasing order and keeps its own best, so every choice is the one of
a key-by-key visit): keys that agree on one training demonstration's path indices have the
same start pose and velocity for it (:func:`deduction.keys.shared_ends`), and the bound's terms
for that demonstration and move are computed once for all of them (the terms the exact errors
need, only for the keys the bound lets through). The loops over keys and predecessors take no
array views and call no function with array arguments but the move bounds, once per
move: in numba each costs reference-count updates (atomic), which cost more than the
arithmetic here.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from deduction.move_bounds import cubic_bound, cubic_inverses, free_start_terms_at
from deduction.moves import (
    advance_raw_moments,
    moments_from_raw,
    move_error_at,
    raw_moments,
    square_prefix,
)

NO_PREDECESSOR = -2  # the first delicate motion starts at sample 0: no move before it
FROM_START = -1  # the first move, from (V[0], 0) at sample 0


@njit(cache=True, nogil=True)
def dynamic_program(
    validating,
    delicate,
    row_offsets,
    start_of,
    start_offsets,
    start_pose,
    start_velocity,
    start_ends,
    shared_pose,
    shared_velocity,
    end_of,
    end_sample,
    end_offsets,
    end_pose,
    end_velocity,
    gram,
    min_samples,
    bound,
):
    """Best accumulated error per end key, and the best predecessor per start key.

    Parameters
    ----------
    validating : ndarray, shape (L, 7)
        ``V`` in scaled coordinates.
    delicate : ndarray, shape (C,)
        ``E_D`` per candidate (``inf`` for none), by rows
        (:class:`deduction.validation.SimilarTables`).
    row_offsets : ndarray of int64, shape (S, L + 1)
        The candidates of object ``s`` and start sample ``n``: ``row_offsets[s, n] ..
        row_offsets[s, n + 1] - 1``, in increasing end sample.
    start_of, end_of : ndarray of int64, shape (C,)
        Start and end key of every candidate.
    start_offsets, end_offsets : ndarray of int64, shape (L + 1,)
        Keys by start sample and by end sample.
    start_pose, start_velocity : ndarray, shape (K, R', 7)
        Start pose and velocity of the generated delicate motion per key and training demo.
    start_ends : ndarray of int64, shape (K, R')
        Per start key and training demonstration, the id of its start pose and velocity
        among those of its start sample (:func:`deduction.keys.shared_ends`).
    shared_pose, shared_velocity : ndarray, shape (U, 7)
        The pose and velocity of every id.
    end_sample : ndarray of int64, shape (K_e,)
        End sample of each end key.
    end_pose, end_velocity : ndarray, shape (K_e, R', 7)
        End pose and velocity per end key and training demonstration.
    gram : ndarray, shape (L, 4, 4)
        ``G(h)`` (:func:`deduction.moves.gram_tables`). The moves' ``b`` and ``c`` are kept as
        one column of raw moments and a prefix sum (:mod:`deduction.moves`): ``O(L)`` memory.
    min_samples : int
        ``m``.
    bound : float
        An upper bound of ``E*(V)`` (``inf`` for none): a predecessor is only taken below it, so
        keys that cannot lie on a motion index within the bound stay unreachable (``inf``).

    Returns
    -------
    accumulated : ndarray, shape (K_e,)
        Least ``E_R`` over the candidates with each end key.
    best_start : ndarray of int64, shape (K_e,)
        Start sample of that candidate.
    predecessor : ndarray of int64, shape (K,)
        Per start key, the end key of its best predecessor, or ``FROM_START`` /
        ``NO_PREDECESSOR``.
    """
    length = validating.shape[0]
    n_objects = row_offsets.shape[0]
    n_training = start_pose.shape[1]
    n_end = end_sample.shape[0]
    accumulated = np.full(n_end, np.inf)
    best_start = np.full(n_end, -1, np.int64)
    order = np.arange(n_end)
    end_terms = np.empty((n_end, n_training))
    end_terms_for = np.full(n_end, -1, np.int64)
    predecessor = np.full(start_pose.shape[0], NO_PREDECESSOR, np.int64)
    reach = np.empty(start_pose.shape[0])
    n_shared = shared_pose.shape[0]
    side = np.empty(n_shared)  # per id: the terms of (p1, v1) alone for the current move
    g_side = np.empty((n_shared, 7, 2))  # their cross coefficients with (p0, v0)
    least_error = np.empty(n_shared)  # the least move error over (p0, v0) (0: no bound)
    done_for = np.full(n_shared, -1, np.int64)  # the move (n · L + l') they hold, -1: none
    sides_for = np.full(n_shared, -1, np.int64)  # the move side and g_side hold, -1: none
    linear = np.empty((7, 2))  # the free-start bound's linear terms of one move
    rest = np.zeros((1, 7))
    squares = square_prefix(validating)  # c(t0, n) = squares[n] - squares[t0 + 1]
    raw = np.zeros((7, 4, length))  # raw moments of every move t0 -> n (advanced per n)
    column = np.zeros((length, 7, 4))  # b(t0, n), filled for the t0 a move needs
    start_poses = start_pose.reshape(-1, 7)  # row key · R' + i
    start_velocities = start_velocity.reshape(-1, 7)
    inverses = cubic_inverses(gram)  # the cubic bound of a move: the same for every key
    for n in range(length):
        if n >= 1:
            lo, hi = end_offsets[n - 1], end_offsets[n]
            if hi > lo:
                order[lo:hi] = lo + np.argsort(accumulated[lo:hi], kind="mergesort")
        first_key, last_key = start_offsets[n], start_offsets[n + 1]
        if n >= 2 and last_key > first_key:
            moments_from_raw(raw, 0, n, column, 0)  # the first move, from sample 0
        if n == 0:
            for key in range(first_key, last_key):
                reach[key] = 0.0
        else:
            # every key's best so far: the bound, the adjacent end sample, the first move
            for key in range(first_key, last_key):
                best = bound
                chosen = NO_PREDECESSOR
                lo, hi = end_offsets[n - 1], end_offsets[n]
                if hi > lo and accumulated[order[lo]] < best:
                    best = accumulated[order[lo]]
                    chosen = order[lo]
                worst = 0.0
                for i in range(n_training):
                    value = move_error_at(column, 0, squares[n] - squares[1], gram, n,
                                          validating, rest, 0, start_poses, start_velocities,
                                          key * n_training + i)  # fmt: skip
                    if value > worst:
                        worst = value
                if worst < best:
                    best = worst
                    chosen = FROM_START
                reach[key] = best
                predecessor[key] = chosen
            loosest = 0.0  # the largest best of the keys: a move no key can take is skipped
            for key in range(first_key, last_key):
                loosest = max(loosest, reach[key])
            for before in range(min_samples - 1, n - 1):
                lo, hi = end_offsets[before], end_offsets[before + 1]
                if hi == lo:
                    continue
                least = accumulated[order[lo]]
                if least >= loosest:
                    continue
                h = n - before
                base = squares[n] - squares[before + 1]
                moments_from_raw(raw, before, n, column, before)
                cubic = least + cubic_bound(column, before, base, inverses, h)
                if cubic >= loosest:  # no predecessor's move from here fits in any key's best
                    continue
                g00, g01, g11 = gram[h, 0, 0], gram[h, 0, 1], gram[h, 1, 1]
                g02, g03, g12, g13 = gram[h, 0, 2], gram[h, 0, 3], gram[h, 1, 2], gram[h, 1, 3]
                g22, g23, g33 = gram[h, 2, 2], gram[h, 2, 3], gram[h, 3, 3]
                move = n * length + before
                terms_ready = False  # free_start_terms of this move, once a key needs them
                usable, s00, s01, s11, constant = False, 0.0, 0.0, 0.0, 0.0
                improved = False
                for key in range(first_key, last_key):
                    best = reach[key]
                    if cubic >= best:
                        continue
                    if not terms_ready:
                        usable, s00, s01, s11, constant = free_start_terms_at(
                            column, before, base, gram, h, linear)
                        terms_ready = True
                    move_bound = 0.0
                    hardest = 0  # the demonstration of the largest bound: tried first below
                    if usable:
                        for i in range(n_training):
                            u = start_ends[key, i]
                            if done_for[u] != move:
                                value = constant
                                for k in range(7):
                                    x, v = shared_pose[u, k], shared_velocity[u, k]
                                    value += x * (s00 * x + 2.0 * (s01 * v - linear[k, 0])) + v * (
                                        s11 * v - 2.0 * linear[k, 1]
                                    )
                                least_error[u] = value
                                done_for[u] = move
                            if least_error[u] > move_bound:
                                move_bound = least_error[u]
                                hardest = i
                                if least + move_bound >= best:
                                    break
                    if least + move_bound >= best:
                        continue
                    for i in range(n_training):  # the terms of (p1, v1) the exact errors use
                        u = start_ends[key, i]
                        if sides_for[u] != move:
                            own = 0.0
                            for k in range(7):
                                x, v = shared_pose[u, k], shared_velocity[u, k]
                                own += -2.0 * (x * column[before, k, 2]
                                               + v * column[before, k, 3])
                                own += g22 * x * x + 2.0 * g23 * x * v + g33 * v * v
                                g_side[u, k, 0] = 2.0 * (g02 * x + g03 * v)
                                g_side[u, k, 1] = 2.0 * (g12 * x + g13 * v)
                            side[u] = own
                            sides_for[u] = move
                    chosen = predecessor[key]
                    for position in range(lo, hi):
                        end = order[position]
                        so_far = accumulated[end]
                        if so_far + move_bound >= best:
                            break
                        if end_terms_for[end] != n:
                            for i in range(n_training):  # the terms of (p0, v0) alone
                                total = 0.0
                                for k in range(7):
                                    x, v = end_pose[end, i, k], end_velocity[end, i, k]
                                    total += -2.0 * (x * column[before, k, 0]
                                                     + v * column[before, k, 1])  # fmt: skip
                                    total += g00 * x * x + 2.0 * g01 * x * v + g11 * v * v
                                end_terms[end, i] = total
                            end_terms_for[end] = n
                        worst = 0.0
                        beaten = False
                        for j in range(n_training):  # the hardest first, then the others
                            i = hardest if j == 0 else (j - 1 if j - 1 < hardest else j)
                            u = start_ends[key, i]
                            value = base + end_terms[end, i] + side[u]
                            for k in range(7):
                                value += (end_pose[end, i, k] * g_side[u, k, 0]
                                          + end_velocity[end, i, k] * g_side[u, k, 1])
                            if value > worst:
                                worst = value
                                if so_far + worst >= best:
                                    beaten = True
                                    break
                        if not beaten:
                            best = so_far + worst
                            chosen = end
                    improved = improved or best < reach[key]
                    reach[key] = best
                    predecessor[key] = chosen
                if improved:
                    loosest = 0.0
                    for key in range(first_key, last_key):
                        loosest = max(loosest, reach[key])
            for key in range(first_key, last_key):
                if predecessor[key] == NO_PREDECESSOR:
                    reach[key] = np.inf
        for s in range(n_objects):
            for candidate in range(row_offsets[s, n], row_offsets[s, n + 1]):
                error = delicate[candidate]
                if not np.isfinite(error):
                    continue
                total = error + reach[start_of[candidate]]
                end = end_of[candidate]
                if total < accumulated[end]:
                    accumulated[end] = total
                    best_start[end] = n
        advance_raw_moments(validating, n, raw)  # to the moves ending at n + 1
    return accumulated, best_start, predecessor


@njit(cache=True, nogil=True)
def last_totals(validating, end_sample, end_pose, end_velocity, gram, accumulated, bound):
    """``accumulated`` plus the error of the last move from every end key to ``(V[L-1], 0)``,
    shape (K_e,), where that total can be at or below ``bound``; ``inf`` elsewhere.

    A key already unreachable (``inf``) costs nothing, and the maximum over training
    demonstrations stops once the total exceeds ``bound``: every total at or below it is the
    exact sum, so the least total and its first key are those of the full sums. The moves'
    moments are one column (every move ends at ``L - 1``), the numbers of the dense tables.
    """
    length = validating.shape[0]
    squares = square_prefix(validating)
    raw = raw_moments(validating, length - 1)
    column = np.zeros((length, 7, 4))
    ready = np.zeros(length, np.bool_)
    n_training = end_pose.shape[1]
    rest_end = np.zeros((length, 7))  # velocity 0 at V[L-1] (row L - 1)
    poses, velocities = end_pose.reshape(-1, 7), end_velocity.reshape(-1, 7)
    out = np.full(end_sample.shape[0], np.inf)
    for key in range(end_sample.shape[0]):
        so_far = accumulated[key]
        if not np.isfinite(so_far):
            continue
        worst = 0.0
        t0 = end_sample[key]
        h = length - 1 - t0
        if h >= 2 and not ready[t0]:
            moments_from_raw(raw, t0, length - 1, column, t0)
            ready[t0] = True
        square = squares[length - 1] - squares[t0 + 1] if h >= 1 else 0.0
        for i in range(n_training):
            value = move_error_at(column, t0, square, gram, h, poses, velocities,
                                  key * n_training + i, validating, rest_end,
                                  length - 1)  # fmt: skip
            if value > worst:
                worst = value
                if so_far + worst > bound:
                    break
        if so_far + worst <= bound:
            out[key] = so_far + worst
    return out
