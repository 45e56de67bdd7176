"""Joint speeds of an RV-2A joint trajectory against the limits of Table 4.2.

:func:`speed_violations` names every joint that moves faster than its maximum speed
(``sim.robot.rv2a.MAX_JOINT_SPEED``, rad/s) somewhere, as a :class:`SpeedViolation`; a forced
change of IK branch shows up as such a spike. ``sim.robot.trajectory.fit_speed_limits`` slows a tool
trajectory down uniformly until its joints keep under their limits.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.robot.joint_trajectory import JointTrajectory
from sim.robot.rv2a import MAX_JOINT_SPEED


@dataclass(frozen=True)
class SpeedViolation:
    """Samples where one joint moves faster than Table 4.2 allows.

    Attributes
    ----------
    joint : int
        Joint number, 1..6.
    samples : int
        How many samples exceed the limit.
    first_sample : int
        Index of the first of them.
    peak_speed : float
        Largest absolute speed, rad/s.
    limit : float
        The joint's maximum speed, rad/s.
    """

    joint: int
    samples: int
    first_sample: int
    peak_speed: float
    limit: float

    def __str__(self) -> str:
        return (
            f"J{self.joint}: {self.samples} samples above {np.rad2deg(self.limit):.0f} deg/s from "
            f"sample {self.first_sample}, peak {np.rad2deg(self.peak_speed):.1f} deg/s"
        )


def speed_violations(
    qd: np.ndarray | JointTrajectory, limits: np.ndarray = MAX_JOINT_SPEED
) -> tuple[SpeedViolation, ...]:
    """Joints whose speed exceeds ``limits`` somewhere.

    Parameters
    ----------
    qd : ndarray, shape (N, 6), or JointTrajectory
        Joint velocities, rad/s (a trajectory's ``qd``).
    limits : ndarray, shape (6,)
        Maximum speeds, rad/s (default Table 4.2).

    Returns
    -------
    tuple of SpeedViolation
        One per offending joint, in joint order; empty when every speed is within its limit.
    """
    velocities = qd.qd if isinstance(qd, JointTrajectory) else np.asarray(qd, dtype=np.float64)
    if velocities.ndim != 2 or velocities.shape[1] != 6:
        raise ValueError(f"joint velocities must have shape (N, 6); got {velocities.shape}")
    speeds = np.abs(velocities)
    violations = []
    for joint in range(6):
        over = np.flatnonzero(speeds[:, joint] > limits[joint])
        if over.size:
            violations.append(
                SpeedViolation(
                    joint=joint + 1,
                    samples=int(over.size),
                    first_sample=int(over[0]),
                    peak_speed=float(speeds[:, joint].max()),
                    limit=float(limits[joint]),
                )
            )
    return tuple(violations)
