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
    training = TrainingPaths.of(prepared, index)
    length = len(training.validating)
    found = []
    costs: dict[int, np.ndarray] = {}
    for n, l, s in segments:
        if s not in costs:
            costs[s] = training.cost_for(s)
        per_training = []
        for i in range(len(training.lengths)):
            limit = np.zeros(length, np.int64)
            limit[n] = l + 1  # the one row of V[n..]: candidates from n up to l
            offsets, error, first, _, _, last = similar_rows(
                costs[s][i : i + 1], training.lengths[i : i + 1], prepared.min_samples, np.inf,
                limit)  # fmt: skip
            at = int(offsets[n] + l - (n + prepared.min_samples - 1))
            per_training.append((float(first[0, at]) / 2.0, float(last[0, at]) / 2.0,
                                 float(error[at])))
        found.append(tuple(per_training))
    return tuple(found)
