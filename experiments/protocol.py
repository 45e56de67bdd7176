"""The evaluation protocol of sections 4.2 to 4.4: deduce on training demonstrations, generate
for each test demonstration's environment, and measure the DTW position error.
"""

from __future__ import annotations

import math
import time
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from deduction import Deduction, Demonstration
from experiments.analysis import derived_order, expected_derived_order, strictly_found

SegmentTuple = tuple[int, int, str]


@dataclass(frozen=True)
class StoredDemonstration:
    """A demonstration as plain arrays, kept in a task result for the figures (so reducers
    never regenerate demonstrations, which would follow any later change of the
    demonstrators)."""

    poses: np.ndarray
    labels: np.ndarray
    objects: dict[str, tuple[float, float, float, float]]
    rate: float

    @classmethod
    def of(cls, demo: Demonstration) -> StoredDemonstration:
        """Store ``demo``."""
        labels = np.asarray(demo.labels if demo.labels is not None else [""] * demo.length)
        return cls(np.array(demo.poses), labels.copy(), dict(demo.objects), demo.rate)

    def demonstration(self) -> Demonstration:
        """The stored demonstration back."""
        return Demonstration(self.poses, self.objects, self.rate, self.labels)


@dataclass(frozen=True)
class SplitResult:
    """The outcome of one train/test split (picklable: tuples, floats and arrays).

    Attributes
    ----------
    train, test : tuple of int
        Indices into the setting's demonstrations; ``test`` only those actually compared.
    validating : int
        Index (into the setting's demonstrations) of the validating demonstration V*.
    segments, events : tuple of (start, end, object)
        The deduction's raw optimum and its merged events, samples of V*.
    order : tuple of str
        Objects of the events that cover an action of V* (``analysis.derived_order``).
    correct : bool
        Whether ``order`` is the task's ground-truth order for V* (the intention found).
    errors : tuple of float
        DTW position error (m) of the generated trajectory against each test demonstration.
    deduce_seconds : float
        Wall time of ``deduction.deduce``.
    score : float
        ``E*(V*) / L_V*``.
    example : ndarray, shape (L_V*, 7) or None
        The trajectory generated for the first test demonstration's environment.
    intentions : tuple of tuple of (start, end, object)
        The derived events of every training demonstration as validating demonstration
        (Figs. 4.6, 4.11, 4.12, 4.18), training order.
    train_samples : int
        Samples in all training demonstrations together.
    kept_train, kept_test : tuple of StoredDemonstration
        With ``keep_demos``: the training demonstrations and the first test demonstration,
        for the figures; empty otherwise.
    strict : bool
        ``correct`` and no event of V* on an object V* does not act on
        (``analysis.strictly_found``).
    deduction : Deduction or None
        With ``keep_deduction``: the deduction itself (for its precedence); None otherwise.
    other_readings : tuple of (float, float)
        Per test demonstration, the two other readings of the same DTW alignment
        (``experiments.dtw_readings``): RMS along the warping path and RMS over the test
        demonstration's samples, m; ``errors`` is the mean along the path.
    """

    train: tuple[int, ...]
    test: tuple[int, ...]
    validating: int
    segments: tuple[SegmentTuple, ...]
    events: tuple[SegmentTuple, ...]
    order: tuple[str, ...]
    correct: bool
    errors: tuple[float, ...]
    deduce_seconds: float
    score: float
    example: np.ndarray | None
    intentions: tuple[tuple[SegmentTuple, ...], ...] = ()
    train_samples: int = 0
    kept_train: tuple[StoredDemonstration, ...] = ()
    kept_test: tuple[StoredDemonstration, ...] = ()
    strict: bool = False
    deduction: Deduction | None = None
    other_readings: tuple[tuple[float, float], ...] = ()

    @property
    def mean_error(self) -> float:
        """Mean DTW error over the test demonstrations (nan when none matched)."""
        return float(np.mean(self.errors)) if self.errors else math.nan

    def mean_reading(self, which: int) -> float:
        """Mean over the test demonstrations of the other reading ``which`` (0: RMS along the
        path, 1: RMS over the test length), m; nan when none matched or none was kept."""
        if not self.other_readings:
            return math.nan
        return float(np.mean([r[which] for r in self.other_readings]))


def _tuples(segments: Sequence[object]) -> tuple[SegmentTuple, ...]:
    return tuple((int(s.start), int(s.end), str(s.obj)) for s in segments)  # type: ignore[attr-defined]


STRICT_NOTE = (
    "intention_found_strict: in addition, no derived event of V* names an object V* does not "
    "act on (a wrong vessel, jar or toast); background pieces where the tool rests are "
    "allowed (experiments.analysis.strictly_found).")


def setting_stats(splits: Sequence[SplitResult]) -> dict[str, Any]:
    """A setting's row over its repetitions (the split results of one setting).

    Returns
    -------
    dict
        ``repetitions``; ``repetitions_with_tests`` (those with at least one comparison);
        ``comparisons``; ``error_m`` and ``error_sd_m``, the mean and standard deviation over
        those repetitions of their mean DTW error, m (None without any); ``intention_found``
        and ``intention_found_strict``, counts of repetitions; ``deduce_s``, the mean deduction
        time, s.
    """
    means = [s.mean_error for s in splits if s.errors]
    readings = [[s.mean_reading(w) for s in splits if s.other_readings] for w in (0, 1)]
    return {
        "repetitions": len(splits),
        "repetitions_with_tests": len(means),
        "comparisons": sum(len(s.errors) for s in splits),
        "error_m": float(np.mean(means)) if means else None,
        "error_sd_m": float(np.std(means)) if means else None,
        "error_rms_path_m": float(np.mean(readings[0])) if readings[0] else None,
        "error_rms_test_m": float(np.mean(readings[1])) if readings[1] else None,
        "intention_found": sum(s.correct for s in splits),
        "intention_found_strict": sum(s.strict for s in splits),
        "deduce_s": float(np.mean([s.deduce_seconds for s in splits])),
    }


TIMED_WORKERS = 1  # threads of every timed deduction: a time must not depend on an idle core


_warmed_up = False


def _warm_up() -> None:
    """Run the deduction once on a tiny input so numba's compile time is not measured."""
    global _warmed_up
    if _warmed_up:
        return
    from deduction import deduce

    t = np.linspace(0.0, 1.0, 12)[:, None]
    poses = np.hstack([t, 0.5 * t, 0.1 + 0 * t, np.ones_like(t), 0 * t, 0 * t, 0 * t])
    shift = np.array([0.01, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    demos = [Demonstration(poses + shift * k, {"B": (0.3 + 0.01 * k, 0.0, 0.0, 0.0)}, 30.0)
             for k in range(2)]
    deduce(demos, workers=TIMED_WORKERS)
    _warmed_up = True


def timed_deduce(demos: Sequence[Demonstration]):
    """``deduction.deduce`` on one thread (TIMED_WORKERS) with its wall time in seconds
    (compilation excluded). ``deduce``'s default starts a second thread when a core is idle,
    which would make the times (and Fig. 4.9's exponents) depend on what else the machine
    did; the result itself is the same either way."""
    from deduction import deduce
    from deduction.progress import CompileTimer

    _warm_up()
    began = time.perf_counter()
    with CompileTimer() as compiling:  # what the warm-up left to compile is not timed either
        result = deduce(list(demos), workers=TIMED_WORKERS)
    return result, time.perf_counter() - began - compiling.seconds


def generate_for(result: object, demo: Demonstration, joins: str = "faithful") -> np.ndarray:
    """The trajectory generated for ``demo``'s environment, from its start to its end pose;
    ``joins="faithful"`` (eq. 3.3, ``V*``'s sample times) as the chapter-4 reproductions
    compare it with the person's (docs/method.md, deviation 11)."""
    from deduction import generate

    return generate(result, dict(demo.objects), start=demo.poses[0], end=demo.poses[-1],
                    joins=joins)


def evaluate_split(
    demos: Sequence[Demonstration],
    train: Sequence[int],
    candidates: Sequence[int],
    *,
    match_order: bool,
    background_objects: Sequence[str] = (),
    max_tests: int | None = None,
    keep_demos: bool = False,
    keep_deduction: bool = False,
) -> SplitResult:
    """Deduce on ``demos[train]`` and compare generations with the test demonstrations.

    Parameters
    ----------
    demos : sequence of Demonstration
        All demonstrations of the setting, labelled.
    train : sequence of int
        Indices of the training demonstrations.
    candidates : sequence of int
        Indices that may serve as test data.
    match_order : bool
        Keep only candidates whose ground-truth operating order equals the generated
        trajectory's (Table 4.4's protocol for the pouring tasks).
    background_objects : sequence of str
        Objects fixed in every demonstration (coffee jars), seen as the background object.
    max_tests : int or None
        Compare with at most this many test demonstrations (quick sizes).
    keep_demos : bool
        Keep the training and the first test demonstration in the result (for figures).
    keep_deduction : bool
        Keep the :class:`~deduction.Deduction` in the result.
    """
    from deduction import dtw_position_error
    from deduction.events import merge_events
    from experiments.dtw_readings import dtw_readings

    training = [demos[i] for i in train]
    result, seconds = timed_deduce(training)
    validating = int(train[result.validating_index])
    labels = demos[validating].labels
    order = derived_order(result.events, labels)
    expected = expected_derived_order(labels, background_objects)
    correct = order == expected
    strict = strictly_found(result.events, labels, expected, background_objects)
    test = [i for i in candidates
            if not match_order or expected_derived_order(demos[i].labels,
                                                         background_objects) == order]
    test = test[:max_tests] if max_tests is not None else test
    errors, readings, example = [], [], None
    for index in test:
        generated = generate_for(result, demos[index])
        example = generated if example is None else example
        errors.append(float(dtw_position_error(generated[:, :3], demos[index].poses[:, :3])))
        other = dtw_readings(generated[:, :3], demos[index].poses[:, :3])
        readings.append((other.rms_path, other.rms_test))
    return SplitResult(
        train=tuple(int(i) for i in train), test=tuple(int(i) for i in test),
        validating=validating, segments=_tuples(result.segments),
        events=_tuples(result.events), order=order, correct=bool(correct),
        errors=tuple(errors), deduce_seconds=float(seconds), score=float(result.error),
        example=example,
        intentions=tuple(_tuples(merge_events(mi, result.min_samples))
                         for mi in result.motion_indices),
        train_samples=sum(d.length for d in training),
        kept_train=tuple(StoredDemonstration.of(d) for d in training) if keep_demos else (),
        kept_test=(StoredDemonstration.of(demos[test[0]]),) if keep_demos and test else (),
        strict=bool(strict),
        deduction=result if keep_deduction else None,
        other_readings=tuple(readings),
    )


def random_split(count: int, train_size: int, rng: np.random.Generator
                 ) -> tuple[tuple[int, ...], tuple[int, ...]]:
    """``train_size`` indices of ``range(count)`` drawn at random, and the rest, both sorted."""
    if not 2 <= train_size < count:
        raise ValueError(f"need 2 <= training demonstrations < {count}; got {train_size}")
    chosen = np.sort(rng.choice(count, size=train_size, replace=False))
    rest = np.setdiff1d(np.arange(count), chosen)
    return tuple(int(i) for i in chosen), tuple(int(i) for i in rest)
