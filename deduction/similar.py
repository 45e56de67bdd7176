"""The similar function (eqs. 3.8, 3.17, 3.18) for every delicate candidate at once.

For a resampled training trajectory ``P`` and a validating trajectory ``V``, one forward pass per
start sample ``n`` of ``V`` serves every end sample ``l``: column ``ς`` of the recursion for the
candidate ``V[n..l]`` does not depend on ``l``. Besides ``E_sim`` the pass carries, for every
cell of the current column, where its optimal path (ties to the smallest index) starts: the
start ``(ρ_1, ρ_2)`` is set in column 2 and then inherited along the window argmin, so a
candidate reads its first two path indices off its final argmin (found while the column is
computed) and its last step off the window of that argmin in the column before, which is still
in the other slot when the candidate is read. Earlier versions stored the step back of every
cell of the pass (one byte) and walked back from each candidate; carrying the start forward
gives the same indices and made the kernel a fifth faster on the rates benchmark's sets (no
pass-sized table, no walks). Carrying the last step along too cost every cell three selects and
two integer operations: finding it again per candidate took the kernel to 0.93-0.97x on the
120 Hz set and 0.94x at 30 Hz (interleaved runs, outputs bit-identical).

At long ``L`` the kernel waits on memory: a pass reads a row of squared distances per column
(``R' · L_P`` numbers, 0.27 MB at 120 Hz) that the passes of the next start samples read again,
and a pass's rows do not stay in cache until then (profiled on the 120 Hz set of the rates
benchmark: half the kernel's samples stalled on that load). So once an object's table is large
(``BLOCK_FROM_BYTES``), ``PASS_BLOCK`` consecutive start samples advance together, sample by
sample, and each row is read by all of them while it is in cache. Every pass does the same
arithmetic in the same order as alone: the outputs are bit-identical.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from deduction.distances import row_minima, rows_read

WINDOW = 4  # eq. 3.18: each step of D advances P by 1 to 4 half-samples
# passes that advance together over a large table, sharing the cost rows they read: on the
# rates benchmark's 120 Hz set 0.71-0.86x the kernel time of one pass at a time in four
# interleaved comparisons (blocks of 4 and 16 within that spread, 32 slower; outputs
# bit-identical), at 60 Hz 0.90x, at 30 Hz (a 41 MB table) 1.11x: below BLOCK_FROM_BYTES the
# passes go one at a time
PASS_BLOCK = 8
BLOCK_FROM_BYTES = 96 * 2**20  # bytes of one object's squared distances (R' · L · L_P · 8)
CUT_SLACK = 1e-11  # relative: the early cut never drops a cell whose candidate is at the bound


@njit(cache=True, nogil=True)
def similar_rows(
    cost: np.ndarray,
    lengths: np.ndarray,
    min_samples: int,
    bound: float,
    limit: np.ndarray,
    block: int = 0,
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

    Every cell carries the start of its optimal path (one integer, the module docstring), so a
    candidate's path indices come from its final argmin and that argmin's window. The loops
    over cells take no array views and call no function with arrays (numba updates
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
    block : int, optional
        Start samples whose passes advance together (module docstring); 0 (the default) chooses
        by the table's size (:func:`pass_block`). Any block gives the same outputs.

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
    if block <= 0:
        block = pass_block(8 * cost.size)
    # per pass of the block, columns by parity: h[2 b + p] holds the current column of every path
    h = np.empty((2 * block, n_paths, width))
    # per pass, parity, path and cell: where its optimal path starts, ρ_2 · 4 + ρ_2 - ρ_1 - 1,
    # carried forward (below 4 · L_P: int32 up to paths of 5 · 10^8 half-samples, a quarter less
    # state to move than int64)
    origin = np.empty((2 * block, n_paths, width), np.int32)
    lo = np.empty((block, n_paths), np.int64)
    hi = np.empty((block, n_paths), np.int64)
    best = np.empty((block, n_paths), np.int64)
    parity = np.zeros(block, np.int64)
    # per pass and path, the range of the column before the current one: a candidate's last
    # step is the first minimum of its window there
    before = np.empty((block, n_paths, 2), np.int64)
    running = np.zeros(block, np.bool_)
    four, three, two, one = np.uint64(4), np.uint64(3), np.uint64(2), np.uint64(1)
    offsets = np.zeros(length_v + 1, np.int64)
    longest_row = max(1, shortest - min_samples + 1)
    row_delicate = np.empty((block, longest_row))  # each pass's row until the block is done
    row_first = np.empty((block, n_paths, longest_row), np.int32)
    row_second = np.empty((block, n_paths, longest_row), np.int32)
    row_before_last = np.empty((block, n_paths, longest_row), np.int32)
    row_last = np.empty((block, n_paths, longest_row), np.int32)
    capacity = max(16, 4 * length_v)
    delicate = np.empty(capacity)
    first = np.empty((n_paths, capacity), np.int32)
    second = np.empty((n_paths, capacity), np.int32)
    before_last = np.empty((n_paths, capacity), np.int32)
    last = np.empty((n_paths, capacity), np.int32)
    bounded = bound < np.inf  # without a bound nothing is cut: no minima needed
    floor = (row_minima(cost, lengths, rows_read(limit, min(min_samples, shortest))) if bounded
             else np.zeros((n_paths, length_v)))  # fmt: skip
    ahead = np.zeros((block, n_paths, max(min_samples, 1)))  # per pass, path, step: cost due
    count = 0
    for block_start in range(0, length_v, block):
        passes = min(block, length_v - block_start)
        pending = 0
        for b in range(passes):
            n = block_start + b
            running[b] = limit[n] > n
            pending += running[b]
            if running[b] and bounded:
                still_due(floor, n, min_samples, ahead[b])
        t = block_start
        while pending > 0:
            for b in range(passes):  # the passes that start at t: column 1
                if not running[b] or block_start + b != t:
                    continue
                n = t
                for i in range(n_paths):
                    for r in range(lengths[i]):
                        h[2 * b, i, r] = cost[i, n, r]
                    if min_samples <= 1:  # one-sample candidates: column 1 has its own
                        arg = 0
                        for r in range(1, lengths[i]):
                            if h[2 * b, i, r] < h[2 * b, i, arg]:
                                arg = r
                        best[b, i] = arg
                    low, high = 0, lengths[i] - 1
                    cut = _cut(bound, ahead[b, i, 0], min_samples > 1)
                    while low <= high and h[2 * b, i, low] > cut:
                        low += 1
                    while high >= low and h[2 * b, i, high] > cut:
                        high -= 1
                    lo[b, i], hi[b, i] = low, high
            # every running pass's column at sample t, path by path: the costs of (i, t) are
            # read by all of them while they are in cache
            for i in range(n_paths):
                for b in range(passes):
                    n = block_start + b
                    if not running[b] or t <= n:
                        continue
                    p = parity[b]
                    q, step = 1 - p, t - n
                    bp, bq = 2 * b + p, 2 * b + q
                    before_lo, before_hi = lo[b, i], hi[b, i]
                    new_lo = max(before_lo + 1, step)
                    new_hi = min(before_hi + WINDOW, lengths[i] - 1)
                    first_full = max(new_lo, before_lo + WINDOW)  # the window all in range from
                    last_full = min(new_hi, before_hi + 1)  # here to there
                    for part in range(2):  # windows cut by the range, before and after the whole
                        cut_lo = new_lo if part == 0 else max(first_full, last_full + 1)
                        cut_end = min(first_full, new_hi + 1) if part == 0 else new_hi + 1
                        for r in range(cut_lo, cut_end):  # scan it, the smallest index on ties
                            a, z = max(r - WINDOW, before_lo), min(r - 1, before_hi)
                            arg, least = a, h[bp, i, a]
                            for j in range(a + 1, z + 1):
                                if h[bp, i, j] < least:
                                    arg, least = j, h[bp, i, j]
                            h[bq, i, r] = cost[i, t, r] + least
                            origin[bq, i, r] = (4 * r + r - arg - 1 if step == 1
                                                else origin[bp, i, arg])  # fmt: skip
                    # whole windows: a tournament of pairs, each won by its left cell unless the
                    # right one is strictly smaller, gives the first minimum as a scan does
                    # (the starts go along the same choices; in column 2 the start is the cell)
                    if step == 1:
                        for r in range(first_full, last_full + 1):
                            u = np.uint64(r)
                            a0, a1 = h[bp, i, u - four], h[bp, i, u - three]
                            a2, a3 = h[bp, i, u - two], h[bp, i, u - one]
                            left_right = a1 < a0
                            low_a = a1 if left_right else a0
                            step_a = 3 if left_right else 4
                            right_right = a3 < a2
                            low_b = a3 if right_right else a2
                            step_b = 1 if right_right else 2
                            take_b = low_b < low_a
                            h[bq, i, u] = cost[i, t, u] + (low_b if take_b else low_a)
                            back = step_b if take_b else step_a
                            origin[bq, i, u] = 4 * r + back - 1
                    else:
                        for r in range(first_full, last_full + 1):
                            u = np.uint64(r)
                            a0, a1 = h[bp, i, u - four], h[bp, i, u - three]
                            a2, a3 = h[bp, i, u - two], h[bp, i, u - one]
                            o0, o1 = origin[bp, i, u - four], origin[bp, i, u - three]
                            o2, o3 = origin[bp, i, u - two], origin[bp, i, u - one]
                            left_right = a1 < a0
                            low_a = a1 if left_right else a0
                            from_a = o1 if left_right else o0
                            right_right = a3 < a2
                            low_b = a3 if right_right else a2
                            from_b = o3 if right_right else o2
                            take_b = low_b < low_a
                            h[bq, i, u] = cost[i, t, u] + (low_b if take_b else low_a)
                            origin[bq, i, u] = from_b if take_b else from_a
                    if step + 1 >= min_samples and new_lo <= new_hi:  # a candidate: the column
                        # argmin, first on ties (an empty range ends the pass: no argmin to read,
                        # and new_lo may then be one past the row)
                        # the least value in eight independent running minima, each keeping its
                        # first cell (no chain through every cell; eight lanes in place of four
                        # took the kernel to 0.96x at 120 Hz, 1.0x at 30 Hz)
                        m0 = m1 = m2 = m3 = m4 = m5 = m6 = m7 = h[bq, i, new_lo]
                        k0 = k1 = k2 = k3 = k4 = k5 = k6 = k7 = new_lo
                        octs = max(new_hi - new_lo + 1, 0) // 8
                        for k in range(octs):
                            r = new_lo + 8 * k
                            u = np.uint64(r)
                            a0, a1 = h[bq, i, u], h[bq, i, u + one]
                            a2, a3 = h[bq, i, u + two], h[bq, i, u + three]
                            a4, a5 = h[bq, i, u + four], h[bq, i, u + np.uint64(5)]
                            a6, a7 = h[bq, i, u + np.uint64(6)], h[bq, i, u + np.uint64(7)]
                            if a0 < m0:
                                m0, k0 = a0, r
                            if a1 < m1:
                                m1, k1 = a1, r + 1
                            if a2 < m2:
                                m2, k2 = a2, r + 2
                            if a3 < m3:
                                m3, k3 = a3, r + 3
                            if a4 < m4:
                                m4, k4 = a4, r + 4
                            if a5 < m5:
                                m5, k5 = a5, r + 5
                            if a6 < m6:
                                m6, k6 = a6, r + 6
                            if a7 < m7:
                                m7, k7 = a7, r + 7
                        for r in range(new_lo + 8 * octs, new_hi + 1):
                            a0 = h[bq, i, r]
                            if a0 < m0:
                                m0, k0 = a0, r
                        # the least of the eight, the first cell on ties: the scan's first minimum
                        if m1 < m0 or (m1 == m0 and k1 < k0):
                            m0, k0 = m1, k1
                        if m3 < m2 or (m3 == m2 and k3 < k2):
                            m2, k2 = m3, k3
                        if m5 < m4 or (m5 == m4 and k5 < k4):
                            m4, k4 = m5, k5
                        if m7 < m6 or (m7 == m6 and k7 < k6):
                            m6, k6 = m7, k7
                        if m2 < m0 or (m2 == m0 and k2 < k0):
                            m0, k0 = m2, k2
                        if m6 < m4 or (m6 == m4 and k6 < k4):
                            m4, k4 = m6, k6
                        if m4 < m0 or (m4 == m0 and k4 < k0):
                            m0, k0 = m4, k4
                        best[b, i] = k0
                    before[b, i, 0], before[b, i, 1] = before_lo, before_hi
                    low, high = new_lo, new_hi  # the range that can still come in at the bound
                    cut = _cut(bound, ahead[b, i, min(step, min_samples - 1)],
                               step + 1 < min_samples)  # fmt: skip
                    while low <= high and h[bq, i, low] > cut:
                        low += 1
                    while high >= low and h[bq, i, high] > cut:
                        high -= 1
                    lo[b, i], hi[b, i] = low, high
            # each running pass: ended by an empty range, a candidate above the bound, its
            # limit or the shortest path; else its candidate at t (its row, at t - n - m + 1)
            for b in range(passes):
                n = block_start + b
                if not running[b] or t < n:
                    continue
                if t > n:
                    parity[b] = 1 - parity[b]
                else:
                    parity[b] = 0
                p = parity[b]
                bp = 2 * b + p
                ended = False
                for i in range(n_paths):
                    if lo[b, i] > hi[b, i]:
                        ended = True
                step = t - n
                if not ended and step + 1 >= min_samples:
                    worst = 0.0
                    for i in range(n_paths):
                        worst = max(worst, h[bp, i, best[b, i]])
                    if worst > bound:
                        ended = True
                    else:
                        at = step + 1 - min_samples
                        row_delicate[b, at] = worst
                        for i in range(n_paths):
                            r = best[b, i]  # ρ_λ; its path's start came along with it
                            row_last[b, i, at] = r
                            if step == 0:
                                row_before_last[b, i, at] = r
                                row_second[b, i, at] = r
                                row_first[b, i, at] = r
                                continue
                            start = origin[bp, i, r]
                            row_second[b, i, at] = start >> 2
                            row_first[b, i, at] = (start >> 2) - (start & 3) - 1
                            # its last step: the first minimum of its window in the column before
                            # (still in the other slot), as the column's own choice was
                            br = 2 * b + 1 - p
                            a = max(r - WINDOW, before[b, i, 0])
                            z = min(r - 1, before[b, i, 1])
                            arg, least = a, h[br, i, a]
                            for j in range(a + 1, z + 1):
                                if h[br, i, j] < least:
                                    arg, least = j, h[br, i, j]
                            row_before_last[b, i, at] = arg
                if ended:
                    limit[n] = t
                elif t + 1 >= limit[n] or t + 1 - n >= shortest:
                    limit[n] = t + 1
                    ended = True
                if ended:
                    running[b] = False
                    pending -= 1
            t += 1
        for b in range(passes):  # the block's rows, in start order
            n = block_start + b
            offsets[n] = count
            size = max(0, limit[n] - (n + min_samples - 1)) if limit[n] > n else 0
            if count + size > capacity:
                capacity = max(count + size, 2 * capacity)
                delicate = _grown(delicate, capacity)
                first, second = _grown_rows(first, capacity), _grown_rows(second, capacity)
                before_last = _grown_rows(before_last, capacity)
                last = _grown_rows(last, capacity)
            for at in range(size):
                delicate[count + at] = row_delicate[b, at]
                for i in range(n_paths):
                    first[i, count + at] = row_first[b, i, at]
                    second[i, count + at] = row_second[b, i, at]
                    before_last[i, count + at] = row_before_last[b, i, at]
                    last[i, count + at] = row_last[b, i, at]
            count += size
    offsets[length_v] = count
    return (offsets, delicate[:count].copy(), first[:, :count].copy(), second[:, :count].copy(),
            before_last[:, :count].copy(), last[:, :count].copy())


@njit(cache=True, nogil=True)
def pass_block(table_bytes: int) -> int:
    """How many passes advance together over a table of ``table_bytes`` bytes:
    ``PASS_BLOCK`` from ``BLOCK_FROM_BYTES`` on, else one."""
    return PASS_BLOCK if table_bytes >= BLOCK_FROM_BYTES else 1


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
