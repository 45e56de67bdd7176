"""Human-like reaches: minimum-jerk movements through via points, and their pacing.

A movement is a list of knots (time, pose). Between two knots the pose follows a quintic
Hermite curve with zero acceleration at both ends; at a *stop* knot the velocity is zero too,
so a movement from stop to stop is exactly the minimum-jerk reach of Flash and Hogan (1985).
At a *via* knot the hand passes through without stopping, at the velocity of a parabola
through it and its neighbours. Orientation is interpolated the same way on rotation vectors
relative to one reference orientation (all the tasks' orientations lie well within 180
degrees of it), then mapped back to quaternions.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from sim.poses import conjugate, exp_map, log_map, quaternion_multiply

# Pacing (issue 3: each movement at its own pace, 0.5x to 2x the mean).
PACE_RANGE = (0.5, 2.0)  # factor on the mean duration of a movement
_PACE_SIGMA = 0.25  # log-normal spread of a movement's pace (assumption: ~25 % variation)
_FITTS_WIDTH = 0.02  # m, target tolerance of a reach in Fitts' law (assumption: ~a cup rim)
_TURN_RATE = float(np.radians(150.0))  # rad/s, mean wrist turning speed of a reach (assumption)


@dataclass(frozen=True)
class Knot:
    """A pose the hand passes through at a time.

    Attributes
    ----------
    time : float
        Seconds from the start of the demonstration.
    pose : numpy.ndarray, shape (7,)
        Tool pose ``x, y, z`` (m), ``qw, qx, qy, qz``.
    stop : bool
        Zero velocity here (the end of a reach, a pause); otherwise a via point.
    """

    time: float
    pose: np.ndarray
    stop: bool = True


class Trajectory:
    """A smooth tool-pose trajectory through knots (quintic Hermite, C2).

    Parameters
    ----------
    knots : sequence of Knot
        At least two, strictly increasing in time. The first and the last are always stops.
    reference : numpy.ndarray, shape (4,), optional
        Orientation the rotation vectors are taken relative to (default: the first knot's).
    """

    def __init__(self, knots: list[Knot], reference: np.ndarray | None = None) -> None:
        if len(knots) < 2:
            raise ValueError(f"a trajectory needs at least two knots; got {len(knots)}")
        times = np.array([k.time for k in knots], dtype=np.float64)
        steps = np.diff(times)
        if (steps <= 0).any():
            bad = int(np.flatnonzero(steps <= 0)[0]) + 1
            raise ValueError(f"knot {bad} at {times[bad]:.4f} s does not come after knot "
                             f"{bad - 1} at {times[bad - 1]:.4f} s")
        poses = np.array([k.pose for k in knots], dtype=np.float64)
        self.reference = poses[0, 3:] if reference is None else np.asarray(reference, float)
        relative = quaternion_multiply(conjugate(self.reference), poses[:, 3:])
        self.times = times
        self.values = np.concatenate([poses[:, :3], log_map(relative)], axis=1)  # (K, 6)
        stops = np.array([k.stop for k in knots])
        stops[0] = stops[-1] = True
        self.velocities = _via_velocities(times, self.values, stops)

    @property
    def duration(self) -> float:
        """Seconds from the first to the last knot."""
        return float(self.times[-1] - self.times[0])

    def values_at(self, t: np.ndarray) -> np.ndarray:
        """Positions (m) and rotation vectors (rad) at times ``t`` (s), (N,) -> (N, 6).

        Times outside the knots are held at the first or last knot.
        """
        t = np.clip(np.asarray(t, dtype=np.float64), self.times[0], self.times[-1])
        segment = np.clip(np.searchsorted(self.times, t, side="right") - 1, 0,
                          len(self.times) - 2)
        h = (self.times[segment + 1] - self.times[segment])[:, None]
        s = (t - self.times[segment])[:, None] / h
        s3, s4, s5 = s**3, s**4, s**5
        start_value = 1 - 10 * s3 + 15 * s4 - 6 * s5
        start_slope = s - 6 * s3 + 8 * s4 - 3 * s5
        end_slope = -4 * s3 + 7 * s4 - 3 * s5
        end_value = 10 * s3 - 15 * s4 + 6 * s5
        return (
            start_value * self.values[segment]
            + start_slope * h * self.velocities[segment]
            + end_slope * h * self.velocities[segment + 1]
            + end_value * self.values[segment + 1]
        )

    def poses_at(self, t: np.ndarray) -> np.ndarray:
        """Tool poses at times ``t`` (s), (N,) -> (N, 7): ``x, y, z, qw, qx, qy, qz``."""
        values = self.values_at(t)
        quaternions = quaternion_multiply(self.reference, exp_map(values[:, 3:]))
        return np.concatenate([values[:, :3], quaternions], axis=1)


def _via_velocities(times: np.ndarray, values: np.ndarray, stops: np.ndarray) -> np.ndarray:
    """Velocity at each knot: 0 at stops, the slope of the parabola through neighbours else."""
    velocities = np.zeros_like(values)
    slopes = np.diff(values, axis=0) / np.diff(times)[:, None]
    steps = np.diff(times)
    for k in np.flatnonzero(~stops):
        before, after = steps[k - 1], steps[k]
        velocities[k] = (after * slopes[k - 1] + before * slopes[k]) / (before + after)
    return velocities


def movement_pace(rng: np.random.Generator, sigma: float = _PACE_SIGMA) -> float:
    """A movement's pace factor on its mean duration: log-normal of spread ``sigma``, mean 1,
    within PACE_RANGE (1 without a draw when ``sigma`` is 0)."""
    if sigma == 0.0:
        return 1.0
    factor = rng.lognormal(-0.5 * sigma**2, sigma)
    return float(np.clip(factor, *PACE_RANGE))


def bounded_normal(rng: np.random.Generator, sigma: float, bound: float) -> float:
    """A normal deviate of spread ``sigma`` clipped to ``[-bound, bound]`` (a person's
    jitter, which stays within what they would still call the same way of doing it)."""
    return float(np.clip(rng.normal(0.0, sigma), -bound, bound))


def reach_duration(distance: float, base: float, per_bit: float) -> float:
    """Mean duration of a reach over ``distance`` (m) by Fitts' law, seconds.

    ``base + per_bit * log2(1 + distance / width)`` with a target width of 2 cm: a reach
    twice as long takes less than twice the time, as people's do.
    """
    if distance < 0:
        raise ValueError(f"a reach distance cannot be negative; got {distance} m")
    return base + per_bit * float(np.log2(1.0 + distance / _FITTS_WIDTH))


def turn_angle(start: np.ndarray, end: np.ndarray) -> float:
    """Angle (rad) of the rotation between two unit quaternions, shape (4,) each."""
    return float(2.0 * np.arccos(np.clip(abs(np.dot(start, end)), 0.0, 1.0)))


def move_duration(start: np.ndarray, end: np.ndarray, base: float, per_bit: float) -> float:
    """Mean duration (s) of a reach from pose ``start`` to ``end`` (shape (7,) each): Fitts'
    law on the distance, but never faster than the wrist turns (``_TURN_RATE``)."""
    distance = float(np.linalg.norm(np.asarray(end[:3]) - np.asarray(start[:3])))
    turning = base + turn_angle(start[3:], end[3:]) / _TURN_RATE
    return max(reach_duration(distance, base, per_bit), turning)


def path_length(positions: np.ndarray) -> float:
    """Length of a polyline of positions, shape (L, 3) in m -> m."""
    return float(np.linalg.norm(np.diff(positions, axis=0), axis=1).sum())
