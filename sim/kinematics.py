"""Forward and inverse kinematics of the Mitsubishi RV-2A from its Denavit-Hartenberg table.

The table (dissertation Table 4.3, lengths as confirmed in shared/DESIGN.md) in the classic
convention ``A_i = Rz(theta_i) Tz(d_i) Tx(a_i) Rx(alpha_i)`` with ``theta_i = q_i + offset_i``:

====  =======  =======  ========  ==========
link  d (m)    a (m)    alpha     offset
====  =======  =======  ========  ==========
1     0.35     0.10     -pi/2     0
2     0        0.25     0         -pi/2
3     0        0.13     -pi/2     -pi/2
4     0.25     0        +pi/2     0
5     0        0        -pi/2     0
6     0.07     0        0         0
====  =======  =======  ========  ==========

Frame 6 is the ``flange`` site of ``assets/rv2a/rv2a.xml``. The wrist is spherical (axes 4, 5
and 6 meet at the wrist centre), so the inverse kinematics is closed form: the wrist centre
fixes joints 1 to 3, the orientation left over fixes joints 4 to 6. Poses are 7-vectors
``x, y, z, qw, qx, qy, qz`` (metres, unit quaternion scalar first) in the world frame, whose
origin is the robot base on the table.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


D1 = 0.35  # m, base to shoulder height, Table 4.3 (DESIGN.md)
A1 = 0.10  # m, shoulder offset, Table 4.3
A2 = 0.25  # m, upper arm, Table 4.3
A3 = 0.13  # m, elbow offset, Table 4.3
D4 = 0.25  # m, forearm, Table 4.3 as confirmed in DESIGN.md (the text reads 0.254)
D6 = 0.07  # m, wrist centre to flange face: an assumption, the table's 0.24 includes a tool

DH_D = np.array([D1, 0.0, 0.0, D4, 0.0, D6])  # m
DH_A = np.array([A1, A2, A3, 0.0, 0.0, 0.0])  # m
DH_ALPHA = np.array([-np.pi / 2, 0.0, -np.pi / 2, np.pi / 2, -np.pi / 2, 0.0])  # rad
DH_OFFSET = np.array([0.0, -np.pi / 2, -np.pi / 2, 0.0, 0.0, 0.0])  # rad

JOINT_LOWER = np.deg2rad([-160.0, -45.0, 50.0, -160.0, -120.0, -200.0])  # rad, Table 4.2
JOINT_UPPER = np.deg2rad([160.0, 135.0, 170.0, 160.0, 120.0, 200.0])  # rad, Table 4.2
MAX_JOINT_SPEED = np.deg2rad([150.0, 150.0, 180.0, 240.0, 180.0, 330.0])  # rad/s, Table 4.2
HOME = np.deg2rad([0.0, 0.0, 90.0, 0.0, 90.0, 0.0])  # rad, the `home` keyframe

_FOREARM = float(np.hypot(A3, D4))  # m, elbow axis to wrist centre
_FOREARM_ANGLE = float(np.arctan2(A3, D4))  # rad, forearm line against the d4 direction
_LIMIT_SLACK = 1e-9  # rad, rounding allowed at a joint limit
_SINGULAR = 1e-9  # sin(q5) or wrist radius below which the branch angle is taken from the seed

OUT_OF_REACH = "out of reach"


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
        raise ValueError(f"{what} must have shape (L, 7) or (7,) x,y,z,qw,qx,qy,qz; got {np.shape(poses)}")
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


def dh_transforms(q: np.ndarray) -> np.ndarray:
    """Frames 1 to 6 of the DH chain in the world frame.

    Parameters
    ----------
    q : ndarray, shape (6,)
        Joint angles J1..J6, radians.

    Returns
    -------
    ndarray, shape (6, 4, 4)
        Homogeneous transform of DH frame i (i = 1..6) in the base frame; index 5 is the flange.
    """
    q = np.asarray(q, dtype=np.float64)
    frames = np.empty((6, 4, 4))
    current = np.eye(4)
    for i in range(6):
        theta = q[i] + DH_OFFSET[i]
        ct, st = np.cos(theta), np.sin(theta)
        ca, sa = np.cos(DH_ALPHA[i]), np.sin(DH_ALPHA[i])
        link = np.array(
            [
                [ct, -st * ca, st * sa, DH_A[i] * ct],
                [st, ct * ca, -ct * sa, DH_A[i] * st],
                [0.0, sa, ca, DH_D[i]],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )
        current = current @ link
        frames[i] = current
    return frames


def forward_kinematics(q: np.ndarray) -> np.ndarray:
    """Flange pose for joint angles ``q``.

    Parameters
    ----------
    q : array_like, shape (6,)
        Joint angles J1..J6, radians.

    Returns
    -------
    ndarray, shape (4, 4)
        Homogeneous transform of the flange frame (metres) in the world frame.
    """
    q = np.asarray(q, dtype=np.float64)
    if q.shape != (6,):
        raise ValueError(f"joint vector must have shape (6,); got {q.shape}")
    return dh_transforms(q)[5]


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


def _arm_candidates(wrist: np.ndarray, seed_q1: float) -> list[tuple[float, float, float] | None]:
    """Joints 1-3 placing the wrist centre at ``wrist``: the forward and the overhead branch."""
    radius = float(np.hypot(wrist[0], wrist[1]))
    heading = float(np.arctan2(wrist[1], wrist[0])) if radius > _SINGULAR else seed_q1
    branches: list[tuple[float, float, float] | None] = []
    for q1, signed_radius in ((heading, radius), (float(_wrap(heading + np.pi)), -radius)):
        across = signed_radius - A1  # m, wrist from the shoulder axis, in the arm plane
        up = wrist[2] - D1
        cos_bend = (across**2 + up**2 - A2**2 - _FOREARM**2) / (2.0 * A2 * _FOREARM)
        if abs(cos_bend) > 1.0:
            branches.append(None)
            continue
        bend = float(np.arccos(cos_bend))  # only the bend > 0 branch keeps J3 in 50..170 deg
        q3 = bend + _FOREARM_ANGLE
        q2 = float(
            _wrap(
                np.arctan2(across, up)
                - np.arctan2(_FOREARM * np.sin(bend), A2 + _FOREARM * np.cos(bend))
            )
        )
        branches.append((q1, q2, q3))
    return branches


def _wrist_candidates(wrist_rotation: np.ndarray, seed_q4: float) -> list[tuple[float, float, float]]:
    """Joints 4-6 with ``Rz(q4) Ry(-q5) Rz(q6) = wrist_rotation`` (both wrist flips)."""
    r = wrist_rotation
    sin5 = float(np.hypot(r[0, 2], r[1, 2]))
    q5 = float(np.arctan2(sin5, r[2, 2]))
    if sin5 < _SINGULAR:
        q4 = seed_q4
        q6 = float(_wrap(np.arctan2(r[1, 0], r[0, 0]) - q4))
        return [(q4, q5, q6)]
    q4 = float(np.arctan2(-r[1, 2], -r[0, 2]))
    q6 = float(np.arctan2(-r[2, 1], r[2, 0]))
    return [(q4, q5, q6), (float(_wrap(q4 + np.pi)), -q5, float(_wrap(q6 + np.pi)))]


def _violated_joint(q: np.ndarray) -> int | None:
    """1-based index of the joint farthest outside its limits, or None when all are inside."""
    excess = np.maximum(JOINT_LOWER - q, q - JOINT_UPPER)
    worst = int(np.argmax(excess))
    return worst + 1 if excess[worst] > _LIMIT_SLACK else None


def ik_candidates(flange: np.ndarray, seed: np.ndarray) -> tuple[list[np.ndarray], str]:
    """Every joint solution of a flange pose within the joint limits.

    Parameters
    ----------
    flange : ndarray, shape (4, 4)
        Homogeneous flange transform in the world frame (metres).
    seed : ndarray, shape (6,)
        Configuration used to fix free angles at singularities (radians).

    Returns
    -------
    solutions : list of ndarray, shape (6,)
        Solutions inside the Table 4.2 limits (J6 in both of its turns where both fit).
    reason : str
        Empty when there are solutions, otherwise why not: ``"out of reach"`` or
        ``"joint limit J<k>"`` (the joint limit that excluded the nearest candidate).
    """
    wrist = flange[:3, 3] - D6 * flange[:3, 2]
    solutions: list[np.ndarray] = []
    nearest_violation: tuple[float, int] | None = None
    for arm in _arm_candidates(wrist, float(seed[0])):
        if arm is None:
            continue
        base_to_3 = dh_transforms(np.array([*arm, 0.0, 0.0, 0.0]))[2]
        wrist_rotation = base_to_3[:3, :3].T @ flange[:3, :3]
        for q4, q5, q6 in _wrist_candidates(wrist_rotation, float(seed[3])):
            for turn in (0.0, -2.0 * np.pi * np.sign(q6)):
                q = np.array([*arm, q4, q5, q6 + turn])
                joint = _violated_joint(q)
                if joint is None:
                    solutions.append(np.clip(q, JOINT_LOWER, JOINT_UPPER))
                elif turn == 0.0:
                    excess = float(np.max(np.maximum(JOINT_LOWER - q, q - JOINT_UPPER)))
                    if nearest_violation is None or excess < nearest_violation[0]:
                        nearest_violation = (excess, joint)
    if solutions:
        return solutions, ""
    if nearest_violation is None:
        return [], OUT_OF_REACH
    return [], f"joint limit J{nearest_violation[1]}"


class UnreachableError(ValueError):
    """A flange pose (or a sample of a trajectory) that the RV-2A cannot take."""


def inverse_kinematics(flange_pose: np.ndarray, seed: np.ndarray = HOME) -> np.ndarray:
    """Joint angles placing the flange at ``flange_pose``, nearest ``seed``.

    Parameters
    ----------
    flange_pose : array_like, shape (7,) or (4, 4)
        Flange pose ``x, y, z, qw, qx, qy, qz`` (metres, unit quaternion) or a homogeneous
        transform, in the world frame.
    seed : array_like, shape (6,)
        Configuration (radians) the solution should be nearest, in the Euclidean norm.

    Returns
    -------
    ndarray, shape (6,)
        Joint angles J1..J6 in radians, inside the Table 4.2 limits.

    Raises
    ------
    UnreachableError
        When no solution exists; the message says why (out of reach, or which joint limit).
    """
    matrix = _as_matrix(flange_pose)
    seed = np.asarray(seed, dtype=np.float64)
    if seed.shape != (6,):
        raise ValueError(f"seed must have shape (6,); got {seed.shape}")
    solutions, reason = ik_candidates(matrix, seed)
    if not solutions:
        raise UnreachableError(f"flange pose {np.round(matrix[:3, 3], 4).tolist()}: {reason}")
    distances = [float(np.linalg.norm(s - seed)) for s in solutions]
    return solutions[int(np.argmin(distances))]


def _as_matrix(pose: np.ndarray) -> np.ndarray:
    pose = np.asarray(pose, dtype=np.float64)
    if pose.shape == (4, 4):
        return pose
    return poses_to_matrices(as_poses(pose, "flange pose").reshape(1, 7))[0]


@dataclass(frozen=True)
class ReachReport:
    """Which samples of a trajectory the RV-2A can reach, and why the others fail.

    Attributes
    ----------
    reachable : ndarray of bool, shape (L,)
        True where the flange pose has an IK solution inside the joint limits.
    reasons : tuple of str, length L
        ``""`` for reachable samples, else ``"out of reach"`` or ``"joint limit J<k>"``.
    """

    reachable: np.ndarray
    reasons: tuple[str, ...]

    @property
    def all_reachable(self) -> bool:
        """True when every sample is reachable."""
        return bool(self.reachable.all())

    @property
    def failing_samples(self) -> np.ndarray:
        """Indices of the unreachable samples, shape (F,)."""
        return np.flatnonzero(~self.reachable)

    def summary(self) -> str:
        """One line naming the first failing sample and the count of failures per reason."""
        failing = self.failing_samples
        if failing.size == 0:
            return f"all {self.reachable.size} samples reachable"
        counts: dict[str, int] = {}
        for index in failing:
            counts[self.reasons[index]] = counts.get(self.reasons[index], 0) + 1
        detail = ", ".join(f"{reason}: {count}" for reason, count in sorted(counts.items()))
        return (
            f"{failing.size} of {self.reachable.size} samples unreachable, first sample "
            f"{failing[0]} ({self.reasons[failing[0]]}); {detail}"
        )


def reachable(tool_poses: np.ndarray, tool_in_flange: object) -> ReachReport:
    """Check whether every pose of a tool trajectory can be taken by the RV-2A.

    Parameters
    ----------
    tool_poses : array_like, shape (L, 7)
        Tool poses ``x, y, z, qw, qx, qy, qz`` (metres, unit quaternion) in the world frame.
    tool_in_flange : array_like, shape (7,), or an object with ``as_array()``
        Pose of the tool frame in the flange frame (the grasp offset of ``sim/tools.py``).

    Returns
    -------
    ReachReport
        Per sample: reachable or not, and the reason. Collisions are not checked.
    """
    flanges = tool_to_flange(tool_poses, tool_in_flange)
    ok = np.zeros(len(flanges), dtype=bool)
    reasons: list[str] = []
    for index, flange in enumerate(flanges):
        solutions, reason = ik_candidates(flange, HOME)
        ok[index] = bool(solutions)
        reasons.append(reason)
    ok.flags.writeable = False
    return ReachReport(reachable=ok, reasons=tuple(reasons))
