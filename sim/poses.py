"""Pose and rotation algebra of the whole of ``sim``: one home for "how do I rotate a pose".

Conventions
-----------
Quaternions are ``(w, x, y, z)``, scalar first, as MuJoCo writes them. Poses are 7-vectors
``x, y, z, qw, qx, qy, qz`` (metres, unit quaternion) in the world frame, whose origin is the
robot base on the table (+z up); transforms are ``(4, 4)`` homogeneous matrices. Every function
takes stacks ``(..., 4)``, ``(..., 3)`` or ``(..., 7)`` and broadcasts their leading axes.

The arithmetic is :class:`scipy.spatial.transform.Rotation` (composition, application,
rotation vectors, matrices, spherical interpolation). Written here are only what no library
offers: :func:`conjugate` (the sign flip that keeps a quaternion's sign convention),
:func:`continuous` (a sign walk along a sequence), :func:`yaw_angle` (a swing-twist split)
and the input checks of :func:`as_poses`. Quaternion signs are kept as the products give them
(``canonical=False``): ``q`` and ``-q`` are one orientation, but the demonstrations' sign
continuity matters to component-wise interpolation (the Hermite moves of
``deduction.generate``, which keeps its own small numba kernels and imports no ``sim``).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

_CONJUGATE = np.array([1.0, -1.0, -1.0, -1.0])


@dataclass(frozen=True)
class Pose:
    """A rigid transform: position (m) and unit quaternion ``(w, x, y, z)``."""

    position: tuple[float, float, float]
    quaternion: tuple[float, float, float, float]

    def as_array(self) -> np.ndarray:
        """The pose as a 7-vector ``x, y, z, qw, qx, qy, qz``, shape (7,)."""
        return np.array(self.position + self.quaternion, dtype=np.float64)


def _rotations(quaternions: np.ndarray) -> Rotation:
    """A flat stack of scipy rotations of ``(N, 4)`` w-first quaternions."""
    return Rotation.from_quat(np.array(quaternions, dtype=np.float64).reshape(-1, 4),
                              scalar_first=True)


def _broadcast(a: object, b: object, size_a: int, size_b: int
               ) -> tuple[np.ndarray, np.ndarray, tuple[int, ...]]:
    """Broadcast the leading axes of ``a (..., size_a)`` and ``b (..., size_b)``."""
    a = np.asarray(a, dtype=np.float64)
    b = np.asarray(b, dtype=np.float64)
    shape = np.broadcast_shapes(a.shape[:-1], b.shape[:-1])
    return (np.array(np.broadcast_to(a, shape + (size_a,))).reshape(-1, size_a),
            np.array(np.broadcast_to(b, shape + (size_b,))).reshape(-1, size_b), shape)


def quaternion_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Hamilton product ``a ⊗ b`` of unit quaternions, shapes (..., 4) -> (..., 4)."""
    a, b, shape = _broadcast(a, b, 4, 4)
    product = (_rotations(a) * _rotations(b)).as_quat(scalar_first=True)
    return product.reshape(shape + (4,))


def conjugate(q: np.ndarray) -> np.ndarray:
    """Inverse of unit quaternions, shape (..., 4) -> (..., 4)."""
    return np.asarray(q, dtype=np.float64) * _CONJUGATE


def rotate(quaternion: np.ndarray, vector: np.ndarray) -> np.ndarray:
    """Rotate ``vector`` (..., 3) by unit ``quaternion`` (..., 4); returns (..., 3)."""
    q, v, shape = _broadcast(quaternion, vector, 4, 3)
    return _rotations(q).apply(v).reshape(shape + (3,))


def compose(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Pose product ``a * b`` of 7-vector poses, shapes (..., 7) -> (..., 7)."""
    a, b, shape = _broadcast(a, b, 7, 7)
    rotation_a = _rotations(a[:, 3:])
    position = a[:, :3] + rotation_a.apply(b[:, :3])
    quaternion = (rotation_a * _rotations(b[:, 3:])).as_quat(scalar_first=True)
    return np.concatenate([position, quaternion], axis=-1).reshape(shape + (7,))


def invert(pose: np.ndarray) -> np.ndarray:
    """Inverse of 7-vector poses, shape (..., 7) -> (..., 7)."""
    pose = np.asarray(pose, dtype=np.float64)
    inverse = conjugate(pose[..., 3:])
    return np.concatenate([-rotate(inverse, pose[..., :3]), inverse], axis=-1)


def axis_angle(axis: tuple[float, float, float], angle: float) -> np.ndarray:
    """Unit quaternion of a rotation by ``angle`` (rad) about ``axis``, shape (4,)."""
    direction = np.asarray(axis, dtype=np.float64)
    return exp_map(angle * direction / np.linalg.norm(direction))


def yaw_quaternion(yaw: float) -> np.ndarray:
    """``qz(yaw)``: the turn about world +z of an object pose ``(x, y, z, yaw)``, shape (4,)."""
    return axis_angle((0.0, 0.0, 1.0), yaw)


def yaw_angle(q: np.ndarray) -> np.ndarray:
    """Twist about world +z of orientations, rad in [-pi, pi): ``2 atan2(qz, qw)``, wrapped.

    The twist of the swing-twist decomposition (no library offers it): ``yaw`` for
    :func:`yaw_quaternion`, and a tipped object keeps the heading of its turn about +z.
    Shape (..., 4) -> (...).
    """
    q = np.asarray(q, dtype=np.float64)
    return (2.0 * np.arctan2(q[..., 3], q[..., 0]) + np.pi) % (2.0 * np.pi) - np.pi


def exp_map(rotation_vectors: np.ndarray) -> np.ndarray:
    """Unit quaternions of rotation vectors (axis times angle, rad), (..., 3) -> (..., 4).

    ``w = cos(angle / 2)``, so angles beyond pi give ``w < 0`` (no sign is canonicalised).
    """
    r = np.asarray(rotation_vectors, dtype=np.float64)
    quaternions = Rotation.from_rotvec(r.reshape(-1, 3)).as_quat(scalar_first=True)
    return quaternions.reshape(r.shape[:-1] + (4,))


def log_map(q: np.ndarray) -> np.ndarray:
    """Rotation vectors (rad) of unit quaternions, the shorter way round, (..., 4) -> (..., 3)."""
    q = np.asarray(q, dtype=np.float64)
    return _rotations(q).as_rotvec().reshape(q.shape[:-1] + (3,))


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


def tool_pose(position: np.ndarray, yaw: float, pitch: float = 0.0,
              roll: float = 0.0) -> np.ndarray:
    """7-vector pose from a position (m) and :func:`tool_quaternion` angles (rad), shape (7,)."""
    return np.concatenate([np.asarray(position, dtype=np.float64),
                           tool_quaternion(yaw, pitch, roll)])


def tool_axis(q: np.ndarray, axis: int) -> np.ndarray:
    """World direction of the tool's x (0), y (1) or z (2) axis, shape (..., 4) -> (..., 3)."""
    unit = np.zeros(3)
    unit[axis] = 1.0
    return rotate(q, unit)


def tilt_angle(q: np.ndarray) -> np.ndarray:
    """Angle between the tool's +z axis and world +z, rad, shape (..., 4) -> (...).

    For vessel A this is how far it is tipped from upright (Fig. 4.6's tilt angle).
    """
    return np.arccos(np.clip(tool_axis(q, 2)[..., 2], -1.0, 1.0))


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


def same_hemisphere(pose: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """``pose`` with its quaternion negated where that brings it nearer ``reference``'s.

    ``q`` and ``-q`` are the same orientation, but component-wise interpolation between
    quaternions of opposite signs (the Hermite moves of ``deduction.generate``) passes near
    ``q = 0`` and through arbitrary orientations. A start or end pose observed from the
    simulation (MuJoCo reports ``w >= 0``) is therefore put on the side of the demonstration
    it joins.

    Parameters
    ----------
    pose, reference : array_like, shape (7,)
        Poses ``x, y, z, qw, qx, qy, qz``.

    Returns
    -------
    ndarray, shape (7,)
        The same pose; its quaternion has a non-negative dot product with ``reference``'s.
    """
    pose = np.array(pose, dtype=np.float64)
    if float(np.dot(pose[3:], np.asarray(reference, dtype=np.float64)[3:])) < 0.0:
        pose[3:] = -pose[3:]
    return pose


def slerp(start: np.ndarray, end: np.ndarray, fraction: np.ndarray) -> np.ndarray:
    """Spherical linear interpolation of unit quaternions, along the shorter arc.

    Parameters
    ----------
    start, end : ndarray, shape (N, 4)
        Unit quaternions (w, x, y, z).
    fraction : ndarray, shape (N,)
        Interpolation parameter, 0 gives ``start`` and 1 gives ``end``.

    Returns
    -------
    ndarray, shape (N, 4)
        Unit quaternions, in the hemisphere of ``start``.
    """
    first = _rotations(np.asarray(start, dtype=np.float64))
    step = (first.inv() * _rotations(np.asarray(end, dtype=np.float64))).as_rotvec()
    partial = Rotation.from_rotvec(np.asarray(fraction, dtype=np.float64)[:, None] * step)
    return (first * partial).as_quat(scalar_first=True)


def as_poses(poses: object, what: str = "poses") -> np.ndarray:
    """Validate poses ``(L, 7)`` (or one pose ``(7,)``) and renormalise their quaternions.

    Raises ``ValueError`` naming ``what`` and the sample for a wrong shape, non-finite values
    or a quaternion of (nearly) zero norm.
    """
    array = np.array(poses, dtype=np.float64)
    single = array.ndim == 1
    array = np.atleast_2d(array)
    if array.ndim != 2 or array.shape[1] != 7:
        raise ValueError(
            f"{what} must have shape (L, 7) or (7,) x,y,z,qw,qx,qy,qz; got {np.shape(poses)}"
        )
    bad = np.flatnonzero(~np.isfinite(array).all(axis=1))
    if bad.size:
        raise ValueError(f"{what}: sample {bad[0]} is not finite: {array[bad[0]].tolist()}")
    norms = np.linalg.norm(array[:, 3:], axis=1)
    bad = np.flatnonzero(norms < 0.5)
    if bad.size:
        raise ValueError(f"{what}: sample {bad[0]} has a quaternion of norm {norms[bad[0]]:.3g}")
    array[:, 3:] /= norms[:, None]
    return array[0] if single else array


def poses_to_matrices(poses: np.ndarray) -> np.ndarray:
    """Homogeneous transforms ``(L, 4, 4)`` of poses ``(L, 7)`` (metres, w-first quaternions)."""
    poses = as_poses(poses).reshape(-1, 7)
    matrices = np.zeros((len(poses), 4, 4))
    matrices[:, :3, :3] = _rotations(poses[:, 3:]).as_matrix()
    matrices[:, :3, 3] = poses[:, :3]
    matrices[:, 3, 3] = 1.0
    return matrices


def matrix_to_pose(matrix: np.ndarray) -> np.ndarray:
    """Pose ``(7,)`` x, y, z, qw, qx, qy, qz (qw >= 0) of a homogeneous transform ``(4, 4)``."""
    quaternion = Rotation.from_matrix(matrix[:3, :3]).as_quat(canonical=True, scalar_first=True)
    return np.concatenate([matrix[:3, 3], quaternion])
