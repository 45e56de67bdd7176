"""The error against a human trajectory of Tables 4.4 and 4.7: DTW on positions."""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True)
def _distance(a: np.ndarray, b: np.ndarray, i: int, j: int) -> float:
    return np.sqrt((a[i, 0] - b[j, 0]) ** 2 + (a[i, 1] - b[j, 1]) ** 2 + (a[i, 2] - b[j, 2]) ** 2)


@njit(cache=True)
def _alignment(a: np.ndarray, b: np.ndarray
               ) -> tuple[float, np.ndarray, np.ndarray, np.ndarray]:
    """The accumulated cost of the optimal path and the path: rows, cols, distances."""
    rows, cols = a.shape[0], b.shape[0]
    cost = np.empty((rows, cols))
    move = np.zeros((rows, cols), np.int8)  # 0 diagonal, 1 from above (i-1), 2 from the left
    for i in range(rows):
        for j in range(cols):
            local = _distance(a, b, i, j)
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
    path_rows = np.empty(rows + cols, np.int64)
    path_cols = np.empty(rows + cols, np.int64)
    distances = np.empty(rows + cols)
    while True:
        path_rows[length], path_cols[length] = i, j
        distances[length] = _distance(a, b, i, j)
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
    return (cost[rows - 1, cols - 1], path_rows[:length][::-1], path_cols[:length][::-1],
            distances[:length][::-1])


def _positions(name: str, value: np.ndarray) -> np.ndarray:
    """The (N, 3) positions of trajectory ``name``; ValueError naming it and the sample."""
    array = np.asarray(value, dtype=np.float64)
    if array.ndim != 2 or array.shape[1] < 3 or len(array) == 0:
        raise ValueError(f"trajectory {name} must have shape (N, >=3); got {array.shape}")
    if not np.isfinite(array[:, :3]).all():
        bad = int(np.flatnonzero(~np.isfinite(array[:, :3]).all(axis=1))[0])
        raise ValueError(f"trajectory {name} has a non-finite position at sample {bad}")
    return np.ascontiguousarray(array[:, :3])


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
    total, rows, _, _ = _alignment(_positions("a", a), _positions("b", b))
    return float(total / len(rows))


def warping_path(a: np.ndarray, b: np.ndarray, names: tuple[str, str] = ("a", "b")
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The optimal alignment of :func:`dtw_position_error` (the same path).

    Parameters
    ----------
    a, b : array_like, shape (N, >=3) and (M, >=3)
        Trajectories whose first three columns are positions (m).
    names : (str, str)
        What the error messages call them.

    Returns
    -------
    rows, cols : numpy.ndarray of int, shape (P,)
        Aligned sample indices of ``a`` and ``b``, from (0, 0) to (N-1, M-1).
    distances : numpy.ndarray, shape (P,)
        Euclidean distance of each aligned pair (m).
    """
    _, rows, cols, distances = _alignment(_positions(names[0], a), _positions(names[1], b))
    return rows, cols, distances
