"""The error against a human trajectory of Tables 4.4 and 4.7: DTW on positions."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _dtw_kernel(a: np.ndarray, b: np.ndarray) -> tuple[float, int]:
    rows, cols = a.shape[0], b.shape[0]
    cost = np.empty((rows, cols))
    steps = np.empty((rows, cols), np.int64)
    for i in range(rows):
        for j in range(cols):
            local = np.sqrt(
                (a[i, 0] - b[j, 0]) ** 2 + (a[i, 1] - b[j, 1]) ** 2 + (a[i, 2] - b[j, 2]) ** 2
            )
            if i == 0 and j == 0:
                cost[i, j], steps[i, j] = local, 1
                continue
            best, count = np.inf, 0
            if i > 0 and j > 0:
                best, count = cost[i - 1, j - 1], steps[i - 1, j - 1]
            if i > 0 and cost[i - 1, j] < best:
                best, count = cost[i - 1, j], steps[i - 1, j]
            if j > 0 and cost[i, j - 1] < best:
                best, count = cost[i, j - 1], steps[i, j - 1]
            cost[i, j], steps[i, j] = local + best, count + 1
    return cost[rows - 1, cols - 1], steps[rows - 1, cols - 1]


def dtw_position_error(a: np.ndarray, b: np.ndarray) -> float:
    """Mean Euclidean distance along the DTW alignment of two trajectories' positions.

    Classic DTW (steps (1,0), (0,1), (1,1), no window, local cost the Euclidean distance of the
    3-D positions), the accumulated cost of the optimal path divided by the number of its steps
    (aligned pairs); the diagonal is preferred on ties.

    Parameters
    ----------
    a, b : array_like, shape (N, >=3) and (M, >=3)
        Trajectories whose first three columns are positions in metres.

    Returns
    -------
    float
        Metres.
    """
    arrays = []
    for name, value in (("a", a), ("b", b)):
        array = np.asarray(value, dtype=np.float64)
        if array.ndim != 2 or array.shape[1] < 3 or len(array) == 0:
            raise ValueError(f"trajectory {name} must have shape (N, >=3); got {array.shape}")
        if not np.isfinite(array[:, :3]).all():
            bad = int(np.flatnonzero(~np.isfinite(array[:, :3]).all(axis=1))[0])
            raise ValueError(f"trajectory {name} has a non-finite position at sample {bad}")
        arrays.append(np.ascontiguousarray(array[:, :3]))
    total, steps = _dtw_kernel(arrays[0], arrays[1])
    return float(total / steps)
