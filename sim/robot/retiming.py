"""Time-parameterising a tool trajectory for the RV-2A with TOPP-RA (``toppra``).

The tool path is kept; only its timing changes, and only where the arm needs it. Each
sample of the tool trajectory is solved by inverse kinematics
(:func:`sim.robot.joint_trajectory.solve_joint_path`); the joint path, the tool position
and the original time ``s`` are one cubic spline in ``s``, and TOPP-RA finds the fastest
``s(t)`` under

- the joint speeds of Table 4.2 (``sim.robot.rv2a.MAX_JOINT_SPEED``) over ``speed_margin``;
- joint accelerations :data:`MAX_JOINT_ACCELERATION`;
- the tool position's acceleration, at most :data:`CARRY_ACCELERATION` per axis (a bound for
  the carried contents; applied along the whole path, which also covers every carry);
- ``ds/dt <= 1``: never faster than the trajectory's own timing, so a pour or a stir keeps
  the time it took where the arm can follow it (the granules need that time to flow).

The commands are the spline sampled at ``command_rate`` along ``s(t)``, velocities included;
the trajectory starts and ends at rest.
"""

from __future__ import annotations

import numpy as np

from sim.robot.grasps import tool_to_flange
from sim.robot.joint_trajectory import JointTrajectory, solve_joint_path
from sim.robot.resampling import COMMAND_RATE
from sim.robot.rv2a import HOME, MAX_JOINT_SPEED

RAMP_TIME = 0.25  # s to reach a joint's Table 4.2 speed from rest: Table 4.2 gives no
# acceleration; a 0.2-0.3 s ramp is the estimate of DESIGN.md (third wave); 0.25 s gives
MAX_JOINT_ACCELERATION = MAX_JOINT_SPEED / RAMP_TIME  # rad/s^2: 10.5 10.5 12.6 16.8 12.6 23.0
MAX_JOINT_ACCELERATION.flags.writeable = False
CARRY_ACCELERATION = 10.0  # m/s^2 per axis of the tool position (assumption: about the 99th
# percentile of the tidy people's tool accelerations, 10-22 m/s^2, who spill nothing)
SPEED_MARGIN = 1.1  # commanded joint speeds end 10 % below Table 4.2 (servo lag)
_UNBOUNDED = 1e6  # a bound that never binds (units of the channel)
_GRID_PER_SAMPLE = 2  # TOPP-RA grid points per sample of the tool trajectory


class RetimingError(ValueError):
    """TOPP-RA found no parameterisation of the path under the bounds."""


def retime(
    tool_poses: np.ndarray,
    rate: float,
    tool_in_flange: object,
    seed: np.ndarray = HOME,
    command_rate: float = COMMAND_RATE,
    speed_margin: float = SPEED_MARGIN,
    joint_acceleration: np.ndarray = MAX_JOINT_ACCELERATION,
    carry_acceleration: float = CARRY_ACCELERATION,
) -> JointTrajectory:
    """Joint commands at ``command_rate`` that move the held tool along ``tool_poses`` as fast
    as the bounds allow and never faster than ``rate`` (module docstring).

    Parameters
    ----------
    tool_poses : array_like, shape (L, 7)
        Tool poses ``x, y, z, qw, qx, qy, qz`` (metres, unit quaternions) at ``rate`` Hz.
    rate : float
        Sampling rate of ``tool_poses``, Hz.
    tool_in_flange : array_like, shape (7,), or an object with ``as_array()``
        Grasp offset (``sim/robot/grasps.py``).
    seed : array_like, shape (6,)
        Configuration the first sample's solution is chosen nearest to, radians.
    command_rate : float
        Command rate, Hz.
    speed_margin : float
        Joint speeds stay under Table 4.2's over this factor (>= 1).
    joint_acceleration : ndarray, shape (6,)
        Joint acceleration bounds, rad/s^2.
    carry_acceleration : float
        Bound on each component of the tool position's acceleration, m/s^2.

    Returns
    -------
    JointTrajectory
        At least as long as ``(L - 1) / rate``; at rest at both ends.

    Raises
    ------
    TrajectoryUnreachableError
        When some sample cannot be reached.
    RetimingError
        When TOPP-RA finds no parameterisation (an infeasible path).
    """
    import toppra
    import toppra.algorithm
    import toppra.constraint

    poses = np.asarray(tool_poses, dtype=np.float64)
    if poses.ndim != 2 or poses.shape[1] != 7 or len(poses) < 2:
        raise ValueError(f"tool poses must have shape (L, 7), L >= 2; got {poses.shape}")
    if not (rate > 0.0 and command_rate > 0.0 and speed_margin >= 1.0):
        raise ValueError(f"rates must be positive and speed_margin >= 1; got {rate}, "
                         f"{command_rate}, {speed_margin}")
    q = solve_joint_path(tool_to_flange(poses, tool_in_flange), seed)
    s = np.arange(len(poses)) / rate
    channels = np.hstack([q, poses[:, :3], s[:, None]])  # joints, tool position, own time
    path = toppra.SplineInterpolator(s, channels)
    speed = np.concatenate([MAX_JOINT_SPEED / speed_margin, np.full(3, _UNBOUNDED), [1.0]])
    acceleration = np.concatenate([np.asarray(joint_acceleration, dtype=np.float64),
                                   np.full(3, float(carry_acceleration)), [_UNBOUNDED]])
    constraints = [toppra.constraint.JointVelocityConstraint(np.stack([-speed, speed], 1)),
                   toppra.constraint.JointAccelerationConstraint(
                       np.stack([-acceleration, acceleration], 1))]
    grid = np.linspace(0.0, s[-1], _GRID_PER_SAMPLE * (len(poses) - 1) + 1)
    instance = toppra.algorithm.TOPPRA(constraints, path, gridpoints=grid,
                                       parametrizer="ParametrizeConstAccel")
    timed = instance.compute_trajectory(0.0, 0.0)
    if timed is None:
        raise RetimingError(f"TOPP-RA found no timing of the {len(poses)}-sample tool path "
                            "under the joint speed and acceleration bounds")
    duration = float(timed.duration)
    count = int(np.ceil(duration * command_rate - 1e-9)) + 1
    times = np.arange(count) / command_rate
    at = np.minimum(times, duration)
    joints, velocities = timed(at)[:, :6], timed(at, 1)[:, :6]
    velocities[-1] = 0.0
    return JointTrajectory(times=times, q=joints, qd=velocities)
