"""The Mitsubishi RV-2A: its Denavit-Hartenberg table, joint limits and forward kinematics.

The table (dissertation Table 4.3, lengths of a public RV-2A controller program) in the classic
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

Frame 6 is the ``flange`` site of ``assets/rv2a/rv2a.xml``. The joint limits, joint speeds and
``home`` configuration are those of Table 4.2; :func:`arm_points` gives points along the arm's
centre line, with the radii of its collision geoms, for clearance checks. Transforms are in the
world frame, whose origin is the robot base on the table. The inverse kinematics are in
``sim.robot.inverse_kinematics``.
"""

from __future__ import annotations

import math

import numpy as np

D1 = 0.35  # m, base to shoulder height, Table 4.3 (public RV-2A controller program)
A1 = 0.10  # m, shoulder offset, Table 4.3
A2 = 0.25  # m, upper arm, Table 4.3
A3 = 0.13  # m, elbow offset, Table 4.3
D4 = 0.25  # m, forearm, Table 4.3 as a public RV-2A controller program gives it (text: 0.254)
D6 = 0.07  # m, wrist centre to flange face: an assumption, the table's 0.24 includes a tool

DH_D = np.array([D1, 0.0, 0.0, D4, 0.0, D6])  # m
DH_A = np.array([A1, A2, A3, 0.0, 0.0, 0.0])  # m
DH_ALPHA = np.array([-np.pi / 2, 0.0, -np.pi / 2, np.pi / 2, -np.pi / 2, 0.0])  # rad
DH_OFFSET = np.array([0.0, -np.pi / 2, -np.pi / 2, 0.0, 0.0, 0.0])  # rad

JOINT_LOWER = np.deg2rad([-160.0, -45.0, 50.0, -160.0, -120.0, -200.0])  # rad, Table 4.2
JOINT_UPPER = np.deg2rad([160.0, 135.0, 170.0, 160.0, 120.0, 200.0])  # rad, Table 4.2
MAX_JOINT_SPEED = np.deg2rad([150.0, 150.0, 180.0, 240.0, 180.0, 330.0])  # rad/s, Table 4.2
HOME = np.deg2rad([0.0, 0.0, 90.0, 0.0, 90.0, 0.0])  # rad, the `home` keyframe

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
