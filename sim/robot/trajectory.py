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


_STRETCH_ROUNDING = 1e-6  # relative: stretched passages end this far under their limits
STRETCH_RAMP = 0.02  # s, time constant with which a local slow-down fades in and out
# (assumption: about three servo periods of the RV-2A, so the arm brakes over a few commands
# rather than in one; short, so the rest of the motion keeps its pace)


def stretch_to_speed_limits(
    trajectory: JointTrajectory,
    limits: np.ndarray = MAX_JOINT_SPEED,
    ramp: float = STRETCH_RAMP,
) -> JointTrajectory:
    """The same joint path, slowed down locally wherever a joint would exceed ``limits``.

    A uniform slow-down has a ceiling (``sim.task.replay.MAX_SLOWDOWN``); near the wrist
    singularity (J5 near 0) a small turn of the tool asks for a fast half turn of J4 and J6
    that no such ceiling covers, and the arm, unable to follow, whips the tool. Here every
    command interval takes at least as long as its fastest joint needs at its limit, and the
    stretch factor fades in and out exponentially with time constant ``ramp`` (the smallest
    such envelope over the factors needed: a forward and a backward pass), so the arm brakes
    over a few commands. The path (the joint positions in order) is unchanged, resampled at
    the original command period by linear interpolation; elsewhere the trajectory keeps its
    timing.

    Parameters
    ----------
    trajectory : JointTrajectory
        Commands at a fixed period.
    limits : ndarray, shape (6,)
        Joint speeds not to exceed, rad/s (default Table 4.2).
    ramp : float
        Time constant of the slow-down's fading in and out, s.

    Returns
    -------
    JointTrajectory
        ``trajectory`` itself when every joint is within ``limits``; else the stretched one,
        longer by the time the fast passages needed.
    """
    limits = np.asarray(limits, dtype=np.float64)
    if limits.shape != (6,) or not np.all(limits > 0.0):
        raise ValueError(f"limits must be 6 positive joint speeds (rad/s); got {limits}")
    period = trajectory.period
    steps = np.abs(np.diff(trajectory.q, axis=0))  # rad per command
    needed = np.max(steps / (limits * period), axis=1)  # stretch factor per interval
    if needed.max(initial=0.0) <= 1.0:
        return trajectory
    factor = _envelope(np.maximum(needed * (1.0 + _STRETCH_ROUNDING), 1.0),
                       float(np.exp(-period / ramp)) if ramp > 0.0 else 0.0)
    times = np.concatenate([[0.0], np.cumsum(factor * period)])
    count = int(np.floor(times[-1] / period + 1e-9)) + 1
    uniform_times = np.arange(count) * period
    if uniform_times[-1] < times[-1] - 1e-12:
        uniform_times = np.append(uniform_times, uniform_times[-1] + period)
        times[-1] = uniform_times[-1]  # the last interval takes the rest of a period
    q = np.stack([np.interp(uniform_times, times, trajectory.q[:, j]) for j in range(6)], axis=1)
    return JointTrajectory(times=uniform_times, q=q, qd=np.gradient(q, uniform_times, axis=0))


def _envelope(needed: np.ndarray, keep: float) -> np.ndarray:
    """The smallest ``f >= needed`` (factors >= 1) whose excess over 1 shrinks by at most
    ``keep`` per step either way (a forward and a backward pass); the fading tails are cut
    where their excess drops under _STRETCH_ROUNDING, so far from a fast passage the
    commands keep their times exactly."""
    required = needed - 1.0
    excess = required.copy()
    for index in range(1, len(excess)):
        excess[index] = max(excess[index], keep * excess[index - 1])
    for index in range(len(excess) - 2, -1, -1):
        excess[index] = max(excess[index], keep * excess[index + 1])
    excess[(excess < _STRETCH_ROUNDING) & (required <= 0.0)] = 0.0
    return 1.0 + excess
