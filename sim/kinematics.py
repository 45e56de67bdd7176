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

import math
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
BELOW_TABLE = "arm below table"

ARM_POINTS = ("shoulder", "elbow", "forearm", "wrist", "flange")
# m, collision radius about each point (assets/rv2a/rv2a.xml): link2 capsule, link3 capsule,
# forearm capsule, wrist housing (cylinder r 0.034, half-length 0.035: its corner), flange.
ARM_POINT_RADII = np.array([0.05, 0.05, 0.045, 0.049, 0.028])

for _constant in (
    DH_D,
    DH_A,
    DH_ALPHA,
    DH_OFFSET,
    JOINT_LOWER,
    JOINT_UPPER,
    MAX_JOINT_SPEED,
    HOME,
    ARM_POINT_RADII,
):
    _constant.flags.writeable = False  # shared module constants: read-only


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


def dh_chain(q: np.ndarray, links: int = 6) -> np.ndarray:
    """DH frames 1..``links`` in the world frame for a batch of joint vectors.

    Parameters
    ----------
    q : ndarray, shape (N, 6)
        Joint angles J1..J6, radians (only the first ``links`` are used).
    links : int
        How many links of the chain to compose.

    Returns
    -------
    ndarray, shape (N, links, 4, 4)
        Homogeneous transform of DH frame i in the world frame; frame 6 is the flange.
    """
    q = np.asarray(q, dtype=np.float64)
    frames = np.empty((len(q), links, 4, 4))
    current = np.broadcast_to(np.eye(4), (len(q), 4, 4))
    for i in range(links):
        theta = q[:, i] + DH_OFFSET[i]
        ct, st = np.cos(theta), np.sin(theta)
        ca, sa = np.cos(DH_ALPHA[i]), np.sin(DH_ALPHA[i])
        link = np.zeros((len(q), 4, 4))
        link[:, 0] = np.stack([ct, -st * ca, st * sa, DH_A[i] * ct], axis=-1)
        link[:, 1] = np.stack([st, ct * ca, -ct * sa, DH_A[i] * st], axis=-1)
        link[:, 2, 1:] = (sa, ca, DH_D[i])
        link[:, 3, 3] = 1.0
        current = current @ link
        frames[:, i] = current
    return frames


def forward_kinematics(q: np.ndarray) -> np.ndarray:
    """Flange pose for joint angles ``q``.

    Parameters
    ----------
    q : array_like, shape (6,) or (N, 6)
        Joint angles J1..J6, radians.

    Returns
    -------
    ndarray, shape (4, 4) or (N, 4, 4)
        Homogeneous transform of the flange frame (metres) in the world frame.
    """
    q = np.asarray(q, dtype=np.float64)
    if q.ndim not in (1, 2) or q.shape[-1] != 6:
        raise ValueError(f"joint vectors must have shape (6,) or (N, 6); got {q.shape}")
    if q.ndim == 2:
        return dh_chain(q)[:, 5]
    flange = np.eye(4)
    for i in range(6):  # the same product as dh_chain, cheaper for one joint vector
        ct, st = math.cos(q[i] + DH_OFFSET[i]), math.sin(q[i] + DH_OFFSET[i])
        ca, sa = math.cos(DH_ALPHA[i]), math.sin(DH_ALPHA[i])
        flange = flange @ np.array(
            [
                [ct, -st * ca, st * sa, DH_A[i] * ct],
                [st, ct * ca, -ct * sa, DH_A[i] * st],
                [0.0, sa, ca, DH_D[i]],
                [0.0, 0.0, 0.0, 1.0],
            ]
        )
    return flange


def _wrap(angle: np.ndarray) -> np.ndarray:
    return (angle + np.pi) % (2.0 * np.pi) - np.pi


@dataclass(frozen=True, eq=False)
class IkCandidates:
    """All closed-form IK solutions of a batch of flange poses.

    Attributes
    ----------
    q : ndarray, shape (N, 8, 6)
        Candidates per pose: 2 shoulder branches (forward, overhead) x 2 wrist flips x 2 turns
        of J6 (q6 and q6 -/+ 2 pi), radians. Meaningless where ``valid`` is False.
    valid : ndarray of bool, shape (N, 8)
        Candidate solves the pose and lies inside the Table 4.2 limits.
    reasons : tuple of str, length N
        ``""`` where some candidate is valid, else ``"out of reach"`` or ``"joint limit J<k>"``
        (the limit that excluded the candidate nearest to its limits).
    singular : ndarray of bool, shape (N,)
        Wrist (sin q5 ~ 0) or shoulder (wrist centre on the J1 axis) singularity: the free
        angle (q4, resp. q1) was taken from the seed.
    """

    q: np.ndarray
    valid: np.ndarray
    reasons: tuple[str, ...]
    singular: np.ndarray


def _arm_branches(
    wrist: np.ndarray, seed_q1: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Joints 1-3 placing wrist centres ``(N, 3)``: ``(N, 2, 3)`` angles for the forward and the
    overhead branch, their reachability ``(N, 2)`` and the shoulder singularity ``(N,)``."""
    radius = np.hypot(wrist[:, 0], wrist[:, 1])
    on_axis = radius < _SINGULAR
    heading = np.where(on_axis, seed_q1, np.arctan2(wrist[:, 1], wrist[:, 0]))
    q1 = np.stack([heading, _wrap(heading + np.pi)], axis=1)
    across = np.stack([radius, -radius], axis=1) - A1  # m, wrist from the J2 axis, arm plane
    up = (wrist[:, 2] - D1)[:, None]
    cos_bend = (across**2 + up**2 - A2**2 - _FOREARM**2) / (2.0 * A2 * _FOREARM)
    reached = np.abs(cos_bend) <= 1.0
    bend = np.arccos(np.clip(cos_bend, -1.0, 1.0))  # only bend > 0 keeps J3 in 50..170 deg
    q2 = _wrap(
        np.arctan2(across, up) - np.arctan2(_FOREARM * np.sin(bend), A2 + _FOREARM * np.cos(bend))
    )
    return np.stack([q1, q2, bend + _FOREARM_ANGLE], axis=-1), reached, on_axis


def _wrist_flips(rotation: np.ndarray, seed_q4: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Joints 4-6 with ``Rz(q4) Ry(-q5) Rz(q6) = rotation`` ``(M, 3, 3)``: ``(M, 2, 3)`` angles of
    both wrist flips, and the wrist singularity ``(M,)``."""
    r = rotation
    sin5 = np.hypot(r[:, 0, 2], r[:, 1, 2])
    singular = sin5 < _SINGULAR
    q5 = np.arctan2(sin5, r[:, 2, 2])
    q4 = np.where(singular, seed_q4, np.arctan2(-r[:, 1, 2], -r[:, 0, 2]))
    q6 = np.where(
        singular,
        _wrap(np.arctan2(r[:, 1, 0], r[:, 0, 0]) - q4),
        np.arctan2(-r[:, 2, 1], r[:, 2, 0]),
    )
    first = np.stack([q4, q5, q6], axis=-1)
    second = np.stack([_wrap(q4 + np.pi), -q5, _wrap(q6 + np.pi)], axis=-1)
    return np.stack([first, second], axis=1), singular


def ik_batch(flanges: np.ndarray, seeds: np.ndarray) -> IkCandidates:
    """Every closed-form IK solution of flange poses ``(N, 4, 4)`` (metres, world frame).

    ``seeds`` ``(N, 6)`` or ``(6,)`` (radians) fix the free angle at singularities.
    """
    flanges = np.asarray(flanges, dtype=np.float64).reshape(-1, 4, 4)
    count = len(flanges)
    seeds = np.broadcast_to(np.asarray(seeds, dtype=np.float64), (count, 6))
    wrist = flanges[:, :3, 3] - D6 * flanges[:, :3, 2]
    arm, reached, on_axis = _arm_branches(wrist, seeds[:, 0])
    base_to_3 = dh_chain(np.concatenate([arm.reshape(-1, 3), np.zeros((2 * count, 3))], axis=1), 3)
    rotation = np.swapaxes(base_to_3[:, 2, :3, :3], 1, 2) @ np.repeat(flanges[:, :3, :3], 2, axis=0)
    wrist_angles, wrist_singular = _wrist_flips(rotation, np.repeat(seeds[:, 3], 2))
    q = np.empty((count, 2, 2, 2, 6))  # branch, flip, turn, joint
    q[..., :3] = arm[:, :, None, None, :]
    q[..., 3:] = wrist_angles.reshape(count, 2, 2, 1, 3)
    q[:, :, :, 1, 5] -= 2.0 * np.pi * np.sign(q[:, :, :, 0, 5])
    q = q.reshape(count, 8, 6)
    excess = np.maximum(JOINT_LOWER - q, q - JOINT_UPPER)  # rad, > 0 outside a limit
    arm_ok = np.repeat(reached, 4, axis=1)
    valid = arm_ok & (excess.max(axis=2) <= _LIMIT_SLACK)
    reasons = []
    for index in range(count):
        if valid[index].any():
            reasons.append("")
        elif not arm_ok[index].any():
            reasons.append(OUT_OF_REACH)
        else:
            first_turns = arm_ok[index] & (np.arange(8) % 2 == 0)
            worst = np.where(first_turns, excess[index].max(axis=1), np.inf)
            nearest = int(np.argmin(worst))
            reasons.append(f"joint limit J{int(np.argmax(excess[index, nearest])) + 1}")
    singular = on_axis | wrist_singular.reshape(count, 2).any(axis=1)
    return IkCandidates(
        q=np.clip(q, JOINT_LOWER, JOINT_UPPER),
        valid=valid,
        reasons=tuple(reasons),
        singular=singular,
    )


def ik_candidates(flange: np.ndarray, seed: np.ndarray) -> tuple[list[np.ndarray], str]:
    """Every joint solution of one flange pose within the joint limits.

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
    batch = ik_batch(flange[None], seed)
    return list(batch.q[0][batch.valid[0]]), batch.reasons[0]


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


def arm_points(q: np.ndarray) -> np.ndarray:
    """Points along the arm's centre line, for clearance checks against the table and props.

    Parameters
    ----------
    q : array_like, shape (N, 6)
        Joint angles, radians.

    Returns
    -------
    ndarray, shape (N, 5, 3)
        World positions (m) of ``ARM_POINTS``: shoulder (J2 axis), elbow (J3 axis), start of
        the forearm, wrist centre, flange. The arm is the capsules between consecutive points,
        of the ``ARM_POINT_RADII`` of ``assets/rv2a/rv2a.xml``'s collision geoms.
    """
    frames = dh_chain(np.asarray(q, dtype=np.float64).reshape(-1, 6))
    return frames[:, [0, 1, 2, 3, 5]][:, :, :3, 3]


def reachable(
    tool_poses: np.ndarray, tool_in_flange: object, table_clearance: float | None = None
) -> ReachReport:
    """Check whether every pose of a tool trajectory can be taken by the RV-2A.

    Parameters
    ----------
    tool_poses : array_like, shape (L, 7)
        Tool poses ``x, y, z, qw, qx, qy, qz`` (metres, unit quaternion) in the world frame.
    tool_in_flange : array_like, shape (7,), or an object with ``as_array()``
        Pose of the tool frame in the flange frame (the grasp offset of ``sim/tools.py``).
    table_clearance : float, optional
        When given (m), a solution only counts if every ``arm_points`` capsule stays this far
        above the table (z = 0); failing samples get the reason ``"arm below table"``.

    Returns
    -------
    ReachReport
        Per sample: reachable or not, and the reason. Props are not checked for collisions.
    """
    batch = ik_batch(tool_to_flange(tool_poses, tool_in_flange), HOME)
    valid, reasons = batch.valid, list(batch.reasons)
    if table_clearance is not None:
        points = arm_points(batch.q.reshape(-1, 6)).reshape(*batch.valid.shape, 5, 3)
        lowest = np.min(points[..., 2] - ARM_POINT_RADII, axis=-1)  # m, (L, 8)
        clear = valid & (lowest >= table_clearance)
        for index in np.flatnonzero(valid.any(axis=1) & ~clear.any(axis=1)):
            reasons[index] = BELOW_TABLE
        valid = clear
    ok = valid.any(axis=1)
    ok.flags.writeable = False
    return ReachReport(reachable=ok, reasons=tuple(reasons))
