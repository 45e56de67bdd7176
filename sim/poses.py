"""Poses as 7-vectors and as homogeneous transforms, and the grasp offset of a held tool.

Poses are 7-vectors ``x, y, z, qw, qx, qy, qz`` (metres, unit quaternion scalar first) in the
world frame, whose origin is the robot base on the table; transforms are ``(4, 4)`` homogeneous
matrices. :func:`tool_to_flange` turns poses of a held tool's frame into flange transforms
through the tool's grasp offset (``sim.tools.HeldTool.tool_in_flange``).
"""

from __future__ import annotations

import numpy as np


def _quaternions_to_matrices(quaternions: np.ndarray) -> np.ndarray:
    w, x, y, z = (quaternions[:, i] for i in range(4))
    return np.stack(
        [
            np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
            np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
            np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
        ],
        axis=-2,
    )


def _matrix_to_quaternion(rotation: np.ndarray) -> np.ndarray:
    """Unit quaternion (w, x, y, z) with w >= 0 of a rotation matrix (Shepperd's method)."""
    r = rotation
    trace = r[0, 0] + r[1, 1] + r[2, 2]
    if trace > 0.0:
        s = 2.0 * np.sqrt(trace + 1.0)
        q = [0.25 * s, (r[2, 1] - r[1, 2]) / s, (r[0, 2] - r[2, 0]) / s, (r[1, 0] - r[0, 1]) / s]
    else:
        i = int(np.argmax(np.diag(r)))
        j, k = (i + 1) % 3, (i + 2) % 3
        s = 2.0 * np.sqrt(1.0 + r[i, i] - r[j, j] - r[k, k])
        q = [0.0, 0.0, 0.0, 0.0]
        q[0] = (r[k, j] - r[j, k]) / s
        q[1 + i] = 0.25 * s
        q[1 + j] = (r[j, i] + r[i, j]) / s
        q[1 + k] = (r[k, i] + r[i, k]) / s
    quaternion = np.asarray(q)
    return quaternion * (1.0 if quaternion[0] >= 0.0 else -1.0) / np.linalg.norm(quaternion)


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
    matrices[:, :3, :3] = _quaternions_to_matrices(poses[:, 3:])
    matrices[:, :3, 3] = poses[:, :3]
    matrices[:, 3, 3] = 1.0
    return matrices


def matrix_to_pose(matrix: np.ndarray) -> np.ndarray:
    """Pose ``(7,)`` x, y, z, qw, qx, qy, qz (qw >= 0) of a homogeneous transform ``(4, 4)``."""
    return np.concatenate([matrix[:3, 3], _matrix_to_quaternion(matrix[:3, :3])])


def tool_to_flange(tool_poses: np.ndarray, tool_in_flange: object) -> np.ndarray:
    """Flange poses holding the tool at ``tool_poses``: ``flange = tool * inverse(tool_in_flange)``.

    Parameters
    ----------
    tool_poses : array_like, shape (L, 7)
        Tool frame poses in the world frame (metres, w-first unit quaternions).
    tool_in_flange : array_like, shape (7,), or an object with ``as_array()``
        Pose of the tool frame in the flange frame (``sim.tools.HeldTool.tool_in_flange``).

    Returns
    -------
    ndarray, shape (L, 4, 4)
        Homogeneous flange transforms in the world frame.
    """
    offset = tool_in_flange.as_array() if hasattr(tool_in_flange, "as_array") else tool_in_flange
    grasp = poses_to_matrices(as_poses(offset, "tool_in_flange").reshape(1, 7))[0]
    return poses_to_matrices(as_poses(tool_poses, "tool poses")) @ np.linalg.inv(grasp)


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
