"""Tests of deduction.validation: the two-pass search against the plain dynamic program."""

import numpy as np
import pytest
import spec_reference as ref
from demo_factory import pouring_demonstrations, random_demonstrations

from deduction.preprocess import prepare
from deduction.validation import (
    coarse_pass,
    similar_for,
    solve,
    steps_per_validation,
    validate,
)


@pytest.mark.parametrize("seed", range(4))
def test_optimum_equals_the_plain_program(seed):
    rng = np.random.default_rng(seed)
    demos = random_demonstrations(rng, 3, (6, 9), names=("B",))
    prepared = prepare(demos, 0.2, True)
    reference = ref.prepare(demos, 0.2, True)
    for v in range(3):
        expected, _ = ref.optimum(reference, v)
        assert validate(prepared, v).total_error == pytest.approx(expected, rel=1e-9)


def test_bound_keeps_the_optimum_and_refuses_below_it():
    demos = pouring_demonstrations(np.random.default_rng(3), 3, ("B", "C"))
    prepared = prepare(demos, 0.3, True)
    validating = prepared.scaled_poses[0]
    m = prepared.min_samples
    unbounded = solve(validating, similar_for(prepared, 0, len(validating), np.inf), m, np.inf)
    exact = unbounded.total_error
    short = solve(validating, similar_for(prepared, 0, 2 * m, np.inf), m, np.inf)
    assert short.total_error >= exact * (1 - 1e-12)
    bound = exact * (1 + 1e-7)
    bounded = solve(validating, similar_for(prepared, 0, len(validating), bound), m, bound)
    assert bounded.total_error == pytest.approx(exact, rel=1e-12)
    assert bounded.segments == unbounded.segments
    below = exact * (1 - 1e-6)
    assert solve(validating, similar_for(prepared, 0, len(validating), below), m, below) is None


def test_coarse_pass_bounds_the_optimum_from_above_with_starts_on_its_stride():
    demos = pouring_demonstrations(np.random.default_rng(5), 3, ("B", "C"))
    prepared = prepare(demos, 0.2, True)
    validating, m = prepared.scaled_poses[1], prepared.min_samples
    longest, stride = coarse_pass(m)
    assert stride > 1
    coarse = similar_for(prepared, 1, longest, np.inf, stride)
    starts = np.nonzero(np.isfinite(coarse.dense_delicate()).any(axis=(0, 2)))[0]
    assert len(starts) > 1 and (starts % stride == 0).all()
    first = solve(validating, coarse, m, np.inf)
    assert all(n % stride == 0 and l - n < longest for n, l, _ in first.segments)
    assert first.total_error >= validate(prepared, 1).total_error * (1 - 1e-12)


def test_validate_reports_every_step():
    demos = random_demonstrations(np.random.default_rng(2), 3, (8, 10), names=("B",))
    prepared = prepare(demos, 0.2, True)
    calls = []
    validate(prepared, 0, lambda: calls.append(1))
    assert len(calls) == steps_per_validation(len(prepared.names))
