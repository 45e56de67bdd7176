"""Moving a trajectory rigidly with an object from one environment into another (docs/method.md).

``p' = Rz(Δ)(p - o_T) + o_V`` and ``q' = qz(Δ) ⊗ q`` with ``Δ = yaw_V - yaw_T`` and
``qz(Δ) = (cos Δ/2, 0, 0, sin Δ/2)``; quaternions scalar first.

The deduction keeps this small rotation arithmetic (a yaw turn) in numpy here and in its numba
kernels rather than in ``sim.poses``: it imports neither ``sim`` nor MuJoCo, and the kernels
take plain arrays.
"""

from __future__ import annotations

import numpy as np


def transform_by_object(
    poses: np.ndarray, object_from: np.ndarray, object_to: np.ndarray
) -> np.ndarray:
    """Move ``poses`` with an object from pose ``object_from`` to pose ``object_to``.

    Parameters
    ----------
    poses : ndarray, shape (L, 7)
        Positions (any consistent unit) then quaternions ``qw, qx, qy, qz``.
    object_from, object_to : ndarray, shape (4,)
        The object's ``x, y, z, yaw`` in the source and the target environment.

    Returns
    -------
    ndarray, shape (L, 7)
        The moved poses.
    """
    delta = float(object_to[3] - object_from[3])
    c, s = np.cos(delta), np.sin(delta)
    relative = poses[:, :3] - object_from[:3]
    result = np.empty_like(poses, dtype=np.float64)
    result[:, 0] = c * relative[:, 0] - s * relative[:, 1] + object_to[0]
    result[:, 1] = s * relative[:, 0] + c * relative[:, 1] + object_to[1]
    result[:, 2] = relative[:, 2] + object_to[2]
    half_c, half_s = np.cos(delta / 2.0), np.sin(delta / 2.0)
    w, x, y, z = poses[:, 3], poses[:, 4], poses[:, 5], poses[:, 6]
    result[:, 3] = half_c * w - half_s * z
    result[:, 4] = half_c * x - half_s * y
    result[:, 5] = half_c * y + half_s * x
    result[:, 6] = half_c * z + half_s * w
    return result


def resample_half_steps(poses: np.ndarray) -> np.ndarray:
    """``P[2k] = T[k]``, ``P[2k+1] = (T[k] + T[k+1]) / 2``: shape (2L - 1, 7) from (L, 7)."""
    result = np.empty((2 * len(poses) - 1, poses.shape[1]))
    result[0::2] = poses
    result[1::2] = 0.5 * (poses[:-1] + poses[1:])
    return result


def training_in_environment(
    training: np.ndarray, object_from: np.ndarray, object_to: np.ndarray, validating_q0: np.ndarray
) -> np.ndarray:
    """The resampled training trajectory ``P`` of the similar function, shape (2L_T - 1, 7).

    Moved by the object into the validating environment, flipped as a whole when its first
    quaternion points away from the validating trajectory's first quaternion, then resampled.
    """
    moved = transform_by_object(training, object_from, object_to)
    if float(moved[0, 3:] @ validating_q0) < 0.0:
        moved[:, 3:] = -moved[:, 3:]
    return resample_half_steps(moved)
