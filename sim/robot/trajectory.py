"""From a tool-pose trajectory (30 Hz, or any rate) to an RV-2A joint trajectory at 141 Hz.

The dissertation (section 4.1) resamples the generated trajectory at the robot's 7.1 ms
operation control time (about 141 Hz) and solves every command by inverse kinematics. Here:
positions are interpolated linearly and quaternions by slerp, the grasp offset turns tool
poses into flange poses, and each flange pose is solved nearest the previous solution, so the
joint path stays on one branch; joint velocities are finite differences of that path.

The steps are modules of their own: :mod:`sim.robot.resampling` (resampling),
:mod:`sim.robot.joint_trajectory` (:class:`JointTrajectory` and the joint path) and
:mod:`sim.robot.speed` (joint-speed violations). This module chains them for a tool trajectory.
"""

from __future__ import annotations

import numpy as np

from sim.robot.grasps import tool_to_flange
from sim.robot.joint_trajectory import JointTrajectory, solve_joint_path
from sim.robot.resampling import COMMAND_RATE, resample_poses
from sim.robot.rv2a import HOME, MAX_JOINT_SPEED
from sim.robot.speed import speed_violations

_RETIME_ATTEMPTS = 6  # slow-down refinements before fit_speed_limits gives up


def tool_to_joint_trajectory(
    tool_poses: np.ndarray,
    rate: float,
    tool_in_flange: object,
    seed: np.ndarray = HOME,
    command_rate: float = COMMAND_RATE,
    slow_down: float = 1.0,
) -> JointTrajectory:
    """Joint trajectory at ``command_rate`` that moves the held tool along ``tool_poses``.

    Parameters
    ----------
    tool_poses : array_like, shape (L, 7)
        Tool poses ``x, y, z, qw, qx, qy, qz`` (metres, unit quaternions) at ``rate`` Hz.
    rate : float
        Sampling rate of ``tool_poses``, Hz (30 for demonstrations).
    tool_in_flange : array_like, shape (7,), or an object with ``as_array()``
        Grasp offset: pose of the tool frame in the flange frame (``sim/robot/grasps.py``).
    seed : array_like, shape (6,)
        Configuration the first sample's solution is chosen nearest to, radians.
    command_rate : float
        Command rate, Hz.
    slow_down : float
        Play the tool trajectory this many times slower (the same path, uniformly retimed);
        see :func:`fit_speed_limits`.

    Returns
    -------
    JointTrajectory
        ``N = floor((L - 1) / rate * slow_down * command_rate) + 1`` commands. A forced
        branch change shows up as a joint-speed spike: check :func:`speed_violations`.

    Raises
    ------
    TrajectoryUnreachableError
        When some resampled sample cannot be reached (indices are of the resampled samples).
    """
    if not slow_down > 0.0:
        raise ValueError(f"slow_down must be positive; got {slow_down}")
    times, resampled = resample_poses(tool_poses, rate / slow_down, command_rate)
    q = solve_joint_path(tool_to_flange(resampled, tool_in_flange), seed)
    return JointTrajectory(times=times, q=q, qd=np.gradient(q, times, axis=0))


def fit_speed_limits(
    tool_poses: np.ndarray,
    rate: float,
    tool_in_flange: object,
    seed: np.ndarray = HOME,
    margin: float = 0.95,
    max_slow_down: float = 20.0,
    command_rate: float = COMMAND_RATE,
) -> tuple[JointTrajectory, float]:
    """Joint trajectory of ``tool_poses`` slowed down uniformly until every joint stays within
    ``margin`` times its Table 4.2 speed.

    Parameters
    ----------
    tool_poses, rate, tool_in_flange, seed, command_rate
        As for :func:`tool_to_joint_trajectory`.
    margin : float
        Fraction of the maximum joint speeds to stay under, in (0, 1].
    max_slow_down : float
        Largest slow-down factor to try.

    Returns
    -------
    trajectory : JointTrajectory
        The retimed joint trajectory (the unchanged one when it already fits).
    slow_down : float
        The factor applied (1.0 when none was needed); durations grow by this factor.

    Raises
    ------
    ValueError
        When more than ``max_slow_down`` would be needed, or slowing down does not lower the
        peak speed (a jump between IK branches, which no retiming removes).
    """
    if not 0.0 < margin <= 1.0:
        raise ValueError(f"margin must be in (0, 1]; got {margin}")
    slow_down = 1.0
    for _ in range(_RETIME_ATTEMPTS):
        trajectory = tool_to_joint_trajectory(
            tool_poses, rate, tool_in_flange, seed, command_rate, slow_down
        )
        excess = float(np.max(np.abs(trajectory.qd).max(axis=0) / (margin * MAX_JOINT_SPEED)))
        if excess <= 1.0:
            return trajectory, slow_down
        needed = slow_down * excess * (1.0 + 1e-3)  # resampling shifts peaks a little: overshoot
        violations = "; ".join(str(v) for v in speed_violations(trajectory))
        if slow_down > 1.0 and excess > 1.5:
            raise ValueError(
                f"slowing the tool trajectory down {slow_down:.3g} times left the joints at "
                f"{excess:.3g} times {margin:.0%} of their speeds ({violations}): a jump between "
                "IK branches, which no retiming removes"
            )
        if needed > max_slow_down:
            raise ValueError(
                f"tool trajectory needs a slow-down of {needed:.3g}, more than max_slow_down = "
                f"{max_slow_down:.3g}, to keep under {margin:.0%} of the joint speeds "
                f"({violations})"
            )
        slow_down = needed
    raise ValueError(
        f"slow-down did not converge after {_RETIME_ATTEMPTS} attempts ({slow_down:.3g})"
    )
