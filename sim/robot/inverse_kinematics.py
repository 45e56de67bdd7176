"""Closed-form inverse kinematics of the RV-2A, from the DH table of ``sim.robot.rv2a``.

The wrist is spherical (axes 4, 5 and 6 meet at the wrist centre), so the inverse kinematics
is closed form: the wrist centre fixes joints 1 to 3, the orientation left over fixes joints 4
to 6. A flange pose has up to 8 candidates (2 shoulder branches x 2 wrist flips x 2 turns of
J6): :func:`ik_batch` finds them for many poses at once, :func:`ik_candidates` for one, and
:func:`inverse_kinematics` returns the one nearest a seed. Flange poses are homogeneous
transforms or 7-vectors ``x, y, z, qw, qx, qy, qz`` (metres, unit quaternion scalar first) in
the world frame, whose origin is the robot base on the table; joint angles are radians.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.poses import as_poses, poses_to_matrices
from sim.robot.rv2a import A1, A2, A3, D1, D4, D6, HOME, JOINT_LOWER, JOINT_UPPER, dh_chain

_FOREARM = float(np.hypot(A3, D4))  # m, elbow axis to wrist centre
_FOREARM_ANGLE = float(np.arctan2(A3, D4))  # rad, forearm line against the d4 direction
_LIMIT_SLACK = 1e-9  # rad, rounding allowed at a joint limit
_SINGULAR = 1e-9  # sin(q5) or wrist radius below which the branch angle is taken from the seed

OUT_OF_REACH = "out of reach"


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
