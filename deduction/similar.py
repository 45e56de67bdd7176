"""The similar function (eqs. 3.8, 3.17, 3.18) for every delicate candidate at once.

For a resampled training trajectory ``P`` and a validating trajectory ``V``, one forward pass per
start sample ``n`` of ``V`` serves every end sample ``l``: column ``ς`` of the recursion for the
candidate ``V[n..l]`` does not depend on ``l``. Besides ``E_sim`` the pass carries, for every
cell, the first two indices of its optimal path, so the start pose and velocity of the generated
delicate motion come without backtracking; the end pose and velocity come from the final argmin
and its predecessor.
"""

from __future__ import annotations

import numpy as np
from numba import njit

WINDOW = 4  # SPEC.md: each step of D advances P by 1 to 4 half-samples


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
def similar_pass(
    path: np.ndarray,
    validating: np.ndarray,
    min_samples: int,
    bound: float,
    limit: np.ndarray,
    delicate: np.ndarray,
    first: np.ndarray,
    second: np.ndarray,
    before_last: np.ndarray,
    last: np.ndarray,
) -> None:
    """One training trajectory's similar function for every candidate, in place.

    One forward pass per start sample ``n`` serves every end sample. Columns only grow (every
    step adds a square), so a cell above ``bound`` never leads to a value at or below it: each
    column keeps only the range between its first and last cell at or below ``bound``, and cells
    at or below it get their exact value and path (the cells left out are all above ``bound``).
    ``E_sim`` never decreases with ``l`` either, so the pass for ``n`` stops at the first
    candidate above ``bound`` and shrinks ``limit[n]`` there: the next training trajectory of
    the same object stops no later (``E_D`` is a maximum over them).

    Parameters
    ----------
    path : ndarray, shape (L_P, 7)
        The transformed, resampled training trajectory ``P`` (scaled coordinates).
    validating : ndarray, shape (L_V, 7)
        ``V`` (scaled coordinates).
    min_samples : int
        ``m``; shorter candidates are not written.
    bound : float
        Candidates with ``E_sim > bound`` are cut (``inf`` keeps all).
    limit : ndarray of int64, shape (L_V,)
        In: candidates ``(n, l)`` with ``l < limit[n]`` are computed. Out: lowered to the first
        end sample whose candidate is above ``bound`` or longer than ``P`` can follow.
    delicate : ndarray, shape (L_V, L_V)
        ``delicate[n, l] = max(delicate[n, l], E_sim)`` for every computed candidate.
    first, second, before_last, last : ndarray of int32, shape (L_V, L_V)
        ``ρ_1, ρ_2, ρ_{λ-1}, ρ_λ`` of the optimal path (ties to the smallest index), written
        for computed candidates only. A one-sample candidate has all four equal.
    """
    length_v = validating.shape[0]
    length_p = path.shape[0]
    h_prev = np.empty(length_p)
    h_next = np.empty(length_p)
    o1_prev = np.empty(length_p, np.int32)
    o1_next = np.empty(length_p, np.int32)
    o2_prev = np.empty(length_p, np.int32)
    o2_next = np.empty(length_p, np.int32)
    pred = np.empty(length_p, np.int32)
    cost = squared_distances(path, validating)
    for n in range(length_v):
        stop = limit[n]
        if stop <= n:
            continue
        for r in range(length_p):
            h_prev[r] = cost[n, r]
            o1_prev[r] = r
            o2_prev[r] = r
            pred[r] = r
        lo, hi = _column_range(h_prev, 0, length_p - 1, bound)
        t = n
        while True:
            step = t - n  # ς - 1: cells with ρ < step cannot be reached
            if lo > hi:
                break
            if step + 1 >= min_samples:
                arg = lo
                for r in range(lo + 1, hi + 1):
                    if h_prev[r] < h_prev[arg]:
                        arg = r
                if h_prev[arg] > bound:
                    break
                if h_prev[arg] > delicate[n, t]:
                    delicate[n, t] = h_prev[arg]
                last[n, t] = arg
                before_last[n, t] = pred[arg]
                first[n, t] = o1_prev[arg]
                second[n, t] = o2_prev[arg]
            t += 1
            if t >= stop or t - n >= length_p:
                break
            step = t - n
            new_lo = max(lo + 1, step)
            new_hi = min(hi + WINDOW, length_p - 1)
            for r in range(new_lo, new_hi + 1):
                a = max(r - WINDOW, lo)
                b = min(r - 1, hi)
                arg = a
                for i in range(a + 1, b + 1):
                    if h_prev[i] < h_prev[arg]:
                        arg = i
                h_next[r] = cost[t, r] + h_prev[arg]
                pred[r] = arg
                o1_next[r] = o1_prev[arg]
                o2_next[r] = r if step == 1 else o2_prev[arg]
            h_prev, h_next = h_next, h_prev
            o1_prev, o1_next = o1_next, o1_prev
            o2_prev, o2_next = o2_next, o2_prev
            lo, hi = _column_range(h_prev, new_lo, new_hi, bound)
        limit[n] = t


def similar_tables(
    path: np.ndarray,
    validating: np.ndarray,
    min_samples: int,
    max_samples: int,
    bound: float,
):
    """E_sim and the optimal path's end indices for every candidate ``V[n..l]`` (one training).

    A convenience over :func:`similar_pass` for one training trajectory.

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
    indices = [np.full((length, length), -1, np.int32) for _ in range(4)]
    similar_pass(path, validating, min_samples, bound, limit, error, *indices)
    invalid_candidates(error, limit, min_samples)
    for index in indices:
        index[~np.isfinite(error)] = -1
    return (error, *indices)


@njit(cache=True, nogil=True)
def invalid_candidates(delicate: np.ndarray, limit: np.ndarray, min_samples: int) -> None:
    """Set ``delicate[n, l] = inf`` where ``l - n + 1 < m`` or ``l >= limit[n]``, in place."""
    length = delicate.shape[0]
    for n in range(length):
        for l in range(length):
            if l - n + 1 < min_samples or l >= limit[n]:
                delicate[n, l] = np.inf
