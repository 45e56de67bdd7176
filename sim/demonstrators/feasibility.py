"""What a demonstration asks of the RV-2A: reach, distance to the joint limits, joint speed.

The scoring replays a demonstration on the robot at the demonstration's own pace slowed down
uniformly (at most 4x) until no joint exceeds its Table 4.2 speed. A demonstration the robot
can follow is therefore one that is reachable everywhere, stays clear of the joint limits
(no forced branch changes) and needs a modest slow-down.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from deduction import Demonstration
from sim.kinematics import JOINT_LOWER, JOINT_UPPER, MAX_JOINT_SPEED, reachable
from sim.tools import held_tool
from sim.trajectory import tool_to_joint_trajectory


@dataclass(frozen=True)
class RobotDemand:
    """The RV-2A following one demonstration (IK along the smoothest branch, 141 Hz).

    Attributes
    ----------
    reachable : bool
        Every sample has an IK solution within the joint limits.
    limit_margin : float
        Smallest distance of any joint to its limits along the path, degrees.
    slow_down : float
        Factor by which the demonstration must be slowed for every joint to stay within its
        Table 4.2 speed (1 or less: it can be played as recorded).
    summary : str
        Unreachable samples, if any (``sim.kinematics.ReachReport.summary``).
    """

    reachable: bool
    limit_margin: float
    slow_down: float
    summary: str


def robot_demand(demonstration: Demonstration, task: str) -> RobotDemand:
    """Reach, joint-limit margin and needed slow-down of ``demonstration`` of ``task``."""
    tool = held_tool(task)
    report = reachable(demonstration.poses, tool.tool_in_flange)
    if not report.all_reachable:
        return RobotDemand(False, 0.0, float("inf"), report.summary())
    path = tool_to_joint_trajectory(demonstration.poses, demonstration.rate,
                                    tool.tool_in_flange)
    margin = np.minimum(path.q - JOINT_LOWER, JOINT_UPPER - path.q).min()
    slow_down = (np.abs(path.qd).max(axis=0) / MAX_JOINT_SPEED).max()
    return RobotDemand(True, float(np.degrees(margin)), float(slow_down), report.summary())
