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
from sim.demonstrators.profiles import Profile, profile_of
from sim.demonstrators.tracker import scene_objects
from sim.robot.grasps import held_tool
from sim.robot.kinematics import reachable
from sim.robot.rv2a import ARM_POINT_RADII, JOINT_LOWER, JOINT_UPPER, MAX_JOINT_SPEED, arm_points
from sim.robot.trajectory import tool_to_joint_trajectory
from sim.world.layout import COFFEE_JAR_PLACES
from sim.world.props import JAR, TOAST, VESSEL

_POINTS_PER_SEGMENT = 8  # samples along each arm capsule for the clearance check


def _object_cylinders(demonstration: Demonstration, task: str) -> dict[str, tuple[float, ...]]:
    """Every prop of the task's table as an upright cylinder (x, y, radius, height), m."""
    props = dict(demonstration.objects)
    if task == "coffee":
        props |= COFFEE_JAR_PLACES
    shapes = {"jar": (JAR.radius, JAR.height),
              "toast": (0.5 * float(np.hypot(TOAST.size_x, TOAST.size_y)), TOAST.thickness)}
    cylinders = {}
    for name, (x, y, _, _) in props.items():
        if name in COFFEE_JAR_PLACES and task == "coffee":
            radius, height = JAR.radius, JAR.height
        else:
            radius, height = shapes.get(name, (VESSEL.outer_radius, VESSEL.height))
        cylinders[name] = (x, y, radius, height)
    return cylinders


def arm_clearance(q: np.ndarray, cylinders: dict[str, tuple[float, ...]]) -> dict[str, float]:
    """Smallest gap (m) between the RV-2A's arm capsules and each upright cylinder.

    Parameters
    ----------
    q : numpy.ndarray, shape (N, 6)
        Joint angles along a path, rad.
    cylinders : dict
        Name -> (x, y, radius, height) in m, standing on the table.

    Returns
    -------
    dict
        Name -> gap in m (negative: the arm runs into it). The held tool and the gripper are
        not part of the arm here.
    """
    points = arm_points(q)  # (N, 5, 3)
    fractions = np.linspace(0.0, 1.0, _POINTS_PER_SEGMENT)[None, None, :, None]
    samples = points[:, :-1, None, :] + fractions * (points[:, 1:, None, :] - points[:, :-1,
                                                                                   None, :])
    radii = np.maximum(ARM_POINT_RADII[:-1], ARM_POINT_RADII[1:])[None, :, None]
    gaps = {}
    for name, (x, y, radius, height) in cylinders.items():
        horizontal = np.hypot(samples[..., 0] - x, samples[..., 1] - y) - radius
        above = samples[..., 2] - height
        outside = np.hypot(np.maximum(horizontal, 0.0), np.maximum(above, 0.0))
        inside = np.minimum(np.maximum(horizontal, above), 0.0)
        gaps[name] = float((outside + inside - radii).min())
    return gaps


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
    wrist_margin : float
        Smallest |J5| along the path, degrees: near 0 the wrist is singular and J4 and J6
        swing fast for small changes of the tool's orientation.
    clearance : float
        Smallest gap between the arm (without the gripper and the held tool) and any prop on
        the table, m; negative when the arm would run into one.
    summary : str
        Unreachable samples, if any (``sim.robot.kinematics.ReachReport.summary``).
    """

    reachable: bool
    limit_margin: float
    slow_down: float
    wrist_margin: float
    clearance: float
    summary: str


def robot_demand(demonstration: Demonstration, task: str,
                 profile: str | Profile | None = None) -> RobotDemand:
    """Reach, joint-limit margin and needed slow-down of ``demonstration`` of ``task``.

    The poses are taken as the robot is commanded with them: as recorded (a recording is
    never corrected here; where a lab maps its field, ``sim.demonstrators.tracker.corrected``
    corrected it before). ``profile`` only places the props: with an unmapped field they
    stand where the tracker's readings, the field taken off, put them
    (``sim.demonstrators.tracker.scene_objects``).
    """
    tool = held_tool(task)
    poses = np.asarray(demonstration.poses, dtype=np.float64)
    standing = scene_objects(demonstration.objects,
                             None if profile is None else profile_of(profile))
    demonstration = Demonstration(poses, standing, demonstration.rate, demonstration.labels)
    report = reachable(poses, tool.tool_in_flange)
    if not report.all_reachable:
        return RobotDemand(False, 0.0, float("inf"), 0.0, float("-inf"), report.summary())
    path = tool_to_joint_trajectory(poses, demonstration.rate, tool.tool_in_flange)
    margin = np.minimum(path.q - JOINT_LOWER, JOINT_UPPER - path.q).min()
    slow_down = (np.abs(path.qd).max(axis=0) / MAX_JOINT_SPEED).max()
    gaps = arm_clearance(path.q, _object_cylinders(demonstration, task))
    wrist = float(np.degrees(np.abs(path.q[:, 4]).min()))
    return RobotDemand(True, float(np.degrees(margin)), float(slow_down), wrist,
                       min(gaps.values(), default=float("inf")), report.summary())
