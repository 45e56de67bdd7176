"""Seed sweep: the fast deduction against the slow reference on many seeded inputs.

Heavier than the unit tests of ``tests/test_deduce_exactness.py`` (which fix a few dozen
cases); run it by hand when the fast path changes::

    .venv/bin/python tests/benchmarks/sweep_exactness.py --seeds 0 150

For every seed it builds a random, pouring or sign-flipped input (2-4 demonstrations of 8-18
samples at 10 Hz, m = 2 or 3, background on or off); every tenth seed instead a long one (2-3
pouring demonstrations of 40-50 samples at 30 Hz, m = 6 or 9), and every tenth seed from 5 a
long one at a tracker's own rate (the same kind of input recorded at 60 or 120 Hz, m = 6, 8 or
9: the search at the coarse rate bounds the fine one, :mod:`deduction.coarse`); it checks every
score, every demonstration's motion index, the events and ``generate``. Prints each mismatch
and a summary.
"""

from __future__ import annotations

import argparse
import sys
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
from tqdm import tqdm

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import demo_factory as factory  # noqa: E402
import spec_reference as ref  # noqa: E402

from deduction import BACKGROUND, Demonstration, deduce, generate  # noqa: E402

RELATIVE = 1e-9  # docs/method.md: the same E* to a relative 1e-9
ZERO = 1e-24  # scaled units squared: float residue of an exact optimum of 0
MIN_DURATIONS = (0.2, 0.25, 0.3)  # s; m = 2, 3, 3 at 10 Hz

LONG_EVERY = 10  # every tenth seed builds a long input (the reference takes ~20 s on it)
Builder = Callable[[np.random.Generator], list[Demonstration]]
BUILDERS: tuple[tuple[str, Builder], ...] = (
    (
        "random",
        lambda rng: factory.random_demonstrations(
            rng, int(rng.integers(2, 5)), (8, 18), ("B", "C")[: int(rng.integers(1, 3))]
        ),
    ),
    (
        "pouring",
        lambda rng: factory.pouring_demonstrations(
            rng, int(rng.integers(2, 4)), ("B", "C"), (3, 6), (1, 3), shuffle_order=True
        ),
    ),
    (
        "flipped",
        lambda rng: [
            factory.with_flipped_signs(rng, d)
            for d in factory.pouring_demonstrations(rng, 3, ("B",), (3, 5), (1, 3))
        ],
    ),
)
LONG: tuple[str, Builder] = (
    "long",  # 30 Hz, 40-50 samples, m = 6, 8 or 9: the coarse pass's stride, bounded columns
    lambda rng: factory.pouring_demonstrations(
        rng, int(rng.integers(2, 4)), ("B", "C"), (10, 14), (5, 8), True, rate=30.0
    ),
)


HIGH_RATE_OFFSET = 5  # seeds 5, 15, 25, ...: a long input at a high rate
HIGH_RATES = (60.0, 120.0)  # Hz, alternately
HIGH_RATE_SAMPLES = (6, 8, 9)  # m at those rates, by seed (min_duration = m / rate)


def _high_rate(seed: int) -> tuple[float, float]:
    """The rate (Hz) and min_duration (s) of the high-rate input of ``seed``."""
    rate = HIGH_RATES[(seed // LONG_EVERY) % len(HIGH_RATES)]
    return rate, HIGH_RATE_SAMPLES[(seed // LONG_EVERY) % len(HIGH_RATE_SAMPLES)] / rate


def _close(actual: float, expected: float) -> bool:
    return abs(actual - expected) <= max(RELATIVE * max(abs(actual), abs(expected)), ZERO)


def mismatches(seed: int) -> list[str]:
    """Everything in which ``deduce``/``generate`` differ from the reference on input ``seed``."""
    name, build = BUILDERS[seed % len(BUILDERS)] if seed % LONG_EVERY else LONG
    rng = np.random.default_rng(10_000 + seed)
    min_duration, background = MIN_DURATIONS[seed % 3], seed % 5 != 0
    if seed % LONG_EVERY == HIGH_RATE_OFFSET:
        rate, min_duration = _high_rate(seed)
        name = f"long at {rate:.0f} Hz"
        demos = factory.pouring_demonstrations(
            rng, int(rng.integers(2, 4)), ("B", "C"), (10, 14), (5, 8), True, rate=rate
        )
    else:
        demos = build(rng)
    expected = ref.deduce(demos, min_duration, background)
    result = deduce(demos, min_duration=min_duration, background=background)
    prepared = expected.prepared
    found = [
        f"{name}: score {v}: {a!r} != {b!r}"
        for v, (a, b) in enumerate(zip(result.scores, expected.scores, strict=True))
        if not _close(a, b)
    ]
    for v, segments in enumerate(result.motion_indices):
        motion_index = [(s.start, s.end, prepared.object_names.index(s.obj)) for s in segments]
        achieved = ref.objective(prepared, v, motion_index, expected.tables[v])
        if not _close(achieved, expected.optima[v]):
            found.append(f"{name}: motion index {v}: E {achieved!r} != E* {expected.optima[v]!r}")
    if tuple(result.events) != ref.events(result.segments, prepared.m):
        found.append(f"{name}: events {result.events} are not the merge of {result.segments}")
    environment = factory.random_objects(rng, [n for n in prepared.object_names if n != BACKGROUND])
    rest = np.array([0.3, 0.0, 0.3, 1.0, 0.0, 0.0, 0.0])
    actual = generate(result, environment, start=rest, end=rest, joins="faithful")
    wanted = ref.generate(
        prepared, result.validating_index, result.segments, environment, rest, rest
    )
    if not np.allclose(actual, wanted, rtol=RELATIVE, atol=RELATIVE):
        found.append(f"{name}: generate differs by up to {np.abs(actual - wanted).max():.3g}")
    return found


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", nargs=2, type=int, default=(0, 150), metavar=("FIRST", "END"))
    args = parser.parse_args()
    started, failing = time.perf_counter(), 0
    seeds = range(*args.seeds)
    for seed in tqdm(seeds, desc="inputs"):
        found = mismatches(seed)
        failing += bool(found)
        for line in found:
            tqdm.write(f"seed {seed}: {line}")
    elapsed = time.perf_counter() - started
    print(f"{len(seeds)} inputs, {failing} with mismatches, {elapsed:.0f} s wall")
    sys.exit(1 if failing else 0)


if __name__ == "__main__":
    main()
