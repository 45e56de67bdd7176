"""Algorithm 1: every demonstration validates once against all the others (docs/method.md)."""

from __future__ import annotations

import numbers
from collections.abc import Iterator, Sequence
from dataclasses import dataclass

import numpy as np

from deduction.demonstration import Demonstration, DemonstrationTypeError, Segment
from deduction.events import merge_events
from deduction.matches import matches_of
from deduction.parallel import ValidationExecutor, default_workers, run_validations
from deduction.precedence import Match, Precedence, learn_precedence
from deduction.preprocess import prepare
from deduction.progress import Progress, Tracker, estimated_seconds
from deduction.validation import steps_per_validation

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
    def pieces_by_event(self) -> tuple[tuple[Segment, ...], ...]:
        """The raw delicate motions (``segments``) inside each of ``events``, by event."""
        return tuple(tuple(seg for seg in self.segments
                           if event.start <= seg.start and seg.end <= event.end)
                     for event in self.events)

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
    executor: ValidationExecutor | None = None,
    progress: Progress | bool | None = None,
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
        Threads validating demonstrations in parallel (the numba kernels release the GIL).
        Default: 1 inside a process-pool worker or a Ray task, for deductions estimated under
        half a second, and when no core is idle (watched for 50 ms in /proc/stat, or the load
        average); otherwise one per idle core, at most 2. The result does not depend on it.
    executor : optional
        Anything with ``concurrent.futures.Executor.submit`` (a process pool, or
        :class:`deduction.distributed.RayExecutor` for a Ray cluster): each validating
        demonstration becomes one task, and ``workers`` is ignored. The result is identical to
        the local one.
    progress : callable, bool or None
        A callable receives ``(steps done, steps in all)`` as the search proceeds (from worker
        threads, in order); True shows a tqdm bar on stderr; None (default) shows one only on an
        interactive stderr when the estimate exceeds a few seconds; False says nothing.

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

    Notes
    -----
    Before searching, the time is estimated from R, L and S
    (:func:`deduction.progress.estimated_seconds`): about
    ``1.4e-8 s · S · Σ_V (R - 1) · L_V^2.5 + 1.4e-9 s · Σ_V L_V³`` of one core. Measured CPU
    seconds of one worker (``tests/benchmarks/bench_deduction.py``, synthetic 4-cup pouring,
    S = 5 with the background, 30 Hz, 2-core machine; two workers take about 1/1.75 of the
    wall time on large sizes):

    - R = 8, L ~ 180 (6 s): 0.9-1.0 s; the simulator's virtual people (seeds 0-2): tidy
      1.7-2.0 s, lab 4.2-8.1 s
    - R = 8, L ~ 350 / 460 / 580: 4.4 / 9.6 / 15 s
    - R = 16, L ~ 180: 4 s; R = 16, L ~ 600: about 2.5 min (estimated before these figures)
    - R = 2, L ~ 1900 (a minute at 30 Hz): 65 s, 2.3 GB (the move tables grow as L³)

    Demonstrations that differ more from one another (real recordings) prune less and can take
    several times longer. Peak memory is about ``24 bytes · R · S · L²`` (similar tables and
    squared distances) plus ``232 bytes · L²`` (move tables) per validation running at once.
    """
    _check_demonstration_types(demonstrations)
    _check_argument_types(min_duration, background, workers)
    prepared = prepare(demonstrations, min_duration, background)
    lengths = [len(p) for p in prepared.poses]
    estimate = estimated_seconds(lengths, len(prepared.names))
    if workers is None:
        workers = default_workers(len(lengths), estimate)
    if workers < 1:
        raise ValueError(f"workers must be at least 1; got {workers}")
    total = len(lengths) * steps_per_validation(len(prepared.names))
    tracker = Tracker(total, progress, estimate / (1 if executor else workers))
    try:
        results = run_validations(prepared, workers, executor, tracker)
    finally:
        tracker.finish()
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
        for per_segment in matches_of(prepared, best, results[best].segments)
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
