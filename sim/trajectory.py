"""From a tool-pose trajectory (30 Hz, or any rate) to an RV-2A joint trajectory at 141 Hz.

The dissertation (section 4.1) resamples the generated trajectory at the robot's 7.1 ms
operation control time (about 141 Hz) and solves every command by inverse kinematics. Here:
positions are interpolated linearly and quaternions by slerp, the grasp offset turns tool
poses into flange poses, and each flange pose is solved nearest the previous solution, so the
joint path stays on one branch; joint velocities are finite differences of that path.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.kinematics import (
    HOME,
    MAX_JOINT_SPEED,
    ReachReport,
    UnreachableError,
    as_poses,
    ik_batch,
    ik_candidates,
    tool_to_flange,
)

COMMAND_RATE = 141.0  # Hz, 7.1 ms operation control time of the RV-2A, dissertation 4.1
_RETIME_ATTEMPTS = 6  # slow-down refinements before fit_speed_limits gives up


class TrajectoryUnreachableError(UnreachableError):
    """Some samples of a trajectory cannot be reached; ``report`` says which and why."""

    def __init__(self, message: str, report: ReachReport) -> None:
        super().__init__(message)
        self.report = report


@dataclass(frozen=True, eq=False)
class JointTrajectory:
    """RV-2A joint commands at a fixed rate.

    Attributes
    ----------
    times : ndarray, shape (N,)
        Command times in seconds, strictly increasing, starting at 0.
    q : ndarray, shape (N, 6)
        Joint positions J1..J6, radians.
    qd : ndarray, shape (N, 6)
        Joint velocities J1..J6, rad/s.
    """

    times: np.ndarray
    q: np.ndarray
    qd: np.ndarray

    def __post_init__(self) -> None:
        times = np.array(self.times, dtype=np.float64)
        q = np.array(self.q, dtype=np.float64)
        qd = np.array(self.qd, dtype=np.float64)
        if times.ndim != 1 or times.size < 2:
            raise ValueError(f"times must have shape (N,) with N >= 2; got {times.shape}")
        for name, array in (("q", q), ("qd", qd)):
            if array.shape != (times.size, 6):
                raise ValueError(f"{name} must have shape ({times.size}, 6); got {array.shape}")
            bad = np.flatnonzero(~np.isfinite(array).all(axis=1))
            if bad.size:
                raise ValueError(f"{name}: sample {bad[0]} is not finite: {array[bad[0]].tolist()}")
        steps = np.diff(times)
        if not np.all(steps > 0.0):
            raise ValueError(
                f"times must increase strictly; sample {int(np.argmin(steps)) + 1} does not"
            )
        for name, array in (("times", times), ("q", q), ("qd", qd)):
            array.flags.writeable = False
            object.__setattr__(self, name, array)

    @property
    def duration(self) -> float:
        """Time from the first to the last command, seconds."""
        return float(self.times[-1] - self.times[0])

    @property
    def period(self) -> float:
        """Mean command period, seconds."""
        return self.duration / (self.times.size - 1)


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


def slerp(start: np.ndarray, end: np.ndarray, fraction: np.ndarray) -> np.ndarray:
    """Spherical linear interpolation of unit quaternions, along the shorter arc.

    Parameters
    ----------
    start, end : ndarray, shape (N, 4)
        Unit quaternions (w, x, y, z).
    fraction : ndarray, shape (N,)
        Interpolation parameter, 0 gives ``start`` and 1 gives ``end``.

    Returns
    -------
    ndarray, shape (N, 4)
        Unit quaternions, in the hemisphere of ``start``.
    """
    dot = np.sum(start * end, axis=1)
    end = np.where(dot[:, None] < 0.0, -end, end)
    dot = np.abs(dot)
    angle = np.arccos(np.clip(dot, -1.0, 1.0))
    sin_angle = np.sin(angle)
    near = sin_angle < 1e-9
    safe = np.where(near, 1.0, sin_angle)
    w_start = np.where(near, 1.0 - fraction, np.sin((1.0 - fraction) * angle) / safe)
    w_end = np.where(near, fraction, np.sin(fraction * angle) / safe)
    result = w_start[:, None] * start + w_end[:, None] * end
    return result / np.linalg.norm(result, axis=1, keepdims=True)


def resample_poses(
    poses: np.ndarray, rate: float, command_rate: float = COMMAND_RATE
) -> tuple[np.ndarray, np.ndarray]:
    """Resample a pose trajectory at ``command_rate``.

    Parameters
    ----------
    poses : array_like, shape (L, 7)
        Poses ``x, y, z, qw, qx, qy, qz`` (metres, unit quaternions) sampled at ``rate``.
    rate : float
        Sampling rate of ``poses``, Hz.
    command_rate : float
        Output rate, Hz.

    Returns
    -------
    times : ndarray, shape (N,)
        ``k / command_rate`` for every ``k`` with ``k / command_rate <= (L - 1) / rate``
        (the last output sample lies at most one command period before the last input).
    resampled : ndarray, shape (N, 7)
        Positions interpolated linearly, quaternions by slerp between neighbouring samples.
    """
    poses = as_poses(poses, "tool poses")
    if poses.ndim != 2 or len(poses) < 2:
        raise ValueError(f"tool poses need at least 2 samples; got shape {np.shape(poses)}")
    if not (rate > 0.0 and command_rate > 0.0):
        raise ValueError(f"rates must be positive; got rate={rate}, command_rate={command_rate}")
    duration = (len(poses) - 1) / rate
    count = int(np.floor(duration * command_rate + 1e-9)) + 1
    times = np.arange(count) / command_rate
    position_in_source = np.minimum(times * rate, len(poses) - 1)
    index = np.minimum(np.floor(position_in_source).astype(int), len(poses) - 2)
    fraction = position_in_source - index
    start, end = poses[index], poses[index + 1]
    positions = start[:, :3] + fraction[:, None] * (end[:, :3] - start[:, :3])
    quaternions = slerp(start[:, 3:], end[:, 3:], fraction)
    return times, np.concatenate([positions, quaternions], axis=1)


def solve_joint_path(flanges: np.ndarray, seed: np.ndarray = HOME) -> np.ndarray:
    """Joint angles for a sequence of flange poses, along the smoothest chain of IK solutions.

    Among the up to 8 solutions of every pose, picks the sequence minimising
    ``|q[0] - seed|^2 + sum_k |q[k] - q[k-1]|^2`` (dynamic programming over the candidates), so
    the path stays on one branch where one branch can do the whole trajectory, and takes the
    other J6 turn early rather than jump at the J6 limit. At a singular pose the free angle is
    taken from the sample before.

    Parameters
    ----------
    flanges : ndarray, shape (N, 4, 4)
        Homogeneous flange transforms in the world frame (metres).
    seed : array_like, shape (6,)
        Configuration the path should start near, radians.

    Returns
    -------
    ndarray, shape (N, 6)
        Joint angles, radians, inside the Table 4.2 limits.

    Raises
    ------
    TrajectoryUnreachableError
        When any sample has no solution; its ``report`` lists every failing sample.
    """
    seed = np.asarray(seed, dtype=np.float64)
    if seed.shape != (6,):
        raise ValueError(f"seed must have shape (6,); got {seed.shape}")
    batch = ik_batch(flanges, seed)
    if not batch.valid.any(axis=1).all():
        report = ReachReport(reachable=batch.valid.any(axis=1), reasons=batch.reasons)
        raise TrajectoryUnreachableError(f"tool trajectory: {report.summary()}", report)
    candidates = batch.q  # (N, 8, 6)
    cost = np.where(batch.valid[0], np.sum((candidates[0] - seed) ** 2, axis=1), np.inf)
    came_from = np.zeros((len(flanges), candidates.shape[1]), dtype=int)
    for index in range(1, len(flanges)):
        steps = candidates[index][None, :, :] - candidates[index - 1][:, None, :]  # (from, to, 6)
        total = cost[:, None] + np.einsum("ftj,ftj->ft", steps, steps)
        came_from[index] = np.argmin(total, axis=0)
        cost = np.where(
            batch.valid[index], total[came_from[index], np.arange(total.shape[1])], np.inf
        )
    path = np.empty((len(flanges), 6))
    choice = int(np.argmin(cost))
    for index in range(len(flanges) - 1, -1, -1):
        path[index] = candidates[index, choice]
        choice = came_from[index, choice]
    for index in np.flatnonzero(batch.singular):  # re-seed the free angle from the sample before
        previous = path[index - 1] if index > 0 else seed
        solutions = np.array(ik_candidates(flanges[index], previous)[0])
        path[index] = solutions[int(np.argmin(np.sum((solutions - previous) ** 2, axis=1)))]
    return path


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
        Grasp offset: pose of the tool frame in the flange frame (``sim/tools.py``).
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
