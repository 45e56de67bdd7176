"""Which tool poses the RV-2A can reach: a whole trajectory checked in a :class:`ReachReport`.

:func:`reachable` checks a tool trajectory sample by sample: which samples the RV-2A can take
within its joint limits (and, if asked, with the arm clear of the table). The pieces it uses
live by concept: :mod:`sim.robot.rv2a` (the Denavit-Hartenberg table of Table 4.3, the joint
limits and speeds of Table 4.2, forward kinematics), :mod:`sim.robot.inverse_kinematics` (the
closed form; the wrist is spherical), :mod:`sim.poses` (pose algebra) and
:mod:`sim.robot.grasps` (the held tool's grasp offset).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.robot.grasps import tool_to_flange
from sim.robot.inverse_kinematics import ik_batch
from sim.robot.rv2a import ARM_POINT_RADII, HOME, arm_points

BELOW_TABLE = "arm below table"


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


def reachable(
    tool_poses: np.ndarray, tool_in_flange: object, table_clearance: float | None = None
) -> ReachReport:
    """Check whether every pose of a tool trajectory can be taken by the RV-2A.

    Parameters
    ----------
    tool_poses : array_like, shape (L, 7)
        Tool poses ``x, y, z, qw, qx, qy, qz`` (metres, unit quaternion) in the world frame.
    tool_in_flange : array_like, shape (7,), or an object with ``as_array()``
        Pose of the tool frame in the flange frame
        (:attr:`sim.robot.grasps.HeldTool.tool_in_flange`).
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
