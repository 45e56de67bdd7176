"""The similar function (eqs. 3.8, 3.17, 3.18) for every delicate candidate at once.

For a resampled training trajectory ``P`` and a validating trajectory ``V``, one forward pass per
start sample ``n`` of ``V`` serves every end sample ``l``: column ``ς`` of the recursion for the
candidate ``V[n..l]`` does not depend on ``l``. Besides ``E_sim`` the pass carries, for every
cell of the current column, where its optimal path (ties to the smallest index) starts and its
last step: the start ``(ρ_1, ρ_2)`` is set in column 2 and then inherited along the window
argmin, so a candidate reads its four path indices off its final argmin (found while the column
is computed). Earlier versions stored the step back of every cell of the pass (one byte) and
walked back from each candidate; carrying the start forward gives the same indices and made the
kernel a fifth faster on the rates benchmark's sets (no pass-sized table, no walks).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from deduction.distances import row_minima, rows_read

WINDOW = 4  # eq. 3.18: each step of D advances P by 1 to 4 half-samples
CUT_SLACK = 1e-11  # relative: the early cut never drops a cell whose candidate is at the bound


@njit(cache=True, nogil=True)
def similar_rows(
    cost: np.ndarray,
    lengths: np.ndarray,
    min_samples: int,
    bound: float,
    limit: np.ndarray,
):
    """The similar function of every training path and candidate for one object, by rows.

    One forward pass per start sample ``n`` serves every end sample, and the passes of all
    training paths advance together, one column at a time: ``E_D`` is their maximum, so the
    first path whose candidate exceeds ``bound`` stops them all. Columns only grow (every step
    adds a square), so a cell above ``bound`` never leads to a value at or below it: each column
    keeps only the range between its first and last cell at or below ``bound``; cells at or
    below it get their exact value and path (those left out are all above ``bound``). ``E_sim``
    never decreases with ``l`` either, so a pass ends at its first candidate above ``bound``,
    and the candidates of one start sample are one row: ``l = n + m - 1 .. limit[n] - 1``, all
    finite. Before the ``m``-th column a cell must still pay at least the least cost of every
    sample up to its first candidate (:func:`row_minima`, :func:`still_due`), so it is cut
    above ``bound`` minus that (:func:`_cut`): on the sets of the rates benchmark a quarter of
    the cells are such, from passes that cannot reach ``m`` samples within the bound. The rows
    are stored one after the other (memory per candidate, not per ``(n, l)`` pair: at long
    ``L`` few pairs are candidates).

    Every cell carries the start of its optimal path and its last step (one integer, the
    module docstring), so a candidate's path indices come from its final argmin alone. The
    loops over cells take no array views and call no function with arrays (numba updates
    reference counts, atomically, for both: on these passes that cost a fifth of the time); the
    cells whose four predecessors are all in range are indexed by unsigned integers, so the
    compiler drops the wrap-around code of negative indices and the loop becomes vector loads
    and selects.

    Parameters
    ----------
    cost : ndarray, shape (R', L_V, L_P max)
        ``|P_i[ρ] - V[t]|²`` (:func:`deduction.distances.squared_distances`), scaled coordinates.
    lengths : ndarray of int64, shape (R',)
        ``L_P`` of every training path.
    min_samples : int
        ``m`` (at least 1); shorter candidates are not computed.
    bound : float
        Candidates with ``E_D > bound`` are cut (``inf`` keeps all).
    limit : ndarray of int64, shape (L_V,)
        In: candidates ``(n, l)`` with ``l < limit[n]`` are computed. Out: lowered to the first
        end sample whose candidate is above ``bound`` or longer than a path can follow.

    Returns
    -------
    offsets : ndarray of int64, shape (L_V + 1,)
        The candidates of start sample ``n`` are ``offsets[n] .. offsets[n + 1] - 1``, the
        candidate ``(n, l)`` at ``offsets[n] + l - (n + m - 1)``.
    delicate : ndarray, shape (C,)
        ``E_D`` of every candidate.
    first, second, before_last, last : ndarray of int32, shape (R', C)
        ``ρ_1, ρ_2, ρ_{λ-1}, ρ_λ`` of each path's optimum (ties to the smallest index). A
        one-sample candidate has all four equal.
    """
    n_paths, length_v, width = cost.shape
    shortest = lengths.min()
    # columns by parity: h[p] holds the current column of every path, h[1 - p] the next
    h = np.empty((2, n_paths, width))
    # per column by parity, path and cell: where its optimal path starts and its last step,
    # ((ρ_2 · 4 + ρ_2 - ρ_1 - 1) · 4 + the step back to the window argmin - 1), carried forward
    origin = np.empty((2, n_paths, width), np.int64)
    lo = np.empty(n_paths, np.int64)
    hi = np.empty(n_paths, np.int64)
    best = np.empty(n_paths, np.int64)
    four, three, two, one = np.uint64(4), np.uint64(3), np.uint64(2), np.uint64(1)
    offsets = np.zeros(length_v + 1, np.int64)
    capacity = max(16, 4 * length_v)
    delicate = np.empty(capacity)
    first = np.empty((n_paths, capacity), np.int32)
    second = np.empty((n_paths, capacity), np.int32)
    before_last = np.empty((n_paths, capacity), np.int32)
    last = np.empty((n_paths, capacity), np.int32)
    bounded = bound < np.inf  # without a bound nothing is cut: no minima needed
    floor = (row_minima(cost, lengths, rows_read(limit, min(min_samples, shortest))) if bounded
             else np.zeros((n_paths, length_v)))  # fmt: skip
    ahead = np.zeros((n_paths, max(min_samples, 1)))  # per path and step: the cost still due
    count = 0
    for n in range(length_v):
        offsets[n] = count
        stop = limit[n]
        if stop <= n:
            continue
        row_first = n + min_samples - 1  # the end sample of the row's first candidate
        needed = count + max(0, min(stop, n + shortest) - row_first)
        if needed > capacity:  # room for the longest row this pass can write
            capacity = max(needed, 2 * capacity)
            delicate = _grown(delicate, capacity)
            first, second = _grown_rows(first, capacity), _grown_rows(second, capacity)
            before_last = _grown_rows(before_last, capacity)
            last = _grown_rows(last, capacity)
        p = 0
        alive = True
        if bounded:
            still_due(floor, n, min_samples, ahead)
        for i in range(n_paths):  # column 1: the local costs, their range (and argmin)
            for r in range(lengths[i]):
                h[0, i, r] = cost[i, n, r]
            if min_samples <= 1:  # one-sample candidates: column 1 has its own
                arg = 0
                for r in range(1, lengths[i]):
                    if h[0, i, r] < h[0, i, arg]:
                        arg = r
                best[i] = arg
            low, high = 0, lengths[i] - 1
            cut = _cut(bound, ahead[i, 0], min_samples > 1)
            while low <= high and h[0, i, low] > cut:
                low += 1
            while high >= low and h[0, i, high] > cut:
                high -= 1
            lo[i], hi[i] = low, high
            alive = alive and low <= high
        t = n
        while alive:
            step = t - n  # ς - 1: cells with ρ < step cannot be reached
            if step + 1 >= min_samples:
                worst = 0.0
                for i in range(n_paths):
                    worst = max(worst, h[p, i, best[i]])
                if worst > bound:
                    break
                at = count + t - row_first
                delicate[at] = worst
                for i in range(n_paths):
                    r = best[i]  # ρ_λ; its path's start came along with it
                    last[i, at] = r
                    if step == 0:
                        before_last[i, at] = r
                        second[i, at] = r
                        first[i, at] = r
                        continue
                    start = origin[p, i, r]
                    before_last[i, at] = r - (start & 3) - 1
                    start >>= 2
                    second[i, at] = start >> 2
                    first[i, at] = (start >> 2) - (start & 3) - 1
            t += 1
            if t >= stop or t - n >= shortest:
                break
            q, step = 1 - p, t - n
            for i in range(n_paths):  # column step + 1 (sample t) from the range before it
                before_lo, before_hi = lo[i], hi[i]
                new_lo = max(before_lo + 1, step)
                new_hi = min(before_hi + WINDOW, lengths[i] - 1)
                first_full = max(new_lo, before_lo + WINDOW)  # the window all in range from
                last_full = min(new_hi, before_hi + 1)  # here to there
                for part in range(2):  # windows cut by the range, before and after the whole
                    cut_lo = new_lo if part == 0 else max(first_full, last_full + 1)
                    cut_end = min(first_full, new_hi + 1) if part == 0 else new_hi + 1
                    for r in range(cut_lo, cut_end):  # scan it, the smallest index on ties
                        a, z = max(r - WINDOW, before_lo), min(r - 1, before_hi)
                        arg, least = a, h[p, i, a]
                        for j in range(a + 1, z + 1):
                            if h[p, i, j] < least:
                                arg, least = j, h[p, i, j]
                        h[q, i, r] = cost[i, t, r] + least
                        start = 4 * r + r - arg - 1 if step == 1 else origin[p, i, arg] >> 2
                        origin[q, i, r] = (start << 2) | (r - arg - 1)
                # whole windows: a tournament of pairs, each won by its left cell unless the
                # right one is strictly smaller, gives the first minimum as a scan does
                # (the starts go along the same choices; in column 2 the start is the cell)
                if step == 1:
                    for r in range(first_full, last_full + 1):
                        u = np.uint64(r)
                        a0, a1 = h[p, i, u - four], h[p, i, u - three]
                        a2, a3 = h[p, i, u - two], h[p, i, u - one]
                        left_right = a1 < a0
                        low_a = a1 if left_right else a0
                        step_a = 3 if left_right else 4
                        right_right = a3 < a2
                        low_b = a3 if right_right else a2
                        step_b = 1 if right_right else 2
                        take_b = low_b < low_a
                        h[q, i, u] = cost[i, t, u] + (low_b if take_b else low_a)
                        back = step_b if take_b else step_a
                        origin[q, i, u] = ((4 * r + back - 1) << 2) | (back - 1)
                else:
                    for r in range(first_full, last_full + 1):
                        u = np.uint64(r)
                        a0, a1 = h[p, i, u - four], h[p, i, u - three]
                        a2, a3 = h[p, i, u - two], h[p, i, u - one]
                        o0, o1 = origin[p, i, u - four], origin[p, i, u - three]
                        o2, o3 = origin[p, i, u - two], origin[p, i, u - one]
                        left_right = a1 < a0
                        low_a = a1 if left_right else a0
                        step_a = 3 if left_right else 4
                        from_a = o1 if left_right else o0
                        right_right = a3 < a2
                        low_b = a3 if right_right else a2
                        step_b = 1 if right_right else 2
                        from_b = o3 if right_right else o2
                        take_b = low_b < low_a
                        h[q, i, u] = cost[i, t, u] + (low_b if take_b else low_a)
                        back = step_b if take_b else step_a
                        origin[q, i, u] = ((from_b if take_b else from_a) & -4) | (back - 1)
                if step + 1 >= min_samples and new_lo <= new_hi:  # a candidate: the column
                    # argmin, first on ties (an empty range ends the pass: no argmin to read,
                    # and new_lo may then be one past the row)
                    # the least value in four independent running minima (no chain through
                    # every cell), then the first cell that holds it: the scan's first minimum
                    m0 = m1 = m2 = m3 = h[q, i, new_lo]
                    quads = max(new_hi - new_lo + 1, 0) // 4
                    for k in range(quads):
                        u = np.uint64(new_lo + 4 * k)
                        a0, a1 = h[q, i, u], h[q, i, u + one]
                        a2, a3 = h[q, i, u + two], h[q, i, u + three]
                        m0 = a0 if a0 < m0 else m0
                        m1 = a1 if a1 < m1 else m1
                        m2 = a2 if a2 < m2 else m2
                        m3 = a3 if a3 < m3 else m3
                    for r in range(new_lo + 4 * quads, new_hi + 1):
                        a0 = h[q, i, r]
                        m0 = a0 if a0 < m0 else m0
                    m0 = m1 if m1 < m0 else m0
                    m2 = m3 if m3 < m2 else m2
                    least = m2 if m2 < m0 else m0
                    arg = new_lo
                    while arg < new_hi and h[q, i, arg] != least:
                        arg += 1
                    best[i] = arg
                low, high = new_lo, new_hi  # the range that can still come in at the bound
                cut = _cut(bound, ahead[i, min(step, min_samples - 1)], step + 1 < min_samples)
                while low <= high and h[q, i, low] > cut:
                    low += 1
                while high >= low and h[q, i, high] > cut:
                    high -= 1
                lo[i], hi[i] = low, high
                alive = alive and low <= high
            p = q
        limit[n] = t
        count += max(0, t - row_first)
    offsets[length_v] = count
    return (offsets, delicate[:count].copy(), first[:, :count].copy(), second[:, :count].copy(),
            before_last[:, :count].copy(), last[:, :count].copy())


@njit(cache=True, nogil=True)
def still_due(floor: np.ndarray, n: int, min_samples: int, ahead: np.ndarray) -> None:
    """``ahead[i, j] = Σ floor[i, t]`` over ``t = n + j + 1 .. n + m - 1`` (samples past the
    end cut off), in place: a cell of the pass from ``n`` in column ``j + 1`` still pays at
    least this before its path makes a candidate (``m`` samples)."""
    n_paths, length_v = floor.shape
    for i in range(n_paths):
        total = 0.0
        for j in range(min_samples - 1, -1, -1):
            ahead[i, j] = total
            t = n + j
            if t < length_v and j >= 1:
                total += floor[i, t]


@njit(cache=True, nogil=True, inline="always")
def _cut(bound: float, due: float, early: bool) -> float:
    """The largest cell value that can still make a candidate at or below ``bound`` when
    ``due`` is still to pay (``early``: the column is before the ``m``-th). Later every
    step adds at least its row minimum to the cell, and floating-point addition of
    non-negative terms never rounds below a partial sum, so a cell above ``bound - due``
    (plus a relative slack that covers the rounding of both sums) ends above ``bound``.
    From the ``m``-th column on the cut is ``bound`` itself."""
    if not early:
        return bound
    return bound - due + CUT_SLACK * bound


@njit(cache=True, nogil=True)
def _grown(values: np.ndarray, capacity: int) -> np.ndarray:
    out = np.empty(capacity, values.dtype)
    out[: values.shape[0]] = values
    return out


@njit(cache=True, nogil=True)
def _grown_rows(values: np.ndarray, capacity: int) -> np.ndarray:
    out = np.empty((values.shape[0], capacity), values.dtype)
    out[:, : values.shape[1]] = values
    return out
