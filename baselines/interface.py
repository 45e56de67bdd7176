"""The one interface every method of the comparison satisfies, ``deduction`` included.

A method is fitted on training demonstrations once and then generates a tool trajectory for
a new environment, from a given start pose to a given end pose. Methods that know which of
their samples act on an object also return those ranges (``delicate``, which the robot's
move lift keeps untouched) and the objects they act on (``events``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any, Protocol, runtime_checkable

import numpy as np

from deduction import Demonstration

Objects = Mapping[str, Sequence[float]]
SegmentTuple = tuple[int, int, str]


@dataclass(frozen=True, eq=False)
class Generation:
    """A generated trajectory and what the method knows of it.

    Attributes
    ----------
    poses : ndarray, shape (L, 7)
        Tool poses ``x, y, z`` (m), ``qw, qx, qy, qz`` (unit), at ``rate``.
    rate : float
        Sampling rate, Hz.
    delicate : tuple of (start, end) or None
        Inclusive sample ranges that act on an object (None: the method has no such notion).
    on_background : tuple of (start, end)
        Those of ``delicate`` on the background (the world frame), which the robot's
        clearance lifts over a movable prop they run into (``sim.world.clearance``).
    events : tuple of (start, end, object) or None
        The objects the method believes it acts on, in order (None: it names none).
    source : int or None
        Index of the training demonstration whose timeline the trajectory follows (the
        deduction's V*, the nearest demonstration), so an evaluation can read that
        demonstration's ground-truth labels beside the events; None when there is none.
    """

    poses: np.ndarray
    rate: float
    delicate: tuple[tuple[int, int], ...] | None = None
    on_background: tuple[tuple[int, int], ...] = ()
    events: tuple[SegmentTuple, ...] | None = None
    source: int | None = None

    def __post_init__(self) -> None:
        poses = np.asarray(self.poses, dtype=np.float64)
        if poses.ndim != 2 or poses.shape[1] != 7 or len(poses) < 2:
            raise ValueError(f"a generation needs poses of shape (L >= 2, 7); got {poses.shape}")
        if not np.isfinite(poses).all():
            raise ValueError("a generation has non-finite poses")
        poses = poses.copy()
        poses[:, 3:] /= np.linalg.norm(poses[:, 3:], axis=1, keepdims=True)
        object.__setattr__(self, "poses", poses)


@runtime_checkable
class Method(Protocol):
    """Fitted on training demonstrations, generates for a new environment."""

    name: str

    def fit(self, demos: Sequence[Demonstration]) -> Any:
        """A fitted model (any picklable value) from labelled or unlabelled demonstrations."""
        ...

    def generate(self, model: Any, objects: Objects, start: np.ndarray,
                 end: np.ndarray) -> Generation:
        """The trajectory for environment ``objects`` from pose ``start`` to pose ``end``
        (both shape (7,))."""
        ...


@dataclass(frozen=True)
class DeductionMethod:
    """The dissertation's method behind the shared interface (a thin adapter); generated with
    ``joins`` (``deduction.generate``; docs/method.md, deviation 11), the robot's default."""

    name: str = "deduction"
    min_duration: float = 0.3  # s, deduction.deduce's default (docs/method.md)
    joins: str = "own"

    def fit(self, demos: Sequence[Demonstration]) -> Any:
        from deduction import deduce

        return deduce(list(demos), min_duration=self.min_duration)

    def generate(self, model: Any, objects: Objects, start: np.ndarray,
                 end: np.ndarray) -> Generation:
        from deduction import ordered_trajectory

        done = ordered_trajectory(model, dict(objects), start, end, joins=self.joins)
        return Generation(
            done.poses, model.validating.rate,
            delicate=done.delicate, on_background=done.on_background,
            events=tuple((int(e.start), int(e.end), str(e.obj)) for e in model.events),
            source=int(model.validating_index))
