"""Replaying the nearest training demonstration: with each labelled segment moved with its
object (the MimicGen recipe, Mandlekar et al. 2023, on ground-truth segments), and raw,
without any transform (the floor of the comparison).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from baselines.frames import environment_distance
from baselines.interface import Generation, Objects, SegmentTuple
from deduction import BACKGROUND, Demonstration
from deduction.transform import transform_by_object


def nearest_index(demos: Sequence[Demonstration], objects: Objects) -> int:
    """Index of the demonstration whose environment is closest to ``objects``."""
    distances = [environment_distance(d.objects, objects) for d in demos]
    return int(np.argmin(distances))


def labelled_segments(demo: Demonstration) -> tuple[SegmentTuple, ...]:
    """Maximal runs of one non-empty label as ``(start, end, object)``; the object is the
    label's (``"pour:B"`` -> B), ``background`` when the demonstration's environment does not
    list it (the fixed coffee jars).

    Raises
    ------
    ValueError
        The demonstration carries no labels.
    """
    if demo.labels is None:
        raise ValueError("the demonstration has no labels (ground-truth segments needed)")
    labels, runs, first = demo.labels, [], 0
    for index in range(1, demo.length + 1):
        if index == demo.length or labels[index] != labels[first]:
            if labels[first]:
                obj = str(labels[first]).partition(":")[2]
                runs.append((first, index - 1, obj if obj in demo.objects else BACKGROUND))
            first = index
    return tuple(runs)


def interpolate(start: np.ndarray, end: np.ndarray, samples: int) -> np.ndarray:
    """``samples`` poses from ``start`` to ``end`` (both included when samples >= 2): linear
    in position, slerp in orientation, shape (samples, 7)."""
    fraction = np.linspace(0.0, 1.0, samples)
    rotations = Rotation.from_quat(np.array([start[3:], end[3:]]), scalar_first=True)
    turned = Slerp([0.0, 1.0], rotations)(fraction).as_quat(scalar_first=True)
    return np.column_stack([start[:3] + fraction[:, None] * (end[:3] - start[:3]), turned])


@dataclass(frozen=True)
class MimicGenMethod:
    """The nearest demonstration, each labelled segment moved with its object; the segments
    joined by interpolation over the demonstration's own move durations."""

    name: str = "nearest-segments"

    def fit(self, demos: Sequence[Demonstration]) -> tuple[Demonstration, ...]:
        for index, demo in enumerate(demos):
            if demo.labels is None:
                raise ValueError(f"training demonstration {index} has no labels")
        return tuple(demos)

    def generate(self, model: tuple[Demonstration, ...], objects: Objects, start: np.ndarray,
                 end: np.ndarray) -> Generation:
        demo = model[nearest_index(model, objects)]
        return replay_segments(demo, labelled_segments(demo), objects, start, end)


def replay_segments(demo: Demonstration, segments: Sequence[SegmentTuple], objects: Objects,
                    start: np.ndarray, end: np.ndarray) -> Generation:
    """``demo`` with every segment moved by its object into ``objects`` (the background
    stays), joined by interpolation; from pose ``start`` to pose ``end``."""
    out = np.empty((demo.length, 7))
    previous_end, previous_pose = 0, np.asarray(start, dtype=np.float64)
    for first, last, obj in segments:
        piece = np.array(demo.poses[first : last + 1])
        if obj != BACKGROUND:
            if obj not in objects:
                raise ValueError(f"the new environment has no object {obj!r}; it has "
                                 f"{sorted(objects)}")
            piece = transform_by_object(piece, np.asarray(demo.objects[obj]),
                                        np.asarray(objects[obj], dtype=np.float64))
        out[previous_end : first + 1] = interpolate(previous_pose, piece[0],
                                                    first - previous_end + 1)
        out[first : last + 1] = piece
        previous_end, previous_pose = last, piece[-1]
    out[previous_end:] = interpolate(previous_pose, np.asarray(end, dtype=np.float64),
                                     demo.length - previous_end)
    return Generation(out, demo.rate, delicate=tuple((s, e) for s, e, _ in segments),
                      events=tuple(segments))


@dataclass(frozen=True)
class RawNearestMethod:
    """The nearest demonstration replayed exactly as recorded (the floor)."""

    name: str = "nearest-raw"

    def fit(self, demos: Sequence[Demonstration]) -> tuple[Demonstration, ...]:
        return tuple(demos)

    def generate(self, model: tuple[Demonstration, ...], objects: Objects, start: np.ndarray,
                 end: np.ndarray) -> Generation:
        demo = model[nearest_index(model, objects)]
        return Generation(np.array(demo.poses), demo.rate)
