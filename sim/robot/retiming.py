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
  the time it took where the arm can follow it; and, with ``slow_tilt``, ``ds/dt <= 1 /
  slow_pace`` wherever the tool is tipped further than ``slow_tilt`` (a pour: the simulated
  granules need more time to flow out and land than the people's own pace gives them, see
  :data:`POUR_PACE`), and there its tilt turns at most ``tip_speed`` (:data:`TIP_SPEED`: a
  vessel tipped back fast flings the stream still at its lip past the target).

The commands are the spline sampled at ``command_rate`` along ``s(t)``, velocities included;
the trajectory starts and ends at rest. A trajectory whose own timing already keeps every
bound is commanded at that timing (``s = t``), unchanged.
"""

from __future__ import annotations

import logging

import numpy as np

from sim.poses import tilt_angle
from sim.robot.grasps import tool_to_flange
from sim.robot.joint_trajectory import JointTrajectory, solve_joint_path
from sim.robot.resampling import COMMAND_RATE
from sim.robot.rv2a import HOME, MAX_JOINT_SPEED

RAMP_TIME = 0.25  # s to reach a joint's Table 4.2 speed from rest: Table 4.2 gives no
# acceleration; an industrial arm's servo reaches its speed in roughly 0.2-0.3 s (an
# estimate, not a datasheet figure); 0.25 s gives
MAX_JOINT_ACCELERATION = MAX_JOINT_SPEED / RAMP_TIME  # rad/s^2: 10.5 10.5 12.6 16.8 12.6 23.0
MAX_JOINT_ACCELERATION.flags.writeable = False
CARRY_ACCELERATION = 5.0  # m/s^2 per axis of the tool position: half of gravity, so a carried
# load never weighs less than half (a vertical stop of more than g throws granules out of A:
# 57 left it at 2 deg tilt when a lift-off stopped at 10 m/s^2, docs/robot.md) and the load's
# apparent vertical tilts at most atan(0.5) = 27 deg sideways
POUR_TILT = np.radians(90.0)  # rad: vessel A tipped further than this is pouring or about to.
# Granules leave it from about 99 deg (the 10th percentile of the exit tilt in successful robot
# runs of robot-success); the 9 deg below cover the approach and the tip-back. 90 against the
# former 75, 10 new environments of every pouring setting (tests/benchmarks/robot_generated.py
# --slow-tilt, lab and tidy people): the people's own 119/120 against 116/120, the generated
# 120/120 both, pouring executions 8-17 % shorter (medians), lab 2-cup same's V* (three pours
# where the people there pour twice) at most 1.48x the person's over 20 environments (1.61x)
SPOON_EMPTY_TILT = np.radians(75.0)  # rad: the spoon tipped further is emptying into cup B
# (its scoops tip it to about 47 deg, its stir to 60, its empties to 100-128). Its last grains
# leave during the tip-back, down to about 88 deg: with the slow region from 90 deg a tidy
# person's spoon (coffee-2, new environment 1) tipped back from 96 to 45 deg in 0.4 s and kept 3
# of D's 5 grains (tests/benchmarks/robot_carry_trace.py coffee-2 --person --slow-tilt 90);
# from 75 all 5 fell into B
POUR_PACE = 4.0  # a pour runs at most 1/4 of the person's pace: the pace at which the people's
# outflow curve was measured (sim.demonstrators.pouring._OUTFLOW, a replay 4x slower), so a
# person's pour k of n shares A as they meant it. 1/4 against 1/4.5 (lab people, 4 new
# environments each of 2-cup same, 3-cup arbitrary and both 4-cup orders): the people's own
# 16/16 against 15/16, the generated 15/16 both, executions 5-10 % shorter. Measured before
# (docs/robot.md): at
# their own pace the people's pours do not deliver (tidy pour-2-same: B got 11 of 150 in a
# 0.2 s hold at 100 deg, C's stream swept past C, 48 spilled); at 1/3 a lab V*'s emptying pour
# to 127 deg spilled 10-11 (limit 7); each pour retimed uniformly at its joints' own pace, or
# all pours at the fastest one's, failed the tidy people's pour-2-same (0/3, spilled 8-20)
TIP_SPEED = 1.5  # rad/s (86 deg/s), the fastest the tool turns past its slow tilt (POUR_TILT,
# SPOON_EMPTY_TILT for the spoon). Vessel A tipped back at 170 deg/s (a lab V*'s own pace
# over 4): the stream still leaving its lip was flung past the target (pour-3-same lab, new
# environment 5: 8 spilled beyond B and on its rim, all left A at 82-91 deg during the
# tip-back; the person there tipped back at about 75 deg/s); at 1.5 rad/s the generated 20/20
# (spilled 1-6) against 15/20 (3-9), the people's own 20/20 against 19/20, executions at most
# 1.14x the person's (20 new environments)
SPEED_MARGIN = 1.1  # commanded joint speeds end 10 % below Table 4.2 (servo lag)
_UNBOUNDED = 1e6  # a bound that never binds (units of the channel)
_GRID_PER_SAMPLE = 2  # TOPP-RA grid points per sample of the tool trajectory
_OWN_TIME, _TILT = -2, -1  # the path's channels after the joints and the tool position


def _paced_samples(tilt: np.ndarray, slow_tilt: float | None) -> np.ndarray:
    """Per sample of ``tilt`` (rad, shape (L,)): tipped further than ``slow_tilt``, or next to
    such a sample."""
    if slow_tilt is None:
        return np.zeros(len(tilt), dtype=bool)
    tilted = tilt > slow_tilt
    near = tilted.copy()
    near[1:] |= tilted[:-1]
    near[:-1] |= tilted[1:]
    return near


def _fits_as_it_is(path: object, grid: np.ndarray, speed: np.ndarray,
                   acceleration: np.ndarray) -> bool:
    """Whether the spline at its own timing (``s = t``) keeps every channel within its speed
    and acceleration bounds at the grid points."""
    return bool(np.all(np.abs(path(grid, 1)) <= speed * (1.0 + 1e-9))  # s' = 1 up to rounding
                and np.all(np.abs(path(grid, 2)) <= acceleration))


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
    slow_tilt: float | None = None,
    slow_pace: float = POUR_PACE,
    tip_speed: float = TIP_SPEED,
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
    slow_tilt : float, optional
        Tilt (rad, the tool's +z from world +z) beyond which the path runs at most
        ``1 / slow_pace`` of its own pace (within a sample of such a pose); None: nowhere.
    slow_pace : float
        The slow-down there, >= 1.
    tip_speed : float
        The fastest the tilt changes there, rad/s.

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

    logging.getLogger("toppra").setLevel(logging.WARNING)  # its INFO lines would reach stdout

    poses = np.asarray(tool_poses, dtype=np.float64)
    if poses.ndim != 2 or poses.shape[1] != 7 or len(poses) < 2:
        raise ValueError(f"tool poses must have shape (L, 7), L >= 2; got {poses.shape}")
    if not (rate > 0.0 and command_rate > 0.0 and speed_margin >= 1.0 and slow_pace >= 1.0
            and tip_speed > 0.0):
        raise ValueError(f"rates and tip_speed must be positive, speed_margin and slow_pace "
                         f">= 1; got {rate}, {command_rate}, {speed_margin}, {slow_pace}, "
                         f"{tip_speed}")
    q = solve_joint_path(tool_to_flange(poses, tool_in_flange), seed)
    s = np.arange(len(poses)) / rate
    quaternions = poses[:, 3:] / np.linalg.norm(poses[:, 3:], axis=1, keepdims=True)
    tilt = tilt_angle(quaternions)
    # channels: joints, tool position, own time, tilt
    channels = np.hstack([q, poses[:, :3], s[:, None], tilt[:, None]])
    path = toppra.SplineInterpolator(s, channels)
    speed = np.concatenate([MAX_JOINT_SPEED / speed_margin, np.full(3, _UNBOUNDED),
                            [1.0, _UNBOUNDED]])
    acceleration = np.concatenate([np.asarray(joint_acceleration, dtype=np.float64),
                                   np.full(3, float(carry_acceleration)),
                                   [_UNBOUNDED, _UNBOUNDED]])
    limits = np.stack([-speed, speed], 1)
    grid = np.linspace(0.0, s[-1], _GRID_PER_SAMPLE * (len(poses) - 1) + 1)
    paced = _paced_samples(tilt, slow_tilt) & (slow_pace > 1.0)
    if not paced.any() and _fits_as_it_is(path, grid, speed, acceleration):  # as it is
        count = int(np.floor(s[-1] * command_rate + 1e-9)) + 1
        times = np.arange(count) / command_rate
        return JointTrajectory(times=times, q=path(times)[:, :6], qd=path(times, 1)[:, :6])
    slowed = limits.copy()
    slowed[_OWN_TIME] /= slow_pace
    slowed[_TILT] = [-tip_speed, tip_speed]

    def bounds(at: float) -> np.ndarray:
        return slowed if paced[min(int(round(at * rate)), len(paced) - 1)] else limits

    velocity = (toppra.constraint.JointVelocityConstraintVarying(bounds) if paced.any()
                else toppra.constraint.JointVelocityConstraint(limits))
    constraints = [velocity, toppra.constraint.JointAccelerationConstraint(
        np.stack([-acceleration, acceleration], 1))]
    instance = toppra.algorithm.TOPPRA(constraints, path, gridpoints=grid,
                                       solver_wrapper="seidel",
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
