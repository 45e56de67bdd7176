"""An upper bound of ``E*(V)`` from the same demonstrations at a coarser rate.

At a tracker's own rate (60-240 Hz) the events are those of 30 Hz: only the cost grows. So
the search is first run on every ``k``-th sample (:func:`decimated`, ``k = floor(rate /
COARSE_RATE)``), where it is about ``k³`` times cheaper. Its optimal motion index, mapped to
the fine samples (:func:`mapped_segments`), is a motion index of the fine problem, and its
exact error there (:func:`motion_index_error`, every term computed as docs/method.md says)
bounds ``E*(V)`` from above. The mapped boundaries are off by a sample or two, which at the fine
rate costs much (1.3-2.5 times ``E*`` on the rates benchmark's sets), so the search is then run
at the fine rate on the start samples near them only (:func:`polish_limits`): its optimum, a
motion index too, came to 1.00-1.18 times ``E*``. These are bounds only: the fine search is the
exact one, it only skips what a bound proves cannot win (:mod:`deduction.validation`).
"""

from __future__ import annotations

import dataclasses
import math

import numpy as np

from deduction.distances import squared_distances_into
from deduction.moves import hermite_curve
from deduction.preprocess import Prepared
from deduction.similar import similar_rows

COARSE_RATE = 30.0  # Hz: the rate of the coarse search (the dissertation's, the FASTRAK's)


def coarse_factor(rate: float) -> int:
    """``k``: every ``k``-th sample makes the coarse demonstrations (1: no coarse search)."""
    return max(1, int(math.floor(rate / COARSE_RATE + 1e-9)))


def decimated(prepared: Prepared, factor: int) -> Prepared:
    """Every ``factor``-th sample of every demonstration (from sample 0), ``m`` divided by it
    (rounded up, so that a mapped delicate motion is at least ``m`` fine samples long)."""
    return dataclasses.replace(
        prepared,
        poses=tuple(p[::factor] for p in prepared.poses),
        scaled_poses=tuple(p[::factor] for p in prepared.scaled_poses),
        min_samples=max(1, math.ceil(prepared.min_samples / factor)),
        rate=prepared.rate / factor,
    )


def mapped_segments(
    segments: tuple[tuple[int, int, int], ...], factor: int, length: int, min_samples: int
) -> tuple[tuple[int, int, int], ...]:
    """Coarse segments ``(n, l, s)`` as fine ones ``(k n, min(k l + k - 1, L - 1), s)``: each
    covers the fine samples of its coarse ones, so they keep their order and gaps, and a
    coarse delicate motion of ``ceil(m / k)`` samples or more is ``m`` fine ones or more,
    except the last when it is cut at ``L - 1``: that one starts ``m - 1`` samples before its
    end instead (which may overlap the one before it: then the result is no motion index and
    :func:`motion_index_error` says so)."""
    mapped = []
    for n, l, s in segments:
        start, end = factor * n, min(factor * l + factor - 1, length - 1)
        if end - start + 1 < min_samples:
            start = end - min_samples + 1
        mapped.append((start, end, s))
    return tuple(mapped)


def polish_limits(
    segments: tuple[tuple[int, int, int], ...], length: int, width: int, n_objects: int
) -> np.ndarray:
    """Where the polish of a mapped motion index looks (:func:`deduction.validation.validate`):
    ``limit`` (S, L) int64, per object, for :func:`deduction.similar.similar_rows`, 0 for start
    samples it skips. A fine optimum keeps the coarse one's delicate motions up to a few samples
    at each end (or splits one where it could have ended), so the starts within ``width``
    samples of every mapped start are searched on its object, up to ``width`` samples past its
    end, and those within ``width`` of the sample after every mapped end on the objects of that
    segment and the next one, up to ``width`` past the next one's end (past the last sample for
    the last). The mapped motion index itself is among them."""
    limit = np.zeros((n_objects, length), np.int64)
    for j, (n, l, s) in enumerate(segments):
        following, after = (segments[j + 1][1], segments[j + 1][2]) if j + 1 < len(segments) \
            else (length - 1, s)
        for anchor, end, objects in ((n, l, (s,)), (l + 1, following, (s, after))):
            lo, hi = max(0, anchor - width), min(length, anchor + width + 1)
            for o in objects:
                limit[o, lo:hi] = np.maximum(limit[o, lo:hi], min(length, end + width + 1))
    return limit


def motion_index_error(
    prepared: Prepared, index: int, segments: tuple[tuple[int, int, int], ...],
    paths: np.ndarray, lengths: np.ndarray,
) -> float:  # fmt: skip
    """``E(MI_V)`` of docs/method.md for the motion index ``segments`` of the validating
    demonstration ``index``: ``E_D`` of every delicate motion (the similar function's pass from
    its start, the search's kernel) and ``E_M`` of every move (summed sample by sample), each
    the maximum over the training demonstrations. ``paths`` (R', S, L_P max, 7) and
    ``lengths`` (R',) are the training paths (:class:`deduction.validation.TrainingPaths`).
    ``inf`` when a delicate motion cannot be followed or the segments are no motion index."""
    validating = prepared.scaled_poses[index]
    length, m = len(validating), prepared.min_samples
    n_training = paths.shape[0]
    total = 0.0
    previous_end = -1
    ends = []  # per segment: start pose, start velocity, end pose, end velocity (R', 7) each
    for n, l, s in segments:
        lam = l - n + 1
        if lam < m or n <= previous_end or l >= length:
            return math.inf
        previous_end = l
        cost = np.zeros((n_training, lam, paths.shape[2]))
        for i in range(n_training):
            squared_distances_into(paths[i, s, : lengths[i]], validating[n : l + 1], cost[i])
        limit = np.zeros(lam, np.int64)
        limit[0] = lam
        offsets, delicate, first, second, before_last, last = similar_rows(
            cost, lengths, m, math.inf, limit
        )
        at = lam - m  # the row of start 0 begins at end sample m - 1
        if at >= offsets[1] - offsets[0]:
            return math.inf
        total += float(delicate[at])
        rows = np.arange(n_training)
        path = paths[rows, s]
        ends.append((path[rows, first[:, at]], path[rows, second[:, at]] - path[rows, first[:, at]],
                     path[rows, last[:, at]],
                     path[rows, last[:, at]] - path[rows, before_last[:, at]]))  # fmt: skip
    if not ends:
        return math.inf
    rest = np.zeros(7)
    moves = [(0, validating[0][None].repeat(n_training, 0), np.zeros((n_training, 7)),
              segments[0][0], ends[0][0], ends[0][1])]  # fmt: skip
    for j in range(1, len(segments)):
        moves.append((segments[j - 1][1], ends[j - 1][2], ends[j - 1][3], segments[j][0],
                      ends[j][0], ends[j][1]))  # fmt: skip
    moves.append((segments[-1][1], ends[-1][2], ends[-1][3], length - 1,
                  validating[-1][None].repeat(n_training, 0), rest[None].repeat(n_training, 0)))
    for t0, p0, v0, t1, p1, v1 in moves:
        if t1 - t0 < 2:
            continue
        worst = 0.0
        for i in range(n_training):
            curve = hermite_curve(p0[i], v0[i], p1[i], v1[i], t0, t1)[1:-1]
            worst = max(worst, float(np.sum((validating[t0 + 1 : t1] - curve) ** 2)))
        total += worst
    return total
