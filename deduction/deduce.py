"""Algorithm 1: every demonstration validates once against all the others (SPEC.md)."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from deduction.demonstration import Demonstration, Segment
from deduction.events import merge_events
from deduction.keys import end_keys, key_poses, start_keys
from deduction.moves import gram_tables, moment_tables
from deduction.preprocess import Prepared, prepare
from deduction.search import FROM_START, NO_PREDECESSOR, dynamic_program, last_moves
from deduction.similar import similar_tables
from deduction.transform import training_in_environment

DEFAULT_MIN_DURATION = 0.3  # s, the shortest cognisable event (dissertation 3.1.2, [59])


@dataclass(frozen=True, eq=False)
class Deduction:
    """The deduced intention.

    Attributes
    ----------
    validating_index : int
        Index of ``V*`` in the input, the demonstration whose optimum has the least ``E*/L``.
    segments : tuple of Segment
        ``MI**``: the raw optimal delicate motions of ``V*`` (inclusive samples, object names).
    events : tuple of Segment
        ``segments`` merged into events (runs on one object with gaps shorter than ``m``).
    error : float
        ``E*(V*) / L_V*``.
    scores : tuple of float
        ``E*(V) / L_V`` for every demonstration, input order.
    motion_indices : tuple of tuple of Segment
        The optimal motion index of every demonstration as ``V``, input order.
    validating : Demonstration
        ``V*`` as preprocessed (continuous quaternions), with the background object if added.
    object_names : tuple of str
        Object names in index order.
    min_samples : int
        ``m``.
    """

    validating_index: int
    segments: tuple[Segment, ...]
    events: tuple[Segment, ...]
    error: float
    scores: tuple[float, ...]
    motion_indices: tuple[tuple[Segment, ...], ...]
    validating: Demonstration
    object_names: tuple[str, ...]
    min_samples: int

    @property
    def rate(self) -> float:
        """Sampling rate of the demonstrations, Hz."""
        return self.validating.rate


@dataclass(frozen=True)
class ValidationResult:
    """The optimum for one validating demonstration."""

    total_error: float  # E*(V), scaled units
    segments: tuple[tuple[int, int, int], ...]  # (n, l, s)


def validate(prepared: Prepared, index: int) -> ValidationResult:
    """``E*(V)`` and its minimiser for the demonstration ``index`` as ``V``."""
    validating = prepared.scaled_poses[index]
    training = [r for r in range(len(prepared.scaled_poses)) if r != index]
    n_objects = len(prepared.names)
    length = len(validating)
    m = prepared.min_samples
    longest = max(2 * len(prepared.scaled_poses[r]) - 1 for r in training)
    paths = np.zeros((len(training), n_objects, longest, 7))
    shape = (len(training), n_objects, length, length)
    errors = np.empty(shape)
    first, second, before_last, last = (np.empty(shape, np.int32) for _ in range(4))
    for i, r in enumerate(training):
        for s in range(n_objects):
            path = training_in_environment(
                prepared.scaled_poses[r],
                prepared.scaled_objects[r, s],
                prepared.scaled_objects[index, s],
                validating[0, 3:],
            )
            paths[i, s, : len(path)] = path
            (errors[i, s], first[i, s], second[i, s], before_last[i, s], last[i, s]) = (
                similar_tables(path, validating, m)
            )
    delicate = errors.max(axis=0)
    start_of, start_sample, start_object, start_end, start_offsets = start_keys(
        first, second, delicate
    )
    end_of, end_sample, end_object, end_start, end_offsets = end_keys(
        before_last, last, delicate
    )
    start_pose, start_velocity = key_poses(
        paths, first, second, start_object, start_sample, start_end, at_second=True
    )
    end_pose, end_velocity = key_poses(
        paths, before_last, last, end_object, end_start, end_sample, at_second=False
    )
    b, c = moment_tables(validating)
    gram = gram_tables(length)
    accumulated, best_start, predecessor = dynamic_program(
        validating, delicate, start_of, start_offsets, start_pose, start_velocity,
        end_of, end_sample, end_offsets, end_pose, end_velocity, b, c, gram, m,
    )  # fmt: skip
    totals = accumulated + last_moves(validating, end_sample, end_pose, end_velocity, b, c, gram)
    if totals.size == 0 or not np.isfinite(totals.min()):
        raise ValueError(
            f"demonstration {index}: no motion index has a finite error (no delicate candidate "
            "can be followed by every training demonstration)"
        )
    end = int(np.argmin(totals))
    segments = []
    while True:
        n, l, s = int(best_start[end]), int(end_sample[end]), int(end_object[end])
        segments.append((n, l, s))
        end = int(predecessor[start_of[s, n, l]])
        if end in (FROM_START, NO_PREDECESSOR):
            break
    return ValidationResult(float(totals.min()), tuple(reversed(segments)))


def deduce(
    demonstrations: Sequence[Demonstration],
    min_duration: float = DEFAULT_MIN_DURATION,
    background: bool = True,
) -> Deduction:
    """Deduce the intention from demonstrations (SPEC.md, Algorithm 1 of the dissertation).

    Parameters
    ----------
    demonstrations : sequence of Demonstration
        At least two, with one rate and the same object names.
    min_duration : float
        Shortest delicate motion, seconds; ``m = ceil(min_duration · rate)`` samples.
    background : bool
        Append a ``"background"`` object at the origin unless one is present.

    Returns
    -------
    Deduction
        The exact optimum ``MI**`` with the scores of every demonstration.

    Raises
    ------
    ValueError
        Naming the demonstration, sample or object that is wrong.
    """
    prepared = prepare(demonstrations, min_duration, background)
    results = [validate(prepared, index) for index in range(len(demonstrations))]
    scores = tuple(r.total_error / len(p) for r, p in zip(results, prepared.poses, strict=True))
    best = int(np.argmin(scores))
    names = prepared.names
    motion_indices = tuple(
        tuple(Segment(n, l, names[s]) for n, l, s in r.segments) for r in results
    )
    validating = Demonstration(
        prepared.poses[best],
        dict(zip(names, prepared.objects[best], strict=True)),
        prepared.rate,
        demonstrations[best].labels,
    )
    return Deduction(
        validating_index=best,
        segments=motion_indices[best],
        events=merge_events(motion_indices[best], prepared.min_samples),
        error=scores[best],
        scores=scores,
        motion_indices=motion_indices,
        validating=validating,
        object_names=names,
        min_samples=prepared.min_samples,
    )
