"""Lower bounds of a move's error (eqs. 3.9, 3.13) that the dynamic program prunes with.

A move's squared error is a quadratic form in its ends ``x_k = (p0_k, v0_k, p1_k, v1_k)``
(:mod:`deduction.moves`). Minimising it over some of the ends bounds the move from below for
every value of those: over the start ``(p0, v0)`` with the end pinned at a start key
(:func:`free_start_terms_at`, a quadratic in the key's pose and velocity), or over all four
(:func:`cubic_bound`: the best cubic through the move's samples, one number per move, the same
for every key and every predecessor). Each is lowered by ``MOVE_BOUND_MARGIN`` of the move's
``Σ|V|²`` so that its rounding never lifts it above an exact move error the program computes.
"""

from __future__ import annotations

import numpy as np
from numba import njit

MIN_BOUND_SAMPLES = 4  # h: a free (p0, v0) fits up to two samples exactly, so no bound below
MOVE_BOUND_MARGIN = 1e-9  # of c(l', n): the free-start bound is lowered by this, so that its
# rounding never lifts it above an exact move error the program computes


@njit(cache=True, nogil=True)
def free_start_terms_at(moments, at, square, gram, h, linear):
    """:func:`free_start_terms` of a move of ``h`` samples with moments ``b = moments[at]``
    (7, 4) and ``c = square`` (the dynamic program's column of moments)."""
    g00, g01, g11 = gram[h, 0, 0], gram[h, 0, 1], gram[h, 1, 1]
    g02, g03, g12, g13 = gram[h, 0, 2], gram[h, 0, 3], gram[h, 1, 2], gram[h, 1, 3]
    det = g00 * g11 - g01 * g01
    usable = h >= MIN_BOUND_SAMPLES and det > 1e-12 * g00 * g11
    if not usable:
        return False, 0.0, 0.0, 0.0, 0.0
    ia00, ia01, ia11 = g11 / det, -g01 / det, g00 / det  # A⁻¹
    m00, m01 = ia00 * g02 + ia01 * g12, ia00 * g03 + ia01 * g13  # A⁻¹ B
    m10, m11 = ia01 * g02 + ia11 * g12, ia01 * g03 + ia11 * g13
    s00 = gram[h, 2, 2] - (g02 * m00 + g12 * m10)
    s01 = gram[h, 2, 3] - (g02 * m01 + g12 * m11)
    s11 = gram[h, 3, 3] - (g03 * m01 + g13 * m11)
    constant = square
    for k in range(7):
        a0, a1 = moments[at, k, 0], moments[at, k, 1]
        constant -= a0 * (ia00 * a0 + ia01 * a1) + a1 * (ia01 * a0 + ia11 * a1)
        linear[k, 0] = moments[at, k, 2] - (m00 * a0 + m10 * a1)
        linear[k, 1] = moments[at, k, 3] - (m01 * a0 + m11 * a1)
    constant -= MOVE_BOUND_MARGIN * square
    return True, s00, s01, s11, constant


@njit(cache=True, nogil=True)
def free_start_terms(b, c, gram, t0, t1, linear):
    """The least error of the move ``t0 -> t1`` over its start pose and velocity, as a quadratic
    in its end ``(p1, v1)``.

    Minimising the move's quadratic form (:mod:`deduction.moves`) over ``x0 = (p0, v0)`` leaves
    ``constant + Σ_k (s00 p1_k² + 2 s01 p1_k v1_k + s11 v1_k² - 2 (linear[k, 0] p1_k +
    linear[k, 1] v1_k))`` with ``s = D - Bᵀ A⁻¹ B`` the Schur complement of the ``x0`` block
    ``A`` of ``G(h)`` (``B`` its cross block, ``D`` the end block), ``linear_k = b_k[2:] - Bᵀ
    A⁻¹ b_k[:2]`` and ``constant = c - Σ_k b_k[:2]ᵀ A⁻¹ b_k[:2]``, lowered by
    ``MOVE_BOUND_MARGIN · c``. Fills ``linear`` (7, 2); returns ``(usable, s00, s01, s11,
    constant)``, ``usable`` False when the move is too short for ``A`` to be invertible (the
    bound is then 0). ``b, c`` are the dense tables of :func:`deduction.moves.moment_tables`
    (:func:`free_start_terms_at` takes one column).
    """
    return free_start_terms_at(b[t0], t1, c[t0, t1], gram, t1 - t0, linear)


@njit(cache=True, nogil=True)
def _free_start_bound(b, c, gram, t0, t1, p1, v1, side, g_side, so_far, best):
    """Max over demonstrations of the least move error with a free start pose and velocity.

    The move ends at the key's pose and velocity ``p1, v1`` (R', 7); each demonstration's
    least error is :func:`free_start_terms`' quadratic. Fills ``side`` (R',) with the terms of
    ``(p1, v1)`` alone in the exact move error and ``g_side`` (R', 7, 2) with their cross
    coefficients with ``(p0, v0)``, which the exact move errors of the predecessors reuse.
    Returns as soon as ``so_far`` plus the running maximum reaches ``best``: the predecessors'
    least accumulated error ``so_far`` cannot then win, the caller skips them all (their terms
    are then not all filled). The full maximum (``best = inf``) is the same whatever the order
    of the demonstrations. :func:`dynamic_program` computes the same numbers inline (the
    quadratic once per id and move, the side terms only for keys the bound lets through);
    this is their reference form.
    """
    g = gram[t1 - t0]
    linear = np.empty((7, 2))
    usable, s00, s01, s11, constant = free_start_terms(b, c, gram, t0, t1, linear)
    bound = 0.0
    for i in range(side.shape[0]):
        own = 0.0  # the terms of (p1, v1) alone, and their cross coefficients with (p0, v0)
        least = constant
        for k in range(7):
            x, v = p1[i, k], v1[i, k]
            own += -2.0 * (x * b[t0, t1, k, 2] + v * b[t0, t1, k, 3])
            own += g[2, 2] * x * x + 2.0 * g[2, 3] * x * v + g[3, 3] * v * v
            g_side[i, k, 0] = 2.0 * (g[0, 2] * x + g[0, 3] * v)
            g_side[i, k, 1] = 2.0 * (g[1, 2] * x + g[1, 3] * v)
            least += x * (s00 * x + 2.0 * (s01 * v - linear[k, 0])) + v * (
                s11 * v - 2.0 * linear[k, 1]
            )
        side[i] = own
        if usable and least > bound:
            bound = least
            if so_far + bound >= best:
                return bound
    return bound


@njit(cache=True, nogil=True)
def cubic_inverses(gram: np.ndarray) -> np.ndarray:
    """``(S G(h) S)⁻¹`` per ``h`` with ``S = diag(1, 1/h, 1, 1/h)``, shape (L, 4, 4); zero where
    the move is too short (``h < MIN_BOUND_SAMPLES``) or ``G`` is nearly singular. The velocity
    weights ``h·h10, h·h11`` grow with ``h``, so ``G`` itself is ill-conditioned for long moves;
    ``S`` makes its four weights the τ-cubics ``h00, h10, h01, h11`` (condition a few hundred)."""
    length = gram.shape[0]
    out = np.zeros((length, 4, 4))
    for h in range(MIN_BOUND_SAMPLES, length):
        scale = np.array([1.0, 1.0 / h, 1.0, 1.0 / h])
        scaled = gram[h] * scale[:, None] * scale[None, :]
        if np.linalg.cond(scaled) < 1e10:
            out[h] = np.linalg.inv(scaled)
    return out


@njit(cache=True, nogil=True, inline="always")
def cubic_bound(moments, at, square, inverses, h):
    """The least error of a move of ``h`` samples over all four of its ends, lowered by
    ``MOVE_BOUND_MARGIN · c``: ``c - Σ_k b_kᵀ G⁻¹ b_k`` with ``b = moments[at]`` (7, 4) and
    ``c = square``, in the scaled basis of :func:`cubic_inverses`; 0 for short moves."""
    if h < MIN_BOUND_SAMPLES or inverses[h, 0, 0] == 0.0:
        return 0.0
    inverse_h = 1.0 / h
    total = square - MOVE_BOUND_MARGIN * square
    for k in range(7):
        b0, b1 = moments[at, k, 0], moments[at, k, 1] * inverse_h
        b2, b3 = moments[at, k, 2], moments[at, k, 3] * inverse_h
        for a in range(4):
            x = b0 if a == 0 else (b1 if a == 1 else (b2 if a == 2 else b3))
            total -= x * (inverses[h, a, 0] * b0 + inverses[h, a, 1] * b1
                          + inverses[h, a, 2] * b2 + inverses[h, a, 3] * b3)  # fmt: skip
    return total if total > 0.0 else 0.0
