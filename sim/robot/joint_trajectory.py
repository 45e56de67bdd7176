"""RV-2A joint trajectories, and the joint path that follows a sequence of flange poses.

A :class:`JointTrajectory` holds joint commands at a fixed rate (141 Hz from
``sim.robot.trajectory``). :func:`solve_joint_path` solves every flange pose by inverse kinematics
and chains the candidates with the smallest joint steps from the seed on, so the joint path
stays on one branch where one branch can do the whole trajectory; unreachable samples raise a
:class:`TrajectoryUnreachableError` whose report lists every one of them.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.robot.inverse_kinematics import UnreachableError, ik_batch, ik_candidates
from sim.robot.kinematics import ReachReport
from sim.robot.rv2a import HOME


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
