"""How an environment action becomes the RV-2A's next joint command.

Two action types (the ``action_type`` argument of every ToolHandling environment):

- ``"joint_position"``: the action is the six joint angles to command next (rad), bounded by
  the Table 4.2 joint limits, as the RV-2A controller takes them every 7.1 ms.
- ``"tool_delta"``: the action, in [-1, 1]^6, moves the commanded tool pose by at most
  :data:`TOOL_STEP` metres along world x, y, z and turns it by at most :data:`TOOL_TURN`
  radians about world x, y, z (a rotation vector); the inverse kinematics turn the new tool
  pose into joint angles nearest the previous command. A delta too fast for the joints is
  shortened; a pose out of reach, or one whose solution lies on another IK branch, is refused
  and the previous command kept.

Either way the command can be limited to the Table 4.2 joint speeds (:func:`limit_speed`).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import numpy as np
from gymnasium import spaces

from sim.poses import exp_map, matrix_to_pose, quaternion_multiply
from sim.robot import grasps
from sim.robot.inverse_kinematics import UnreachableError, inverse_kinematics
from sim.robot.resampling import COMMAND_RATE
from sim.robot.rv2a import JOINT_LOWER, JOINT_UPPER, MAX_JOINT_SPEED, forward_kinematics

ActionType = Literal["joint_position", "tool_delta"]
ACTION_TYPES: tuple[str, ...] = ("joint_position", "tool_delta")
COMMAND_PERIOD = 1.0 / COMMAND_RATE  # s, 7.1 ms operation control time (dissertation 4.1)
# Largest tool motion per command in "tool_delta" mode (assumption: 0.56 m/s and 1.4 rad/s,
# above the peaks of the virtual demonstrators' brisk reaches, below the arm's limits).
TOOL_STEP = 0.004  # m per command
TOOL_TURN = 0.01  # rad per command
_BRANCH_JUMP = 5.0  # joint motion of one delta beyond this many command reaches: another branch
_SHORTEN_MARGIN = 1.02  # a shortened delta ends 2 % inside the joint speeds


def action_space(action_type: ActionType) -> spaces.Box:
    """The action space of ``action_type``: joint angles (rad) or a unit tool delta, (6,)."""
    if action_type == "joint_position":
        return spaces.Box(JOINT_LOWER.copy(), JOINT_UPPER.copy(), dtype=np.float64)
    if action_type == "tool_delta":
        return spaces.Box(-1.0, 1.0, shape=(6,), dtype=np.float64)
    raise ValueError(f"action_type must be one of {ACTION_TYPES}; got {action_type!r}")


def commanded_tool_pose(q: np.ndarray, tool: grasps.HeldTool) -> np.ndarray:
    """Tool pose (7,) of the joint command ``q`` (6,) rad by forward kinematics."""
    return grasps.tool_pose_from_flange(matrix_to_pose(forward_kinematics(q)), tool)


def limit_speed(target: np.ndarray, previous: np.ndarray, periods: int = 1
                ) -> tuple[np.ndarray, bool]:
    """Move from ``previous`` towards ``target`` (both (6,), rad) no faster than Table 4.2.

    Returns
    -------
    command : ndarray, shape (6,)
        The joint angles reachable within ``periods`` command periods at the maximum joint
        speeds.
    clipped : bool
        True when some joint had to be slowed.
    """
    reach = MAX_JOINT_SPEED * COMMAND_PERIOD * periods
    command = np.clip(target, previous - reach, previous + reach)
    return command, bool(np.any(command != target))


@dataclass(frozen=True)
class ToolCommand:
    """Result of a tool-delta action: the tool pose now commanded and its joint angles.

    Attributes
    ----------
    tool_pose : ndarray, shape (7,)
        Commanded tool pose x, y, z, qw, qx, qy, qz (m, unit quaternion).
    q : ndarray, shape (6,)
        Joint angles that put the tool there, rad.
    reachable : bool
        False when the moved pose had no IK solution within one command's joint motion at
        the Table 4.2 speeds (even shortened); then the previous command is kept.
    """

    tool_pose: np.ndarray
    q: np.ndarray
    reachable: bool


def _moved(tool_pose: np.ndarray, action: np.ndarray) -> np.ndarray:
    position = tool_pose[:3] + TOOL_STEP * action[:3]
    turn = exp_map(TOOL_TURN * action[3:])
    quaternion = quaternion_multiply(turn, tool_pose[3:])
    return np.concatenate([position, quaternion / np.linalg.norm(quaternion)])


def _solve(pose: np.ndarray, q: np.ndarray, tool: grasps.HeldTool
           ) -> tuple[np.ndarray | None, float]:
    """IK nearest ``q`` and how many times its joint motion exceeds one command's reach."""
    try:
        solution = inverse_kinematics(grasps.flange_pose_from_tool(pose, tool), seed=q)
    except UnreachableError:
        return None, np.inf
    return solution, float(np.max(np.abs(solution - q) / (MAX_JOINT_SPEED * COMMAND_PERIOD)))


def apply_tool_delta(action: np.ndarray, tool_pose: np.ndarray, q: np.ndarray,
                     tool: grasps.HeldTool) -> ToolCommand:
    """Move the commanded ``tool_pose`` (7,) by a unit ``action`` (6,) and solve the IK.

    A delta whose solution would move some joint faster than Table 4.2 allows is shortened
    once to fit (the joint motion of a small delta is nearly proportional to it); one that
    still does not fit, or needs a jump to another IK branch (more than
    :data:`_BRANCH_JUMP` times the reach), or has no solution, keeps the previous command.

    Parameters
    ----------
    action : ndarray, shape (6,)
        In [-1, 1] (clipped): translation along world x, y, z in units of :data:`TOOL_STEP`,
        rotation vector about world x, y, z in units of :data:`TOOL_TURN`.
    tool_pose : ndarray, shape (7,)
        The tool pose commanded so far.
    q : ndarray, shape (6,)
        The joint angles commanded so far (the IK picks the solution nearest them), rad.
    tool : grasps.HeldTool
        The held tool (its grasp offset).
    """
    action = np.clip(np.asarray(action, dtype=np.float64), -1.0, 1.0)
    moved = _moved(tool_pose, action)
    solution, excess = _solve(moved, q, tool)
    if 1.0 < excess <= _BRANCH_JUMP:
        action = action / (excess * _SHORTEN_MARGIN)
        moved = _moved(tool_pose, action)
        solution, excess = _solve(moved, q, tool)
    if solution is None or excess > 1.0:
        return ToolCommand(tool_pose=tool_pose.copy(), q=q.copy(), reachable=False)
    return ToolCommand(tool_pose=moved, q=solution, reachable=True)
