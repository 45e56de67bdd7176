"""The squared distances the similar function reads: ``|P_i[ρ] - V[t]|²`` for every training
path, sample and half-sample (scaled coordinates), and what a set of passes reads of them.

The table of one object is ``R' · L · L_P`` numbers (0.6 GB at R = 8, 120 Hz): the search keeps
it for all objects only while that is small (:class:`deduction.validation.TrainingPaths`), and
otherwise computes one object's table, or only the samples its passes read (:func:`rows_read`),
when a pass set needs it.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def squared_distances_into(path: np.ndarray, validating: np.ndarray, out: np.ndarray) -> None:
    """``out[t, ρ] = |P[ρ] - V[t]|²`` for every pair, in place; ``out`` (L_V, >= L_P), its
    columns past ``L_P`` untouched (no copy of the table). ``ρ`` runs innermost (vectorised),
    each square summed in registers and stored once (seven passes over the row, one per
    component, took three times as long at L = 2400); it still adds its components in the
    order x, y, z, qw, qx, qy, qz, from 0."""
    rows, cols = validating.shape[0], path.shape[0]
    columns = np.ascontiguousarray(path.T)  # (7, L_P)
    c0, c1, c2, c3 = columns[0], columns[1], columns[2], columns[3]
    c4, c5, c6 = columns[4], columns[5], columns[6]
    for t in range(rows):
        v0, v1, v2, v3 = validating[t, 0], validating[t, 1], validating[t, 2], validating[t, 3]
        v4, v5, v6 = validating[t, 4], validating[t, 5], validating[t, 6]
        row = out[t]
        for r in range(cols):
            d0, d1, d2, d3 = c0[r] - v0, c1[r] - v1, c2[r] - v2, c3[r] - v3
            d4, d5, d6 = c4[r] - v4, c5[r] - v5, c6[r] - v6
            total = 0.0 + d0 * d0
            total += d1 * d1
            total += d2 * d2
            total += d3 * d3
            total += d4 * d4
            total += d5 * d5
            total += d6 * d6
            row[r] = total


@njit(cache=True, nogil=True)
def squared_distances(path: np.ndarray, validating: np.ndarray) -> np.ndarray:
    """``|P[ρ] - V[t]|²`` for every pair, shape (L_V, L_P): each is read by many passes."""
    out = np.empty((validating.shape[0], path.shape[0]))
    squared_distances_into(path, validating, out)
    return out


@njit(cache=True, nogil=True)
def row_minima(cost: np.ndarray, lengths: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """``min_ρ |P_i[ρ] - V[t]|²`` per path and sample, shape (R', L_V): the least cost any
    alignment pays at ``t`` (the padding past ``L_P`` is never read), for the samples where
    ``rows`` (L_V,) is True; 0 at the others (a bound too, and their costs are not read)."""
    n_paths, length_v = cost.shape[0], cost.shape[1]
    out = np.zeros((n_paths, length_v))
    for i in range(n_paths):
        for t in range(length_v):
            if not rows[t]:
                continue
            least = np.inf
            for r in range(lengths[i]):
                if cost[i, t, r] < least:
                    least = cost[i, t, r]
            out[i, t] = least
    return out


@njit(cache=True, nogil=True)
def rows_read(limit: np.ndarray, reach: int) -> np.ndarray:
    """The samples ``t`` whose costs the passes with ``limit`` (L_V,) read: ``n <= t <
    min(limit[n], n + reach)`` for some start ``n``, shape (L_V,) bool."""
    length_v = limit.shape[0]
    out = np.zeros(length_v, np.bool_)
    covered = 0  # every sample below this is marked
    for n in range(length_v):
        end = min(limit[n], n + reach, length_v)
        for t in range(max(n, covered), end):
            out[t] = True
        covered = max(covered, end)
    return out
