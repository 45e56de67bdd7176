"""Algorithm 1: every demonstration validates once against all the others (docs/method.md)."""

from __future__ import annotations

import numbers
from collections.abc import Iterator, Sequence
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass

import numpy as np

from deduction.demonstration import Demonstration, DemonstrationTypeError, Segment
from deduction.events import merge_events
from deduction.precedence import Match, Precedence, learn_precedence
from deduction.preprocess import prepare
from deduction.validation import validate

DEFAULT_MIN_DURATION = 0.3  # s, the shortest cognisable event (dissertation 3.1.2, [59])
DEFAULT_WORKERS = 1  # threads: 2 gave no speed-up on these 2-core, ~1-core-throughput machines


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
    matches : tuple of tuple of Match
        Per segment of ``segments``, per training demonstration (input order, ``V*`` left
        out): where the similar function matched that delicate motion best in it, and how
        well (:class:`deduction.precedence.Match`); :attr:`precedence` orders ``events`` by
        them. Empty for a Deduction built without them.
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
    matches: tuple[tuple[Match, ...], ...] = ()

    @property
    def rate(self) -> float:
        """Sampling rate of the demonstrations, Hz."""
        return self.validating.rate

    @property
    def precedence(self) -> Precedence:
        """The partial order over ``events`` that every demonstration kept
        (:func:`deduction.precedence.learn_precedence`; ``print`` it)."""
        return learn_precedence(self.events, self.segments, self.matches, self.min_samples)


def _check_demonstration_types(demonstrations: object) -> None:
    """Refuse anything but a sequence of ``Demonstration`` (naming the first that is not)."""
    if isinstance(demonstrations, str | bytes) or not isinstance(demonstrations, Sequence):
        hint = " (make it a list first)" if isinstance(demonstrations, Iterator) else ""
        raise DemonstrationTypeError(
            "demonstrations must be a sequence (list or tuple) of deduction.Demonstration; "
            f"got {type(demonstrations).__name__}{hint}"
        )
    for index, demo in enumerate(demonstrations):
        if not isinstance(demo, Demonstration):
            raise DemonstrationTypeError(
                f"demonstration {index} is a {type(demo).__name__}, not a "
                "deduction.Demonstration"
            )


def _check_argument_types(min_duration: object, background: object, workers: object) -> None:
    """Refuse option values of the wrong type: a text ``"0.3"`` is not a duration."""
    if isinstance(min_duration, bool | np.bool_) or not isinstance(min_duration, numbers.Real):
        raise TypeError(
            f"min_duration must be a real number of seconds; got "
            f"{type(min_duration).__name__} {min_duration!r}"
        )
    if not isinstance(background, bool | np.bool_):
        raise TypeError(f"background must be True or False; got {background!r}")
    if workers is not None and (
        isinstance(workers, bool | np.bool_) or not isinstance(workers, numbers.Integral)
    ):
        raise TypeError(f"workers must be an int; got {type(workers).__name__} {workers!r}")


def deduce(
    demonstrations: Sequence[Demonstration],
    min_duration: float = DEFAULT_MIN_DURATION,
    background: bool = True,
    *,
    workers: int | None = None,
) -> Deduction:
    """Deduce the intention from demonstrations (docs/method.md, Algorithm 1 of the dissertation).

    Parameters
    ----------
    demonstrations : sequence of Demonstration
        At least two, with one rate and the same object names.
    min_duration : float
        Shortest delicate motion, seconds; ``m = ceil(min_duration · rate)`` samples.
    background : bool
        Append a ``"background"`` object at the origin unless one is present.
    workers : int, optional
        Threads validating demonstrations in parallel (the numba kernels release the GIL);
        default 1, as 2 measured no faster here. The result does not depend on it.

    Returns
    -------
    Deduction
        The exact optimum ``MI**`` with the scores of every demonstration.

    Raises
    ------
    ValueError
        Naming the demonstration, sample or object that is wrong (a
        :class:`~deduction.DemonstrationError` for the demonstrations).
    TypeError
        ``demonstrations`` not a sequence of ``Demonstration`` (a
        :class:`~deduction.DemonstrationTypeError`, also a ``DemonstrationError``), or an
        option of the wrong type.
    """
    _check_demonstration_types(demonstrations)
    _check_argument_types(min_duration, background, workers)
    prepared = prepare(demonstrations, min_duration, background)
    if workers is None:
        workers = DEFAULT_WORKERS
    if workers < 1:
        raise ValueError(f"workers must be at least 1; got {workers}")
    indices = range(len(demonstrations))
    if workers == 1:
        results = [validate(prepared, index) for index in indices]
    else:
        with ThreadPoolExecutor(max_workers=workers) as pool:
            results = list(pool.map(lambda index: validate(prepared, index), indices))
    scores = tuple(r.total_error / len(p) for r, p in zip(results, prepared.poses, strict=True))
    best = int(np.argmin(scores))
    names = prepared.names
    motion_indices = tuple(
        tuple(Segment(n, l, names[s]) for n, l, s in r.segments) for r in results
    )
    training = [r for r in range(len(demonstrations)) if r != best]
    matches = tuple(
        tuple(Match(r, start, end, error)
              for r, (start, end, error) in zip(training, per_segment, strict=True))
        for per_segment in results[best].matches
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
        matches=matches,
    )
