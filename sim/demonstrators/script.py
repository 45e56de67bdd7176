"""A demonstration as a script: the reaches a person makes, and what each part of it does.

The task modules (pouring, coffee, jam) describe one demonstration by calling
:meth:`MotionScript.reach`, :meth:`MotionScript.pause` and :meth:`MotionScript.action`; the
script turns that into a :class:`~sim.demonstrators.motion.Trajectory` and into the
ground-truth label of any instant.
"""

from __future__ import annotations

from collections.abc import Callable, Iterator
from contextlib import contextmanager

import numpy as np

from sim.demonstrators.motion import Knot, Trajectory, move_duration, movement_pace


class MotionScript:
    """Builds one demonstration's motion, movement by movement.

    Parameters
    ----------
    start : numpy.ndarray, shape (7,)
        Pose where the tool rests before it is picked up.
    rng : numpy.random.Generator
        Draws the pace of every movement.
    pace : float
        The person's overall pace this demonstration: a factor on every duration.
    reference : numpy.ndarray, shape (4,), optional
        Orientation the trajectory interpolates around (see Trajectory).
    pace_sigma : float
        Log-normal spread of each movement's own pace (``motion.movement_pace``).
    pauses : tuple of (float, (float, float))
        Probability of a pause before a movement that starts from rest, and its duration
        range (s): a person's stops anywhere, inside actions too (none by default).
    """

    def __init__(self, start: np.ndarray, rng: np.random.Generator, pace: float = 1.0,
                 reference: np.ndarray | None = None, pace_sigma: float = 0.25,
                 pauses: tuple[float, tuple[float, float]] = (0.0, (0.0, 0.0))) -> None:
        start = np.asarray(start, dtype=np.float64)
        if start.shape != (7,):
            raise ValueError(f"the start pose must have shape (7,); got {start.shape}")
        self._rng = rng
        self._pace = float(pace)
        self._reference = reference
        self._pace_sigma = float(pace_sigma)
        self._pauses = pauses
        self._knots = [Knot(0.0, start, True)]
        self._actions: list[tuple[float, float, str]] = []
        self._open: tuple[float, str] | None = None

    @property
    def pose(self) -> np.ndarray:
        """The pose the script has reached so far, shape (7,)."""
        return self._knots[-1].pose

    @property
    def time(self) -> float:
        """Seconds scripted so far."""
        return self._knots[-1].time

    def reach(self, pose: np.ndarray, duration: float, *, via: bool = False,
              paced: bool = True) -> None:
        """Move to ``pose`` in ``duration`` seconds (times a drawn pace unless ``paced=False``).

        ``via=True`` passes through the pose without stopping.
        """
        pose = np.asarray(pose, dtype=np.float64)
        if pose.shape != (7,) or not np.isfinite(pose).all():
            raise ValueError(f"reach at {self.time:.3f} s: bad pose {pose!r}")
        if duration <= 0:
            raise ValueError(f"reach at {self.time:.3f} s: duration must be positive, got "
                             f"{duration}")
        probability, (shortest, longest) = self._pauses
        if probability > 0.0 and self._knots[-1].stop and self._rng.random() < probability:
            self.pause(self._rng.uniform(shortest, longest))
        factor = self._pace * (movement_pace(self._rng, self._pace_sigma) if paced else 1.0)
        self._knots.append(Knot(self.time + duration * factor, pose, not via))

    def pause(self, duration: float) -> None:
        """Stay at the current pose for ``duration`` seconds (not paced)."""
        if duration > 0:
            self._knots.append(Knot(self.time + duration, self.pose, True))

    def hesitate(self, probability: float, duration: tuple[float, float]) -> None:
        """With ``probability``, pause for a random time within ``duration`` (s): a person's
        short stops between movements."""
        if self._rng.random() < probability:
            self.pause(self._rng.uniform(*duration))

    def carry(self, pose: np.ndarray, base: float, per_bit: float,
              pause: tuple[float, tuple[float, float]], *, via: bool = False) -> None:
        """A carrying reach to ``pose`` paced by Fitts' law (``base`` s, ``per_bit`` s/bit),
        after a :meth:`hesitate` with ``pause = (probability, (min, max) s)`` unless it only
        passes through (``via=True``)."""
        if not via:
            self.hesitate(*pause)
        self.reach(pose, move_duration(self.pose, pose, base, per_bit), via=via)

    def put_back(self, rest: np.ndarray, spread: float, lift_height: tuple[float, float],
                 above_reach: Callable[[np.ndarray], None], lower_time: float) -> None:
        """Put the tool down within ``spread`` (m) of ``rest``: reach above the place at a
        height drawn from ``lift_height`` (m) with ``above_reach``, then lower it in
        ``lower_time`` (s, paced)."""
        place = np.array(rest, dtype=np.float64)
        place[:2] += self._rng.uniform(-spread, spread, 2) / np.sqrt(2.0)
        above = place.copy()
        above[2] = self._rng.uniform(*lift_height)
        above_reach(above)
        self.reach(place, lower_time)

    @contextmanager
    def action(self, label: str) -> Iterator[None]:
        """Label everything scripted inside the ``with`` block ``label`` (e.g. "pour:B")."""
        if self._open is not None:
            raise ValueError(f"action {label!r} starts inside action {self._open[1]!r}")
        self._open = (self.time, label)
        try:
            yield
        finally:
            begin, _ = self._open
            self._open = None
        if self.time > begin:
            self._actions.append((begin, self.time, label))

    @property
    def actions(self) -> tuple[tuple[float, float, str], ...]:
        """Scripted actions in order: (begin s, end s, label)."""
        return tuple(self._actions)

    def moving_span(self) -> tuple[float, float]:
        """When the tool leaves its start pose and when it last comes to rest, seconds."""
        poses = np.array([k.pose for k in self._knots])
        moving = np.flatnonzero(np.abs(np.diff(poses, axis=0)).max(axis=1) > 0.0)
        if moving.size == 0:
            return self.time, self.time
        return self._knots[moving[0]].time, self._knots[moving[-1] + 1].time

    def trajectory(self) -> Trajectory:
        """The smooth trajectory through every scripted pose."""
        return Trajectory(self._knots, self._reference)

    def labels_at(self, times: np.ndarray) -> np.ndarray:
        """Ground-truth label at each time (s) of the motion, shape (N,) -> (N,) str."""
        times = np.asarray(times, dtype=np.float64)
        labels = np.full(times.shape, "", dtype=object)
        for begin, end, label in self._actions:
            labels[(times >= begin) & (times <= end)] = label
        return labels.astype(np.str_)
