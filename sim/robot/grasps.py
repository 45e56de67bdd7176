"""The held-tool contract: which tool the robot holds in each task, where its flange holds
it, and the transforms between tool poses (the demonstrations') and flange poses (the robot's).

Grasp offsets
-------------
``tool_in_flange`` is the pose of the tool frame in the RV-2A flange frame (flange site,
its +z out of the flange). The robot holds the tool rigidly, so
``flange_pose = tool_pose * inverse(tool_in_flange)`` (:func:`flange_pose_from_tool`).

- Vessel A is held from the side at mid-height with the flange axis along the vessel's
  +y: the pour axis is the flange axis, so a pour is a rotation of joint 6 alone. With the
  arm reaching forward (flange +z along world +x) the vessel pours towards world -y.
- Spoon and knife are held near the end of the handle; the flange axis runs along the
  handle towards the working end (tool -x), bent down through the flat by the tool's
  handle bend (knife 10 degrees, spoon 0), the tool's +z near the flange's +x.

The tools' frames and dimensions are in :mod:`sim.world.props`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.poses import Pose, as_poses, axis_angle, compose, invert, poses_to_matrices, rotate
from sim.world.props import (
    KNIFE,
    KNIFE_HANDLE_Z,
    SPOON,
    SPOON_HANDLE_Z,
    VESSEL,
    Knife,
    Spoon,
    Vessel,
)

# Gripper: the RV-2A of the dissertation carries a two-finger hand; its size is not given.
GRIPPER_DEPTH = 0.06  # m, flange face to the grasp point between the fingertips (assumption)


@dataclass(frozen=True)
class HeldTool:
    """A tool the robot holds for a whole task and where the flange holds it.

    Attributes
    ----------
    name : str
        Body name of the tool in the scenes (not an object of the demonstrations).
    geometry : Vessel | Spoon | Knife
        Its dimensions.
    tool_in_flange : Pose
        Pose of the tool frame in the flange frame.
    """

    name: str
    geometry: Vessel | Spoon | Knife
    tool_in_flange: Pose


# Vessel A from the side, at mid-height. Tool axes in flange axes: tool x = flange y,
# tool y = flange z, tool z = flange x, the 120-degree turn about (1, 1, 1).
# The vessel's bottom centre lies half a height down the vessel axis (flange -x) from the
# grasp point, and the grasp point lies GRIPPER_DEPTH + radius out along the flange axis.
VESSEL_A = HeldTool(
    name="vessel_A",
    geometry=VESSEL,
    tool_in_flange=Pose(
        position=(-0.5 * VESSEL.height, 0.0, GRIPPER_DEPTH + VESSEL.outer_radius),
        quaternion=(0.5, 0.5, 0.5, 0.5),
    ),
)

# Spoon and knife: held 2 cm from the handle end (assumption), the handle leaving the
# fingers at a bend to the flange axis, downwards from the wrist. The knife's 10 degrees keep
# the wrist (link 5) off the table while the blade lies flat on the toast (in line, it struck
# the table in every jam demonstration); 20 degrees and more drove the wrist through its
# singularity during the dip (joint 4 flips). The spoon is held in line: its demonstrations
# never bring the bowl flat near the table, and a bend only raised its joint speeds.
_HANDLE_GRIP = 0.02  # m, from the handle end to the middle of the fingertips (assumption)
KNIFE_HANDLE_BEND = float(np.radians(10.0))  # rad, knife handle against the flange axis
SPOON_HANDLE_BEND = 0.0  # rad, spoon handle in line with the flange axis


def _handle_grasp(grip_x: float, grip_z: float, bend: float) -> Pose:
    """Grasp offset of a handled tool held at ``(grip_x, 0, grip_z)`` of its tool frame.

    The flange axis, in tool axes, is ``(-cos bend, 0, -sin bend)``: towards the working end
    and down through the tool's flat. Tool axes in flange axes are a turn of
    ``pi/2 + bend`` about the flange's y axis (tool z = flange x when ``bend`` is 0).
    """
    turn = 0.5 * np.pi + bend
    quaternion = tuple(float(v) for v in axis_angle((0.0, 1.0, 0.0), turn))
    axis_in_tool = np.array([-np.cos(bend), 0.0, -np.sin(bend)])
    flange_in_tool = np.array([grip_x, 0.0, grip_z]) - GRIPPER_DEPTH * axis_in_tool
    position = -rotate(quaternion, flange_in_tool)
    return Pose(tuple(float(v) for v in position), quaternion)  # type: ignore[arg-type]


SPOON_TOOL = HeldTool(
    name="spoon",
    geometry=SPOON,
    tool_in_flange=_handle_grasp(SPOON.handle_end - _HANDLE_GRIP, SPOON_HANDLE_Z,
                                  SPOON_HANDLE_BEND),
)
KNIFE_TOOL = HeldTool(
    name="knife",
    geometry=KNIFE,
    tool_in_flange=_handle_grasp(KNIFE.handle_end - _HANDLE_GRIP, KNIFE_HANDLE_Z,
                                  KNIFE_HANDLE_BEND),
)

TASKS = ("pouring", "coffee", "jam")
HELD_TOOLS = {"pouring": VESSEL_A, "coffee": SPOON_TOOL, "jam": KNIFE_TOOL}
def held_tool(task: str) -> HeldTool:
    """The tool the robot holds in ``task`` ("pouring", "coffee" or "jam")."""
    try:
        return HELD_TOOLS[task]
    except KeyError:
        raise ValueError(f"unknown task {task!r}; the tasks are {', '.join(TASKS)}") from None


def flange_pose_from_tool(tool_poses: np.ndarray, tool: HeldTool) -> np.ndarray:
    """Flange poses that put the held tool at ``tool_poses``, shapes (..., 7) -> (..., 7)."""
    return compose(tool_poses, invert(tool.tool_in_flange.as_array()))


def tool_pose_from_flange(flange_poses: np.ndarray, tool: HeldTool) -> np.ndarray:
    """Tool poses for the flange at ``flange_poses``, shapes (..., 7) -> (..., 7)."""
    return compose(flange_poses, tool.tool_in_flange.as_array())


def tool_to_flange(tool_poses: np.ndarray, tool_in_flange: object) -> np.ndarray:
    """Flange poses holding the tool at ``tool_poses``: ``flange = tool * inverse(tool_in_flange)``.

    Parameters
    ----------
    tool_poses : array_like, shape (L, 7)
        Tool frame poses in the world frame (metres, w-first unit quaternions).
    tool_in_flange : array_like, shape (7,), or an object with ``as_array()``
        Pose of the tool frame in the flange frame (:attr:`HeldTool.tool_in_flange`).

    Returns
    -------
    ndarray, shape (L, 4, 4)
        Homogeneous flange transforms in the world frame.
    """
    offset = tool_in_flange.as_array() if hasattr(tool_in_flange, "as_array") else tool_in_flange
    grasp = poses_to_matrices(as_poses(offset, "tool_in_flange").reshape(1, 7))[0]
    return poses_to_matrices(as_poses(tool_poses, "tool poses")) @ np.linalg.inv(grasp)
