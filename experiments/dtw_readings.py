"""Three readings of one DTW alignment, beside the one the project reports.

The dissertation reports Table 4.4's DTW error in metres without saying how the aligned
distances are summarised. The project uses the mean Euclidean distance along the warping
path (``deduction.dtw_position_error``: the path's accumulated cost over its number of
steps). Two other readings of the same optimal path are common, and Table 4.4 reports them
beside it (``experiments.pouring``):

* ``rms_path``: the root mean square of the distances along the same path;
* ``rms_test``: the root mean square over the test demonstration's samples of each sample's
  distance to what it is aligned with (the mean square over its aligned pairs), so every
  sample of the person counts once however often the path repeats it.

The path is the one of ``deduction.dtw_position_error`` (steps (1,0), (0,1), (1,1), the
diagonal preferred on ties), so ``mean_path`` equals that function's value.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numba import njit


@dataclass(frozen=True)
class DtwReadings:
    """One alignment's three summaries (m)."""

    mean_path: float
    rms_path: float
    rms_test: float


@njit(cache=True)
def _aligned(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    rows, cols = a.shape[0], b.shape[0]
    cost = np.empty((rows, cols))
    move = np.zeros((rows, cols), np.int8)  # 0 diagonal, 1 from above (i-1), 2 from left
    for i in range(rows):
        for j in range(cols):
            local = np.sqrt((a[i, 0] - b[j, 0]) ** 2 + (a[i, 1] - b[j, 1]) ** 2
                            + (a[i, 2] - b[j, 2]) ** 2)
            if i == 0 and j == 0:
                cost[i, j] = local
                continue
            best, step = np.inf, 0
            if i > 0 and j > 0:
                best, step = cost[i - 1, j - 1], 0
            if i > 0 and cost[i - 1, j] < best:
                best, step = cost[i - 1, j], 1
            if j > 0 and cost[i, j - 1] < best:
                best, step = cost[i, j - 1], 2
            cost[i, j], move[i, j] = local + best, step
    length = 0
    i, j = rows - 1, cols - 1
    rows_out = np.empty(rows + cols, np.int64)
    cols_out = np.empty(rows + cols, np.int64)
    distances = np.empty(rows + cols)
    while True:
        rows_out[length], cols_out[length] = i, j
        distances[length] = np.sqrt((a[i, 0] - b[j, 0]) ** 2 + (a[i, 1] - b[j, 1]) ** 2
                                    + (a[i, 2] - b[j, 2]) ** 2)
        length += 1
        if i == 0 and j == 0:
            break
        step = move[i, j]
        if step == 0:
            i, j = i - 1, j - 1
        elif step == 1:
            i -= 1
        else:
            j -= 1
    return rows_out[:length][::-1], cols_out[:length][::-1], distances[:length][::-1]


def warping_path(generated: np.ndarray, test: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The optimal alignment of two trajectories' positions.

    Parameters
    ----------
    generated, test : array_like, shape (N, >=3) and (M, >=3)
        Trajectories whose first three columns are positions (m).

    Returns
    -------
    rows, cols : numpy.ndarray of int, shape (P,)
        Aligned sample indices of ``generated`` and ``test``, from (0, 0) to (N-1, M-1).
    distances : numpy.ndarray, shape (P,)
        Euclidean distance of each aligned pair (m).
    """
    arrays = []
    for name, value in (("generated", generated), ("test", test)):
        array = np.asarray(value, dtype=np.float64)
        if array.ndim != 2 or array.shape[1] < 3 or len(array) == 0:
            raise ValueError(f"trajectory {name} must have shape (N, >=3); got {array.shape}")
        if not np.isfinite(array[:, :3]).all():
            raise ValueError(f"trajectory {name} has a non-finite position")
        arrays.append(np.ascontiguousarray(array[:, :3]))
    return _aligned(arrays[0], arrays[1])


def dtw_readings(generated: np.ndarray, test: np.ndarray) -> DtwReadings:
    """The three readings (module docstring) of the alignment of ``generated`` to ``test``."""
    _, cols, distances = warping_path(generated, test)
    squares = np.bincount(cols, distances**2, minlength=len(test))
    counts = np.bincount(cols, minlength=len(test))
    return DtwReadings(float(distances.mean()), float(np.sqrt(np.mean(distances**2))),
                       float(np.sqrt(np.mean(squares / counts))))
