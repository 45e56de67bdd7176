"""Move motions: cubic Hermite curves (eqs. 3.9, 3.13) and their errors as quadratic forms.

A move from ``(p0, v0)`` at sample ``t0`` to ``(p1, v1)`` at ``t1`` covers samples
``t0 + 1 .. t1 - 1`` (the curve equals ``V`` at the fixed ends of the first and last move, so
those samples add nothing). With ``x_k = (p0_k, v0_k, p1_k, v1_k)`` per pose component ``k`` and
the weights ``w(t) = (h00(τ), h·h10(τ), h01(τ), h·h11(τ))``, its squared error is

    Σ_t |V[t] - C(t)|² = c(t0, t1) - 2 Σ_k x_k · b_k(t0, t1) + Σ_k x_kᵀ G(h) x_k

where ``G(h) = Σ_t w wᵀ`` depends only on ``h = t1 - t0``, ``b_k = Σ_t V_k[t] w(t)`` and
``c = Σ_t |V[t]|²`` only on the move's first and last sample, and a move error costs no pass
over its samples. ``c`` is a difference of prefix sums. ``b`` is a combination of the raw
moments ``Σ V_k[t] (t - t0)^p``, ``p = 0..3`` (the weights are cubics in ``t - t0``): for all
``t0`` at once these are one column of ``7 · 4 · L`` sums, and going from the moves ending at
``t1`` to those ending at ``t1 + 1`` adds one sample to each (:func:`advance_raw_moments`).
So the search keeps one column, ``O(L)`` memory and ``O(L)`` work per end sample, where a
table of every ``(t0, t1)`` took ``O(L²)`` memory and ``O(L³)`` time.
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
def square_prefix(validating: np.ndarray) -> np.ndarray:
    """``Σ_{t<T} |V[t]|²`` for ``T = 0 .. L``, shape (L + 1,): ``c(t0, t1)`` is
    ``prefix[t1] - prefix[t0 + 1]``."""
    length = validating.shape[0]
    squares = np.zeros(length + 1)
    for t in range(length):
        total = 0.0
        for k in range(7):
            total += validating[t, k] * validating[t, k]
        squares[t + 1] = squares[t] + total
    return squares


@njit(cache=True, nogil=True)
def advance_raw_moments(validating: np.ndarray, t1: int, raw: np.ndarray) -> None:
    """Add sample ``t1`` to the raw moments of every move ``t0 -> t1`` (``t0 < t1``), in place.

    ``raw`` (7, 4, L) holds ``Σ_{t0<t<T} V_k[t] (t - t0)^p`` for ``p = 0..3`` at column ``t0``;
    before the call for ``T = t1``, after it for ``T = t1 + 1``. Every sum adds its terms in
    increasing ``t``, so the numbers are those of :func:`raw_moments`. ``t0`` runs innermost
    (vectorised).
    """
    if t1 < 1:
        return
    powers = np.empty((4, t1))
    for t0 in range(t1):
        d = float(t1 - t0)
        d2 = d * d
        powers[0, t0], powers[1, t0], powers[2, t0], powers[3, t0] = 1.0, d, d2, d2 * d
    for k in range(7):
        value = validating[t1, k]
        for p in range(4):
            row = raw[k, p]
            weight = powers[p]
            for t0 in range(t1):
                row[t0] += value * weight[t0]


@njit(cache=True, nogil=True)
def raw_moments(validating: np.ndarray, t1: int) -> np.ndarray:
    """The raw moments (7, 4, L) of every move ``t0 -> t1`` (:func:`advance_raw_moments`),
    summed directly: ``O(L · t1)``."""
    raw = np.zeros((7, 4, validating.shape[0]))
    for t in range(1, t1):
        advance_raw_moments(validating, t, raw)
    return raw


@njit(cache=True, nogil=True, inline="always")
def moments_from_raw(raw: np.ndarray, t0: int, t1: int, out: np.ndarray, row: int) -> None:
    """``b(t0, t1)`` (7, 4) into ``out[row]`` from the raw moments of ``t0`` for ``T = t1``.

    With ``M_p = Σ V_k[t] τ^p = raw_p / h^p`` (``τ = (t - t0) / h``) the Hermite weights give
    ``b = (2 M3 - 3 M2 + M0, h (M3 - 2 M2 + M1), 3 M2 - 2 M3, h (M3 - M2))``; the sums never
    cancel by more than a factor of a few, so ``b`` keeps the raw moments' relative precision.
    """
    h = float(t1 - t0)
    inverse = 1.0 / h
    inverse2 = inverse * inverse
    inverse3 = inverse2 * inverse
    for k in range(7):
        m0 = raw[k, 0, t0]
        m1 = raw[k, 1, t0] * inverse
        m2 = raw[k, 2, t0] * inverse2
        m3 = raw[k, 3, t0] * inverse3
        out[row, k, 0] = 2.0 * m3 - 3.0 * m2 + m0
        out[row, k, 1] = h * (m3 - 2.0 * m2 + m1)
        out[row, k, 2] = 3.0 * m2 - 2.0 * m3
        out[row, k, 3] = h * (m3 - m2)


@njit(cache=True, nogil=True)
def moment_column(validating: np.ndarray, t1: int) -> np.ndarray:
    """``b(t0, t1)`` for every ``t0 < t1 - 1``, shape (L, 7, 4) (rows ``t0 >= t1 - 1`` zero):
    the same numbers as the dynamic program's, in ``O(L · t1)`` time and ``O(L)`` memory."""
    raw = raw_moments(validating, t1)
    out = np.zeros((validating.shape[0], 7, 4))
    for t0 in range(t1 - 1):
        moments_from_raw(raw, t0, t1, out, t0)
    return out


@njit(cache=True, nogil=True)
def moment_tables(validating: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``b(t0, t1)`` and ``c(t0, t1)`` for every ``t0 < t1``, as dense tables (for tests and
    small inputs: the search never builds them, it keeps one column of raw moments).

    Returns
    -------
    b : ndarray, shape (L, L, 7, 4)
        ``Σ_{t0<t<t1} V_k[t] w(t)``, the numbers of :func:`moments_from_raw`.
    c : ndarray, shape (L, L)
        ``Σ_{t0<t<t1} |V[t]|²``.
    """
    length = validating.shape[0]
    b = np.zeros((length, length, 7, 4))
    c = np.zeros((length, length))
    squares = square_prefix(validating)
    raw = np.zeros((7, 4, length))
    column = np.zeros((length, 7, 4))
    for t1 in range(length):
        for t0 in range(t1):
            c[t0, t1] = squares[t1] - squares[t0 + 1]
            if t1 - t0 >= 2:
                moments_from_raw(raw, t0, t1, column, t0)
                for k in range(7):
                    for a in range(4):
                        b[t0, t1, k, a] = column[t0, k, a]
        advance_raw_moments(validating, t1, raw)
    return b, c


@njit(cache=True, nogil=True, inline="always")
def move_error_at(
    moments: np.ndarray,
    at: int,
    square: float,
    gram: np.ndarray,
    h: int,
    p0: np.ndarray,
    v0: np.ndarray,
    row0: int,
    p1: np.ndarray,
    v1: np.ndarray,
    row1: int,
) -> float:
    """The error of a move of ``h`` samples from ``(p0[row0], v0[row0])`` to ``(p1[row1],
    v1[row1])`` with its moments ``b = moments[at]`` (7, 4) and ``c = square``.

    ``p0, v0, p1, v1`` (X, 7) with the ends' rows given, not row views: in numba a view updates
    a reference count (atomically), which in the search's loops costs more than the error.
    """
    if h < 2:
        return 0.0
    total = square
    for k in range(7):
        x0, x1, x2, x3 = p0[row0, k], v0[row0, k], p1[row1, k], v1[row1, k]
        total -= 2.0 * (x0 * moments[at, k, 0] + x1 * moments[at, k, 1]
                        + x2 * moments[at, k, 2] + x3 * moments[at, k, 3])  # fmt: skip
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
    """:func:`move_error` from ``(p0[row0], v0[row0])`` to ``(p1[row1], v1[row1])``, same numbers
    (:func:`move_error_at` on the dense tables of :func:`moment_tables`)."""
    if t1 - t0 < 2:
        return 0.0
    return move_error_at(b[t0], t1, c[t0, t1], gram, t1 - t0, p0, v0, row0, p1, v1, row1)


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
