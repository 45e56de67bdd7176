"""Move motions: cubic Hermite curves (eqs. 3.9, 3.13) and their errors as quadratic forms.

A move from ``(p0, v0)`` at sample ``t0`` to ``(p1, v1)`` at ``t1`` covers samples
``t0 + 1 .. t1 - 1`` (the curve equals ``V`` at the fixed ends of the first and last move, so
those samples add nothing). With ``x_k = (p0_k, v0_k, p1_k, v1_k)`` per pose component ``k`` and
the weights ``w(t) = (h00(τ), h·h10(τ), h01(τ), h·h11(τ))``, its squared error is

    Σ_t |V[t] - C(t)|² = c(t0, t1) - 2 Σ_k x_k · b_k(t0, t1) + Σ_k x_kᵀ G(h) x_k

where ``G(h) = Σ_t w wᵀ`` depends only on ``h = t1 - t0``, ``b_k = Σ_t V_k[t] w(t)`` and
``c = Σ_t |V[t]|²`` only on the move's first and last sample: they are tabulated once per
validating demonstration, and a move error costs no pass over its samples.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def hermite_weights(tau: float, h: float) -> tuple[float, float, float, float]:
    """Weights of ``p0, v0, p1, v1`` in ``C`` at ``τ`` for a move of ``h`` samples."""
    t2 = tau * tau
    t3 = t2 * tau
    return (2 * t3 - 3 * t2 + 1, (t3 - 2 * t2 + tau) * h, -2 * t3 + 3 * t2, (t3 - t2) * h)


def hermite_curve(
    p0: np.ndarray, v0: np.ndarray, p1: np.ndarray, v1: np.ndarray, t0: int, t1: int
) -> np.ndarray:
    """The Hermite curve at samples ``t0 .. t1``, shape (t1 - t0 + 1, D).

    ``v0, v1`` are velocities per sample; ``p0, p1`` poses of any dimension ``D``.
    """
    h = t1 - t0
    tau = (np.arange(t0, t1 + 1) - t0) / h
    t2, t3 = tau * tau, tau**3
    weights = np.stack(
        [2 * t3 - 3 * t2 + 1, (t3 - 2 * t2 + tau) * h, -2 * t3 + 3 * t2, (t3 - t2) * h], axis=1
    )
    return weights @ np.stack([p0, v0, p1, v1])


@njit(cache=True, nogil=True)
def gram_tables(length: int) -> np.ndarray:
    """``G(h)`` for ``h = 0 .. length - 1``, shape (length, 4, 4)."""
    gram = np.zeros((length, 4, 4))
    for h in range(2, length):
        for j in range(1, h):
            w = hermite_weights(j / h, float(h))
            for a in range(4):
                for b in range(4):
                    gram[h, a, b] += w[a] * w[b]
    return gram


@njit(cache=True, nogil=True)
def moment_tables(validating: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``b(t0, t1)`` and ``c(t0, t1)`` for every ``t0 < t1``.

    Returns
    -------
    b : ndarray, shape (L, L, 7, 4)
        ``Σ_{t0<t<t1} V_k[t] w(t)``.
    c : ndarray, shape (L, L)
        ``Σ_{t0<t<t1} |V[t]|²``.
    """
    length = validating.shape[0]
    b = np.zeros((length, length, 7, 4))
    c = np.zeros((length, length))
    squares = np.zeros(length + 1)
    for t in range(length):
        total = 0.0
        for k in range(7):
            total += validating[t, k] * validating[t, k]
        squares[t + 1] = squares[t] + total
    weights = np.empty((length, 4))
    columns = np.ascontiguousarray(validating.T)  # (7, L): V_k[t] contiguous in t
    sums = np.empty((7, 4, length))  # b(t0, t0 + h) of one h, contiguous in t0
    for h in range(2, length):  # one h at a time: its weights serve every t0
        for j in range(1, h):
            w = hermite_weights(j / h, float(h))
            weights[j, 0], weights[j, 1], weights[j, 2], weights[j, 3] = w
        count = length - h
        sums[:, :, :count] = 0.0
        # t0 innermost (vectorised); each sum still adds its terms in the order j = 1 .. h-1,
        # so the tables are the same numbers as summing one (t0, t1) at a time
        for k in range(7):
            for a in range(4):
                row = sums[k, a]
                for j in range(1, h):
                    weight = weights[j, a]
                    for t0 in range(count):
                        row[t0] += columns[k, t0 + j] * weight
        for t0 in range(count):
            t1 = t0 + h
            c[t0, t1] = squares[t1] - squares[t0 + 1]
            for k in range(7):
                for a in range(4):
                    b[t0, t1, k, a] = sums[k, a, t0]
    return b, c


@njit(cache=True, nogil=True, inline="always")
def move_error_rows(
    b: np.ndarray,
    c: np.ndarray,
    gram: np.ndarray,
    t0: int,
    t1: int,
    p0: np.ndarray,
    v0: np.ndarray,
    row0: int,
    p1: np.ndarray,
    v1: np.ndarray,
    row1: int,
) -> float:
    """:func:`move_error` from ``(p0[row0], v0[row0])`` to ``(p1[row1], v1[row1])``, same numbers.

    ``p0, v0, p1, v1`` (X, 7) with the ends' rows given, not row views: in numba a view updates
    a reference count (atomically), which in the search's loops costs more than the error.
    """
    h = t1 - t0
    if h < 2:
        return 0.0
    total = c[t0, t1]
    for k in range(7):
        x0, x1, x2, x3 = p0[row0, k], v0[row0, k], p1[row1, k], v1[row1, k]
        total -= 2.0 * (x0 * b[t0, t1, k, 0] + x1 * b[t0, t1, k, 1] + x2 * b[t0, t1, k, 2]
                        + x3 * b[t0, t1, k, 3])  # fmt: skip
        total += (
            gram[h, 0, 0] * x0 * x0
            + gram[h, 1, 1] * x1 * x1
            + gram[h, 2, 2] * x2 * x2
            + gram[h, 3, 3] * x3 * x3
            + 2.0
            * (
                gram[h, 0, 1] * x0 * x1
                + gram[h, 0, 2] * x0 * x2
                + gram[h, 0, 3] * x0 * x3
                + gram[h, 1, 2] * x1 * x2
                + gram[h, 1, 3] * x1 * x3
                + gram[h, 2, 3] * x2 * x3
            )
        )
    return total


@njit(cache=True, nogil=True)
def move_error(
    b: np.ndarray,
    c: np.ndarray,
    gram: np.ndarray,
    t0: int,
    t1: int,
    p0: np.ndarray,
    v0: np.ndarray,
    p1: np.ndarray,
    v1: np.ndarray,
) -> float:
    """Squared error of one move against ``V`` from the tables, all 7 components
    (:func:`move_error_rows` with each end one row, shapes (7,))."""
    return move_error_rows(b, c, gram, t0, t1, p0.reshape(1, 7), v0.reshape(1, 7), 0,
                           p1.reshape(1, 7), v1.reshape(1, 7), 0)
