"""Quaternion helpers of the demonstrators: tool orientations from angles, log/exp maps, tilt.

Quaternions are ``(w, x, y, z)`` (scalar first, as MuJoCo) throughout.
"""

from __future__ import annotations

import numpy as np

from sim.tools import quaternion_multiply, rotate

_SMALL_ANGLE = 1e-12  # rad, below it exp/log use their first-order series


def axis_angle(axis: tuple[float, float, float], angle: float) -> np.ndarray:
    """Unit quaternion of a rotation by ``angle`` (rad) about the unit ``axis``, shape (4,)."""
    direction = np.asarray(axis, dtype=np.float64)
    direction = direction / np.linalg.norm(direction)
    return np.concatenate([[np.cos(0.5 * angle)], np.sin(0.5 * angle) * direction])


def tool_quaternion(yaw: float, pitch: float = 0.0, roll: float = 0.0) -> np.ndarray:
    """``qz(yaw) ⊗ qy(pitch) ⊗ qx(roll)``: a tool turned about world +z, then its own y, x.

    Parameters
    ----------
    yaw, pitch, roll : float
        Radians. For vessel A a positive ``pitch`` tilts its opening (+z) towards its lip
        (+x), i.e. pours; for spoon and knife a negative ``pitch`` raises the handle (+x).

    Returns
    -------
    numpy.ndarray, shape (4,)
    """
    q = quaternion_multiply(axis_angle((0, 0, 1), yaw), axis_angle((0, 1, 0), pitch))
    return quaternion_multiply(q, axis_angle((1, 0, 0), roll))


def conjugate(q: np.ndarray) -> np.ndarray:
    """Inverse of unit quaternions, shape (..., 4) -> (..., 4)."""
    return np.asarray(q, dtype=np.float64) * np.array([1.0, -1.0, -1.0, -1.0])


def exp_map(rotation_vectors: np.ndarray) -> np.ndarray:
    """Unit quaternions of rotation vectors (axis times angle, rad), (..., 3) -> (..., 4)."""
    r = np.asarray(rotation_vectors, dtype=np.float64)
    angle = np.linalg.norm(r, axis=-1, keepdims=True)
    half = 0.5 * angle
    scale = np.where(angle > _SMALL_ANGLE, np.sin(half) / np.maximum(angle, _SMALL_ANGLE), 0.5)
    return np.concatenate([np.cos(half), scale * r], axis=-1)


def log_map(q: np.ndarray) -> np.ndarray:
    """Rotation vectors (rad) of unit quaternions, the shorter way round, (..., 4) -> (..., 3)."""
    q = np.asarray(q, dtype=np.float64)
    q = np.where(q[..., :1] < 0.0, -q, q)
    vector_norm = np.linalg.norm(q[..., 1:], axis=-1, keepdims=True)
    angle = 2.0 * np.arctan2(vector_norm, q[..., :1])
    scale = np.where(vector_norm > _SMALL_ANGLE, angle / np.maximum(vector_norm, _SMALL_ANGLE), 2.0)
    return scale * q[..., 1:]


def tilt_angle(q: np.ndarray) -> np.ndarray:
    """Angle between the tool's +z axis and world +z, rad, shape (..., 4) -> (...).

    For vessel A this is how far it is tipped from upright (Fig. 4.6's tilt angle).
    """
    axis = rotate(q, np.broadcast_to([0.0, 0.0, 1.0], np.shape(q)[:-1] + (3,)))
    return np.arccos(np.clip(axis[..., 2], -1.0, 1.0))


def tool_axis(q: np.ndarray, axis: int) -> np.ndarray:
    """World direction of the tool's x (0), y (1) or z (2) axis, shape (..., 4) -> (..., 3)."""
    unit = np.zeros(3)
    unit[axis] = 1.0
    return rotate(q, np.broadcast_to(unit, np.shape(q)[:-1] + (3,)))


def continuous(q: np.ndarray) -> np.ndarray:
    """Flip quaternions of a sequence so consecutive ones have a non-negative dot product.

    Parameters
    ----------
    q : numpy.ndarray, shape (L, 4)

    Returns
    -------
    numpy.ndarray, shape (L, 4)
    """
    q = np.array(q, dtype=np.float64, copy=True)
    for index in range(1, len(q)):
        if np.dot(q[index], q[index - 1]) < 0.0:
            q[index] = -q[index]
    return q


def tool_pose(position: np.ndarray, yaw: float, pitch: float = 0.0,
              roll: float = 0.0) -> np.ndarray:
    """7-vector pose from a position (m) and :func:`tool_quaternion` angles (rad), shape (7,)."""
    return np.concatenate([np.asarray(position, dtype=np.float64),
                           tool_quaternion(yaw, pitch, roll)])
