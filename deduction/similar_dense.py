"""The similar function's tables written densely, ``[n, l]`` for every pair (tests and small
inputs): :func:`deduction.similar.similar_rows` keeps candidates by rows."""

from __future__ import annotations

import numpy as np
from numba import njit

from deduction.distances import squared_distances
from deduction.similar import similar_rows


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
    """:func:`similar_rows` written into dense tables, in place (for tests and small inputs).

    ``delicate`` (L_V, L_V) and ``first, second, before_last, last`` (R', L_V, L_V) receive
    the computed candidates ``[n, l]`` (others untouched); ``limit`` as in
    :func:`similar_rows`.
    """
    offsets, values, *indices = similar_rows(cost, lengths, min_samples, bound, limit)
    for n in range(len(offsets) - 1):
        count = int(offsets[n + 1] - offsets[n])
        if count <= 0:
            continue
        ends = slice(n + min_samples - 1, n + min_samples - 1 + count)
        rows = slice(int(offsets[n]), int(offsets[n + 1]))
        delicate[n, ends] = values[rows]
        for dense, sparse in zip((first, second, before_last, last), indices, strict=True):
            dense[:, n, ends] = sparse[:, rows]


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
