"""Tests of deduction.dtw: the DTW position error of Tables 4.4 and 4.7."""

import numpy as np
import pytest
import spec_reference as ref

from deduction import dtw_position_error


def test_hand_computed_case():
    a = np.array([[0.0, 0, 0], [1, 0, 0], [2, 0, 0]])
    b = np.array([[0.0, 0, 0], [2, 0, 0]])
    # path (0,0) (1,0) (2,1) or (0,0) (1,1) (2,1): costs 0 + 1 + 0 over 3 pairs
    assert dtw_position_error(a, b) == pytest.approx(1 / 3)


def test_identical_and_time_warped_trajectories_have_no_error():
    a = np.random.default_rng(0).normal(size=(8, 7))
    assert dtw_position_error(a, a) == 0.0
    assert dtw_position_error(a, np.repeat(a, 2, axis=0)) == 0.0


@pytest.mark.parametrize("seed", range(8))
def test_equals_the_reference(seed):
    rng = np.random.default_rng(seed)
    a = rng.normal(size=(int(rng.integers(1, 15)), 3))
    b = rng.normal(size=(int(rng.integers(1, 15)), 7))
    assert dtw_position_error(a, b) == pytest.approx(ref.dtw_position_error(a, b), rel=1e-12)
    assert dtw_position_error(a, b) == pytest.approx(dtw_position_error(b, a), rel=1e-12)


def test_bad_input_names_the_trajectory():
    with pytest.raises(ValueError, match="trajectory b"):
        dtw_position_error(np.zeros((3, 3)), np.zeros((3, 2)))
    with pytest.raises(ValueError, match="trajectory a has a non-finite position at sample 1"):
        dtw_position_error(np.array([[0, 0, 0], [np.nan, 0, 0]]), np.zeros((2, 3)))
