"""The similar function (eqs. 3.8, 3.17, 3.18) for every delicate candidate at once.

For a resampled training trajectory ``P`` and a validating trajectory ``V``, one forward pass per
start sample ``n`` of ``V`` serves every end sample ``l``: column ``ς`` of the recursion for the
candidate ``V[n..l]`` does not depend on ``l``. Besides ``E_sim`` the pass keeps, for every
cell, the step back to its window argmin in the column before (1 to 4, one byte), so the
optimal path of every candidate is found by walking back from its final argmin (found while the
column is computed): its last two indices give the end pose and velocity of the generated
delicate motion, its first two the start pose and velocity.
"""

from __future__ import annotations

import numpy as np
from numba import njit

WINDOW = 4  # eq. 3.18: each step of D advances P by 1 to 4 half-samples


@njit(cache=True, nogil=True)
def squared_distances(path: np.ndarray, validating: np.ndarray) -> np.ndarray:
    """``|P[ρ] - V[t]|²`` for every pair, shape (L_V, L_P): each is read by many passes."""
    rows, cols = validating.shape[0], path.shape[0]
    out = np.empty((rows, cols))
    for t in range(rows):
        for r in range(cols):
            total = 0.0
            for k in range(7):
                d = path[r, k] - validating[t, k]
                total += d * d
            out[t, r] = total
    return out


@njit(cache=True, nogil=True)
def _column_range(values: np.ndarray, lo: int, hi: int, bound: float) -> tuple[int, int]:
    """Shrink ``[lo, hi]`` past its end cells above ``bound`` (``lo > hi`` when none is left)."""
    while lo <= hi and values[lo] > bound:
        lo += 1
    while hi >= lo and values[hi] > bound:
        hi -= 1
    return lo, hi


@njit(cache=True, nogil=True)
def _first_column(cost, h, i, n, length_p, bound):
    """Column 1 of training path ``i`` for start ``n``.

    Returns its range at or below ``bound`` and its argmin (the smallest index on ties).
    """
    hi_row, row = h[i], cost[i, n]
    best = 0
    for r in range(length_p):
        value = row[r]
        hi_row[r] = value
        if value < hi_row[best]:
            best = r
    lo, hi = _column_range(hi_row, 0, length_p - 1, bound)
    return lo, hi, best


@njit(cache=True, nogil=True)
def _window_argmin(values: np.ndarray, r: int, lo: int, hi: int) -> int:
    """``argmin`` of ``values[max(r - WINDOW, lo) .. min(r - 1, hi)]``, the smallest on ties."""
    a = max(r - WINDOW, lo)
    b = min(r - 1, hi)
    arg, least = a, values[a]
    for j in range(a + 1, b + 1):
        if values[j] < least:
            arg, least = j, values[j]
    return arg


@njit(cache=True, nogil=True, fastmath={"nnan"})
def _least(values: np.ndarray) -> float:
    """The least of ``values`` (no NaN: squares and their sums, or inf), a vector reduction."""
    least = np.inf
    for j in range(values.shape[0]):
        least = values[j] if values[j] < least else least
    return least


@njit(cache=True, nogil=True)
def _first_argmin(values: np.ndarray) -> int:
    """The first index of the least of ``values`` (0 when all are inf), as a strict-< scan."""
    least = _least(values)
    for j in range(values.shape[0]):
        if values[j] == least:
            return j
    return 0


@njit(cache=True, nogil=True)
def _full_windows(hp, hn, row, back, first_full, last_full):
    """Cells ``first_full .. last_full`` whose four predecessors are all in range.

    Writes ``hn[r] = row[r] + min(hp[r-4 .. r-1])`` and the step back to the argmin,
    ``back[r] = r - argmin`` (1 to 4), the smallest index on ties: a tournament of pairs, each
    won by its left cell unless the right one is strictly smaller, gives the first minimum, as a
    left-to-right scan does. No branch depends on the data, so the loop compiles to vector
    selects.
    """
    count = last_full - first_full + 1
    if count <= 0:
        return
    # views indexed from 0: the index is then known non-negative (no wrap-around code) and
    # the loads are contiguous
    h0, h1 = hp[first_full - 4 : last_full - 3], hp[first_full - 3 : last_full - 2]
    h2, h3 = hp[first_full - 2 : last_full - 1], hp[first_full - 1 : last_full]
    out, own = hn[first_full : last_full + 1], row[first_full : last_full + 1]
    steps = back[first_full : last_full + 1]
    for j in range(count):
        a0, a1, a2, a3 = h0[j], h1[j], h2[j], h3[j]
        left_right = a1 < a0
        low_a = a1 if left_right else a0
        step_a = 3 if left_right else 4
        right_right = a3 < a2
        low_b = a3 if right_right else a2
        step_b = 1 if right_right else 2
        take_b = low_b < low_a
        out[j] = own[j] + (low_b if take_b else low_a)
        steps[j] = step_b if take_b else step_a


@njit(cache=True, nogil=True)
def _next_column(cost, h_prev, h_next, back, i, t, step, lo, hi, length_p):
    """Column ``step + 1`` (sample ``t``) of path ``i`` from the range ``[lo, hi]`` before it.

    Returns the range of cells computed (cells outside it are above any bound) and the
    argmin of the column over that range (the smallest index on ties). ``back[i, step, r]``
    gets each cell's step back to its window argmin (:func:`_full_windows`).
    """
    new_lo = max(lo + 1, step)
    new_hi = min(hi + WINDOW, length_p - 1)
    hp, hn, row, steps = h_prev[i], h_next[i], cost[i, t], back[i, step]
    first_full = max(new_lo, lo + WINDOW)  # from here to hi + 1 the window is all in range
    last_full = min(new_hi, hi + 1)
    for r in range(new_lo, min(first_full, new_hi + 1)):
        arg = _window_argmin(hp, r, lo, hi)
        hn[r] = row[r] + hp[arg]
        steps[r] = r - arg
    _full_windows(hp, hn, row, steps, first_full, last_full)
    for r in range(max(first_full, last_full + 1), new_hi + 1):
        arg = _window_argmin(hp, r, lo, hi)
        hn[r] = row[r] + hp[arg]
        steps[r] = r - arg
    best = new_lo + _first_argmin(hn[new_lo : new_hi + 1])
    return new_lo, new_hi, best


@njit(cache=True, nogil=True)
def similar_lockstep(
    cost: np.ndarray,
    lengths: np.ndarray,
    min_samples: int,
    bound: float,
    limit: np.ndarray,
    delicate: np.ndarray,
    first: np.ndarray,
    second: np.ndarray,
    before_last: np.ndarray,
    last: np.ndarray,
) -> None:
    """The similar function of every training path and candidate for one object, in place.

    One forward pass per start sample ``n`` serves every end sample, and the passes of all
    training paths advance together, one column at a time: ``E_D`` is their maximum, so the
    first path whose candidate exceeds ``bound`` stops them all. Columns only grow (every step
    adds a square), so a cell above ``bound`` never leads to a value at or below it: each column
    keeps only the range between its first and last cell at or below ``bound``; cells at or
    below it get their exact value and path (those left out are all above ``bound``). ``E_sim``
    never decreases with ``l`` either, so a pass ends at its first candidate above ``bound``.

    Parameters
    ----------
    cost : ndarray, shape (R', L_V, L_P max)
        ``|P_i[ρ] - V[t]|²`` (:func:`squared_distances`), scaled coordinates.
    lengths : ndarray of int64, shape (R',)
        ``L_P`` of every training path.
    min_samples : int
        ``m``; shorter candidates are not written.
    bound : float
        Candidates with ``E_D > bound`` are cut (``inf`` keeps all).
    limit : ndarray of int64, shape (L_V,)
        In: candidates ``(n, l)`` with ``l < limit[n]`` are computed. Out: lowered to the first
        end sample whose candidate is above ``bound`` or longer than a path can follow.
    delicate : ndarray, shape (L_V, L_V)
        ``E_D`` of every computed candidate (others untouched).
    first, second, before_last, last : ndarray of int32, shape (R', L_V, L_V)
        ``ρ_1, ρ_2, ρ_{λ-1}, ρ_λ`` of each path's optimum (ties to the smallest index), for
        computed candidates only. A one-sample candidate has all four equal.
    """
    n_paths, length_v, width = cost.shape
    shortest = lengths.min()
    h_prev = np.empty((n_paths, width))
    h_next = np.empty((n_paths, width))
    # per path, column (step) and cell the step back to its window argmin, 1..4
    back = np.empty((n_paths, max(shortest, 1), width), np.uint8)
    lo = np.empty(n_paths, np.int64)
    hi = np.empty(n_paths, np.int64)
    best = np.empty(n_paths, np.int64)
    for n in range(length_v):
        stop = limit[n]
        if stop <= n:
            continue
        alive = True
        for i in range(n_paths):
            lo[i], hi[i], best[i] = _first_column(cost, h_prev, i, n, lengths[i], bound)
            alive = alive and lo[i] <= hi[i]
        t = n
        while alive:
            step = t - n  # ς - 1: cells with ρ < step cannot be reached
            if step + 1 >= min_samples:
                worst = 0.0
                for i in range(n_paths):
                    worst = max(worst, h_prev[i, best[i]])
                if worst > bound:
                    break
                delicate[n, t] = worst
                for i in range(n_paths):
                    r = best[i]  # ρ_λ; walk back to ρ_2 (column 1), then one step to ρ_1
                    last[i, n, t] = r
                    if step == 0:
                        before_last[i, n, t] = first[i, n, t] = second[i, n, t] = r
                        continue
                    before_last[i, n, t] = r - back[i, step, r]
                    for column in range(step, 1, -1):
                        r -= back[i, column, r]
                    second[i, n, t] = r
                    first[i, n, t] = r - back[i, 1, r]
            t += 1
            if t >= stop or t - n >= shortest:
                break
            for i in range(n_paths):
                new_lo, new_hi, best[i] = _next_column(cost, h_prev, h_next, back, i, t, t - n,
                                                       lo[i], hi[i], lengths[i])  # fmt: skip
                lo[i], hi[i] = _column_range(h_next[i], new_lo, new_hi, bound)
                alive = alive and lo[i] <= hi[i]
            h_prev, h_next = h_next, h_prev
        limit[n] = t


def similar_tables(
    path: np.ndarray,
    validating: np.ndarray,
    min_samples: int,
    max_samples: int,
    bound: float,
):
    """E_sim and the optimal path's end indices for every candidate ``V[n..l]`` (one training).

    A convenience over :func:`similar_lockstep` for one training trajectory.

    Parameters
    ----------
    path : ndarray, shape (L_P, 7)
        The transformed, resampled training trajectory ``P`` (scaled coordinates).
    validating : ndarray, shape (L_V, 7)
        The validating trajectory ``V`` (scaled coordinates).
    min_samples : int
        ``m``; candidates shorter than ``m`` are left at infinity.
    max_samples : int
        Longest candidate computed; longer ones are left at infinity.
    bound : float
        Candidates with ``E_sim > bound`` (and longer ones from the same start) are left at
        infinity; ``inf`` computes all.

    Returns
    -------
    error : ndarray, shape (L_V, L_V)
        ``error[n, l] = E_sim`` of ``V[n..l]``; ``inf`` where ``l - n + 1 < m`` or the candidate
        is longer than ``P`` can follow.
    first, second, before_last, last : ndarray of int32, shape (L_V, L_V)
        ``ρ_1, ρ_2, ρ_{λ-1}, ρ_λ`` of the optimal path (ties to the smallest index); -1 where
        ``error`` is infinite.
    """
    length = validating.shape[0]
    limit = np.minimum(np.arange(length) + max_samples, length).astype(np.int64)
    error = np.zeros((length, length))
    indices = [np.full((1, length, length), -1, np.int32) for _ in range(4)]
    cost = squared_distances(path, validating)[None]
    lengths = np.array([len(path)], np.int64)
    similar_lockstep(cost, lengths, min_samples, bound, limit, error, *indices)
    invalid_candidates(error, limit, min_samples)
    for index in indices:
        index[0][~np.isfinite(error)] = -1
    return (error, *(index[0] for index in indices))


@njit(cache=True, nogil=True)
def invalid_candidates(delicate: np.ndarray, limit: np.ndarray, min_samples: int) -> None:
    """Set ``delicate[n, l] = inf`` where ``l - n + 1 < m`` or ``l >= limit[n]``, in place."""
    length = delicate.shape[0]
    for n in range(length):
        for l in range(length):
            if l - n + 1 < min_samples or l >= limit[n]:
                delicate[n, l] = np.inf
