"""Where each delicate motion of ``V*`` matched best in each training demonstration.

The search keeps, per candidate, only ``E_D`` (the maximum over the training demonstrations)
and the ends of each training demonstration's optimal path. The precedence of events
(:mod:`deduction.precedence`) also needs each training demonstration's own ``E_sim`` of the
chosen delicate motions, so they are computed once more, for ``V*``'s segments only: one
similar-function pass per (segment, training demonstration) from the segment's start sample,
the same kernel the search runs, so the matches are the ones the search saw.
"""

from __future__ import annotations

import numpy as np

from deduction.distances import squared_distances_into
from deduction.preprocess import Prepared
from deduction.similar import similar_rows
from deduction.validation import TrainingPaths


def matches_of(
    prepared: Prepared, index: int, segments: tuple[tuple[int, int, int], ...]
) -> tuple[tuple[tuple[float, float, float], ...], ...]:
    """Per segment ``(n, l, s)`` of the validating demonstration ``index``, per training
    demonstration (input order without ``index``): the first and last sample of its best match
    (the optimal path's ends ``ρ_1, ρ_λ`` over 2, as ``P`` is resampled at half samples) and its
    own ``E_sim`` (scaled units)."""
    if not segments:
        return ()
    training = TrainingPaths.of(prepared, index, memory=0)  # the paths; distances per segment
    found = []
    for n, l, s in segments:
        lam = l - n + 1
        per_training = []
        for i in range(len(training.lengths)):
            # the pass from n reads the distances to V[n..l] only: those rows, not the table
            cost = np.zeros((1, lam, training.paths.shape[2]))
            squared_distances_into(training.paths[i, s, : training.lengths[i]],
                                   training.validating[n : l + 1], cost[0])  # fmt: skip
            limit = np.zeros(lam, np.int64)
            limit[0] = lam  # the one row of V[n..]: candidates from n up to l
            offsets, error, first, _, _, last = similar_rows(
                cost, training.lengths[i : i + 1], prepared.min_samples, np.inf, limit)
            at = int(lam - prepared.min_samples)  # the row begins at end sample m - 1
            per_training.append((float(first[0, at]) / 2.0, float(last[0, at]) / 2.0,
                                 float(error[at])))
        found.append(tuple(per_training))
    return tuple(found)
