"""The three readings of a DTW alignment beside Table 4.4's."""

import numpy as np
import pytest

from deduction import dtw_position_error
from experiments.dtw_readings import dtw_readings, warping_path


def _line(count: int, offset: float = 0.0) -> np.ndarray:
    t = np.linspace(0.0, 1.0, count)
    return np.column_stack([t, 0 * t + offset, 0 * t])


def test_the_mean_along_the_path_is_the_projects_reading():
    rng = np.random.default_rng(0)
    a, b = rng.normal(size=(40, 3)) * 0.05, rng.normal(size=(55, 7)) * 0.05
    readings = dtw_readings(a, b)
    assert readings.mean_path == pytest.approx(dtw_position_error(a, b), rel=1e-12)
    assert readings.rms_path >= readings.mean_path  # RMS >= mean of the same distances
    rows, cols, distances = warping_path(a, b)
    assert (rows[0], cols[0], rows[-1], cols[-1]) == (0, 0, 39, 54)
    assert np.all(np.diff(rows) >= 0) and np.all(np.diff(cols) >= 0)
    assert np.all(np.diff(rows) + np.diff(cols) >= 1)  # steps (1,0), (0,1), (1,1)
    np.testing.assert_allclose(distances, np.linalg.norm(a[rows] - b[cols, :3], axis=1))


def test_a_constant_offset_reads_the_same_three_ways():
    readings = dtw_readings(_line(30, 0.02), _line(30))
    for value in (readings.mean_path, readings.rms_path, readings.rms_test):
        assert value == pytest.approx(0.02, abs=1e-12)


def test_rms_over_the_test_counts_each_test_sample_once():
    # the generated trajectory lingers far away at one end: the path repeats that test sample
    generated = np.vstack([_line(10), np.repeat([[1.0, 0.3, 0.0]], 30, axis=0)])
    test = _line(10)
    readings = dtw_readings(generated, test)
    _, cols, distances = warping_path(generated, test)
    per_sample = [np.mean(distances[cols == j] ** 2) for j in range(len(test))]
    assert readings.rms_test == pytest.approx(np.sqrt(np.mean(per_sample)))
    assert readings.rms_test < readings.rms_path  # the repeats weigh less


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="generated"):
        dtw_readings(np.zeros((0, 3)), _line(5))
    with pytest.raises(ValueError, match="test"):
        dtw_readings(_line(5), np.full((4, 3), np.nan))
