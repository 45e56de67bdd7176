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

WINDOW = 4  # eq. 3.18: each step of D advances P by 1 to 4 half-samples


@njit(cache=True, nogil=True)
def squared_distances(path: np.ndarray, validating: np.ndarray) -> np.ndarray:
    """``|P[ρ] - V[t]|²`` for every pair, shape (L_V, L_P)."""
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
def _first_argmin(values: np.ndarray, lo: int, hi: int) -> int:
    """Index of the least of ``values[lo:hi]``, the smallest index on ties."""
    arg = lo
    for i in range(lo + 1, hi):
        if values[i] < values[arg]:
            arg = i
    return arg


@njit(cache=True, nogil=True)
def similar_tables(
    path: np.ndarray,
    validating: np.ndarray,
    min_samples: int,
    max_samples: int,
    bound: float,
):
    """E_sim and the optimal path's end indices for every candidate ``V[n..l]``.

    ``E_sim`` of ``V[n..l]`` is the least value of the recursion's last column, and columns only
    grow (every step adds a square), so ``E_sim`` never decreases with ``l``: a pass stops at
    the first candidate above ``bound``, and so do all longer ones. Those are left at infinity;
    a caller passes a bound only when no candidate above it can be part of the optimum.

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
        ``error`` is infinite. A one-sample candidate has all four equal (zero velocities).
    """
    length_v = validating.shape[0]
    length_p = path.shape[0]
    cost = squared_distances(path, validating)
    error = np.full((length_v, length_v), np.inf)
    first = np.full((length_v, length_v), -1, np.int32)
    second = np.full((length_v, length_v), -1, np.int32)
    before_last = np.full((length_v, length_v), -1, np.int32)
    last = np.full((length_v, length_v), -1, np.int32)
    h_prev = np.empty(length_p)
    h_next = np.empty(length_p)
    o1_prev = np.empty(length_p, np.int32)
    o1_next = np.empty(length_p, np.int32)
    o2_prev = np.empty(length_p, np.int32)
    o2_next = np.empty(length_p, np.int32)
    pred = np.empty(length_p, np.int32)
    for n in range(length_v):
        for r in range(length_p):
            h_prev[r] = cost[n, r]
            o1_prev[r] = r
            o2_prev[r] = -1
        if min_samples <= 1:  # one-sample candidates: zero start and end velocity
            arg = _first_argmin(h_prev, 0, length_p)
            if h_prev[arg] <= bound:
                error[n, n] = h_prev[arg]
                first[n, n] = second[n, n] = before_last[n, n] = last[n, n] = arg
        for t in range(n + 1, min(length_v, n + max_samples)):
            step = t - n  # ς - 1: cells with ρ < step cannot be reached
            if step >= length_p:
                break
            for r in range(step):
                h_next[r] = np.inf
            for r in range(step, length_p):
                lo = r - WINDOW
                if lo < step - 1:
                    lo = step - 1
                arg = _first_argmin(h_prev, lo, r)
                h_next[r] = cost[t, r] + h_prev[arg]
                pred[r] = arg
                o1_next[r] = o1_prev[arg]
                o2_next[r] = r if step == 1 else o2_prev[arg]
            h_prev, h_next = h_next, h_prev
            o1_prev, o1_next = o1_next, o1_prev
            o2_prev, o2_next = o2_next, o2_prev
            if step + 1 >= min_samples:
                arg = _first_argmin(h_prev, step, length_p)
                if h_prev[arg] > bound:
                    break
                error[n, t] = h_prev[arg]
                last[n, t] = arg
                before_last[n, t] = pred[arg]
                first[n, t] = o1_prev[arg]
                second[n, t] = o2_prev[arg]
    return error, first, second, before_last, last
