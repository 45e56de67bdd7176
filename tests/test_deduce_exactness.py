"""The fast ``deduction.deduce`` / ``generate`` / ``dtw_position_error`` against the slow reference.

docs/method.md asks for an exact optimum: ``E*(V)`` to a relative 1e-9 for every validating
demonstration, whatever pruning the fast path does. Every case below is a seeded input small
enough for the plain-numpy reference (``tests/spec_reference.py``, written from
docs/method.md alone).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable

import demo_factory as factory
import numpy as np
import pytest
import spec_reference as ref

from deduction import BACKGROUND, Demonstration

try:
    from deduction import deduce, dtw_position_error, generate
except ImportError as missing:  # the fast path is written in parallel with these tests
    pytestmark = pytest.mark.skip(reason=f"deduction.deduce is not importable yet: {missing}")

RELATIVE = 1e-9  # docs/method.md, Objective: the same E* to a relative 1e-9
# An exact optimum of 0 (duplicated demonstrations) leaves float residue around 1e-31 from the
# Hermite terms, where a relative comparison means nothing. 1e-24 (scaled units squared) is a
# position difference of 1e-12 sigma; every other case here has E* of order 1.
ZERO = 1e-24
Builder = Callable[[np.random.Generator], list[Demonstration]]


def _random(count: int, lengths: tuple[int, int], names: tuple[str, ...]) -> Builder:
    return lambda rng: factory.random_demonstrations(rng, count, lengths, names)


def _pouring(
    count: int, names: tuple[str, ...], shuffle: bool = True, yaw_spread: float = 0.0
) -> Builder:
    return lambda rng: factory.pouring_demonstrations(
        rng, count, names, (4, 6), (2, 3), shuffle_order=shuffle, yaw_spread=yaw_spread
    )


def _flipped(builder: Builder) -> Builder:
    """Demonstration 1 with random per-sample sign flips, the last one negated as a whole."""

    def build(rng: np.random.Generator) -> list[Demonstration]:
        demos = builder(rng)
        demos[1] = factory.with_flipped_signs(rng, demos[1])
        demos[-1] = factory.with_flipped_signs(rng, demos[-1], whole=True)
        return demos

    return build


def _own_background(builder: Builder) -> Builder:
    """Demonstrations that already name a background object (it must not be appended twice)."""

    def build(rng: np.random.Generator) -> list[Demonstration]:
        return [d.with_objects({**d.objects, BACKGROUND: (0, 0, 0, 0)}) for d in builder(rng)]

    return build


def _duplicated(builder: Builder) -> Builder:
    """The first demonstration twice: E* = 0 for both, every score tied."""
    return lambda rng: [builder(rng)[0]] * 2


def _at_30_hz(rng: np.random.Generator) -> list[Demonstration]:
    return factory.random_demonstrations(rng, 3, (10, 13), ("B",), rate=30.0)


def _pouring_30_hz(rng: np.random.Generator) -> list[Demonstration]:
    """Long enough (40-50 samples, m = 6) for the coarse pass's stride and bounded columns."""
    return factory.pouring_demonstrations(
        rng, 3, ("B", "C"), (10, 14), (5, 8), shuffle_order=True, rate=30.0
    )


def _pouring_30_hz_four(rng: np.random.Generator) -> list[Demonstration]:
    """Four demonstrations at 30 Hz (m = 6): the move bound's early stop after the first."""
    return factory.pouring_demonstrations(
        rng, 4, ("B", "C"), (6, 8), (3, 4), shuffle_order=True, rate=30.0
    )


def _pouring_at(rate: float) -> Builder:
    """The long pouring inputs (40-50 samples) labelled ``rate`` Hz: from 90 Hz on the search
    bounds itself by the coarse rate's optimum and the fine search near it (deduction.coarse)."""
    return lambda rng: factory.pouring_demonstrations(
        rng, 3, ("B", "C"), (10, 14), (5, 8), shuffle_order=True, rate=rate
    )


def _held(builder: Builder) -> Builder:
    """Every sample held for two samples: equal costs, ties in every window and column argmin."""

    def build(rng: np.random.Generator) -> list[Demonstration]:
        return [
            Demonstration(np.repeat(d.poses, 2, axis=0), objects=d.objects, rate=d.rate)
            for d in builder(rng)
        ]

    return build


# name -> (builder, min_duration s, background); at 10 Hz m = 1 (0.05 s), 2 (0.2 s), 3 (0.25 s).
CASES: dict[str, tuple[Builder, float, bool]] = {
    **{f"random-2x1-{k}": (_random(2, (10, 14), ("B",)), 0.2, True) for k in range(4)},
    **{f"random-3x2-{k}": (_random(3, (10, 14), ("B", "C")), 0.25, True) for k in range(4)},
    **{f"random-4x1-{k}": (_random(4, (9, 12), ("B",)), 0.2, True) for k in range(2)},
    **{f"random-lengths-{k}": (_random(3, (9, 20), ("B",)), 0.25, True) for k in range(2)},
    **{
        f"random-nobackground-{k}": (_random(3, (10, 13), ("B", "C")), 0.2, False) for k in range(2)
    },
    **{f"pouring-2obj-{k}": (_pouring(3, ("B", "C")), 0.25, True) for k in range(4)},
    **{f"pouring-3obj-{k}": (_pouring(2, ("B", "C", "D")), 0.25, True) for k in range(2)},
    **{f"pouring-yawed-{k}": (_pouring(3, ("B", "C"), True, 1.2), 0.25, True) for k in range(2)},
    **{f"pouring-fixed-order-{k}": (_pouring(3, ("B", "C"), False), 0.2, True) for k in range(2)},
    **{
        f"flipped-random-{k}": (_flipped(_random(3, (10, 13), ("B",))), 0.2, True) for k in range(2)
    },
    **{f"flipped-pouring-{k}": (_flipped(_pouring(3, ("B", "C"))), 0.25, True) for k in range(2)},
    "own-background": (_own_background(_random(3, (10, 12), ("B",))), 0.2, True),
    "random-m3-0.3s": (_random(3, (10, 12), ("B",)), 0.3, True),
    "random-long": (_random(2, (24, 30), ("B",)), 0.25, True),
    "random-five": (_random(5, (8, 10), ("B",)), 0.2, True),
    "random-m1": (_random(3, (7, 9), ("B",)), 0.05, True),  # one-sample delicate motions
    "random-30hz": (_at_30_hz, 0.1, True),
    "random-forty": (_random(3, (36, 42), ("B",)), 0.3, True),
    "pouring-30hz-long": (_pouring_30_hz, 0.2, True),
    "pouring-90hz-long": (_pouring_at(90.0), 8 / 90, True),  # m = 8, k = 3
    "pouring-120hz-long": (_pouring_at(120.0), 6 / 120, True),  # m = 6, k = 4
    **{f"pouring-30hz-four-{k}": (_pouring_30_hz_four, 0.2, True) for k in range(2)},
    **{f"held-random-{k}": (_held(_random(3, (6, 8), ("B",))), 0.3, True) for k in range(2)},
    "held-pouring": (_held(_pouring(3, ("B", "C"), True)), 0.3, True),
    # four held 30 Hz demonstrations: keys of one start sample that agree on a demonstration's
    # path indices share the move bound's terms, and tie everywhere
    "held-pouring-30hz-four": (_held(_pouring_30_hz_four), 0.2, True),
    "duplicated": (_duplicated(_random(2, (12, 12), ("B", "C"))), 0.2, True),
}


# each case's tests in one xdist worker (pytest --dist loadgroup), where _case computes the slow
# reference once for all of them
CASE_PARAMS = [pytest.param(name, marks=pytest.mark.xdist_group(f"exactness-{name}"))
               for name in sorted(CASES)]


@functools.cache
def _case(name: str) -> tuple[list[Demonstration], ref.ReferenceDeduction, object]:
    builder, min_duration, background = CASES[name]
    demos = builder(np.random.default_rng(sum(map(ord, name))))
    expected = ref.deduce(demos, min_duration, background)
    return demos, expected, deduce(demos, min_duration=min_duration, background=background)


def _close(actual: float, expected: float) -> bool:
    return abs(actual - expected) <= max(RELATIVE * max(abs(actual), abs(expected)), ZERO)


@pytest.mark.parametrize("name", CASE_PARAMS)
def test_scores_are_the_exact_optimum_of_every_validating_demonstration(name: str) -> None:
    _, expected, result = _case(name)
    assert len(result.scores) == len(expected.scores)
    for v, (actual, wanted) in enumerate(zip(result.scores, expected.scores, strict=True)):
        assert _close(actual, wanted), f"{name}: demonstration {v}: {actual!r} != {wanted!r}"
    assert _close(result.error, expected.scores[expected.validating_index])


@pytest.mark.parametrize("name", CASE_PARAMS)
def test_validating_index_is_the_smallest_score(name: str) -> None:
    _, expected, result = _case(name)
    best = expected.scores[expected.validating_index]
    tied = [v for v, s in enumerate(expected.scores) if _close(s, best)]
    if len(tied) == 1:
        assert result.validating_index == expected.validating_index
    else:
        assert result.validating_index in tied


@pytest.mark.parametrize("name", CASE_PARAMS)
def test_segments_are_a_motion_index_achieving_the_optimum(name: str) -> None:
    _, expected, result = _case(name)
    prepared, v = expected.prepared, result.validating_index
    unknown = [s.obj for s in result.segments if s.obj not in prepared.object_names]
    assert not unknown, f"{name}: segments name unknown objects {unknown}"
    motion_index = [(s.start, s.end, prepared.object_names.index(s.obj)) for s in result.segments]
    achieved = ref.objective(prepared, v, motion_index, expected.tables[v])  # raises if invalid
    assert _close(achieved, expected.optima[v]), f"{name}: E(segments) {achieved} != E* "
    assert _close(achieved / len(prepared.scaled[v]), result.error)


@pytest.mark.parametrize("name", CASE_PARAMS)
def test_events_are_the_merged_segments(name: str) -> None:
    _, expected, result = _case(name)
    assert tuple(result.events) == ref.events(result.segments, expected.prepared.m)


@pytest.mark.parametrize("name", CASE_PARAMS)
def test_generate_equals_the_reference_generation(name: str) -> None:
    demos, expected, result = _case(name)
    rng = np.random.default_rng(len(name))
    names = [n for n in expected.prepared.object_names if n != BACKGROUND]
    environment = factory.random_objects(rng, names)
    start, end = (
        np.concatenate([rng.uniform(-0.3, 0.3, 3), q / np.linalg.norm(q)])
        for q in rng.normal(size=(2, 4))
    )
    actual = generate(result, environment, start=start, end=end, joins="faithful")
    wanted = ref.generate(
        expected.prepared, result.validating_index, result.segments, environment, start, end
    )
    np.testing.assert_allclose(actual, wanted, rtol=RELATIVE, atol=RELATIVE)


@pytest.mark.parametrize("name", CASE_PARAMS)
def test_every_validating_demonstration_gets_a_motion_index_achieving_its_optimum(
    name: str,
) -> None:
    # ``Deduction.motion_indices`` and ``min_samples`` are the fast path's documented extras.
    _, expected, result = _case(name)
    prepared = expected.prepared
    assert result.min_samples == prepared.m
    assert len(result.motion_indices) == len(prepared.scaled)
    for v, segments in enumerate(result.motion_indices):
        motion_index = [(s.start, s.end, prepared.object_names.index(s.obj)) for s in segments]
        achieved = ref.objective(prepared, v, motion_index, expected.tables[v])
        assert _close(achieved, expected.optima[v]), f"{name}: demonstration {v}"


# ----------------------------------------------------------------------------- DTW error
def test_dtw_position_error_prefers_the_diagonal_on_ties() -> None:
    # a x = 0, 0, 0 and b x = 0, 2, 1: cost 3 either by the diagonal (3 pairs) or via (3, 2),
    # (3, 1), (2, 1) (5 pairs); the diagonal is preferred, so 3 / 3 and not 3 / 5.
    a, b = np.zeros((3, 3)), np.zeros((3, 3))
    b[:, 0] = [0, 2, 1]
    assert dtw_position_error(a, b) == pytest.approx(1.0, rel=1e-12)


def test_dtw_position_error_hand_computed() -> None:
    origin, far = [0.0, 0.0, 0.0], [3.0, 4.0, 0.0]
    assert dtw_position_error(np.array([origin]), np.array([far])) == pytest.approx(5.0)
    assert dtw_position_error(np.array([origin, far]), np.array([origin])) == pytest.approx(2.5)
    a, b = np.zeros((3, 3)), np.zeros((2, 3))
    a[:, 0], b[:, 0] = [0, 1, 2], [0, 2]
    assert dtw_position_error(a, b) == pytest.approx(1 / 3, rel=RELATIVE)


@pytest.mark.parametrize("seed", range(8))
def test_dtw_position_error_equals_the_reference(seed: int) -> None:
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(int(rng.integers(1, 30)), 7))
    b = rng.normal(size=(int(rng.integers(1, 30)), 7))
    expected = ref.dtw_position_error(a, b)
    assert math.isclose(dtw_position_error(a, b), expected, rel_tol=RELATIVE)
