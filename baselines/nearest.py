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


def bridge(move: np.ndarray, start: np.ndarray, end: np.ndarray) -> np.ndarray:
    """The recorded ``move`` (n, 7) bent to run from pose ``start`` to pose ``end``: each
    sample shifted and turned by the blend of the corrections its two ends need (linear in
    position, slerp in rotation, weight growing linearly along the move). Unchanged when the
    ends already agree, so a demonstration replays exactly in its own environment."""
    weight = np.linspace(0.0, 1.0, len(move))
    rotations = Rotation.from_quat(move[:, 3:], scalar_first=True)
    first = Rotation.from_quat(start[3:], scalar_first=True) * rotations[0].inv()
    last = Rotation.from_quat(end[3:], scalar_first=True) * rotations[-1].inv()
    turns = Slerp([0.0, 1.0], Rotation.concatenate([first, last]))(weight)
    shift = ((1.0 - weight)[:, None] * (start[:3] - move[0, :3])
             + weight[:, None] * (end[:3] - move[-1, :3]))
    out = np.column_stack([move[:, :3] + shift, (turns * rotations).as_quat(scalar_first=True)])
    out[0], out[-1] = start, end
    return out


@dataclass(frozen=True)
class MimicGenMethod:
    """The nearest demonstration, each labelled segment moved with its object; the segments
    joined by the demonstration's own moves, bent to meet them (MimicGen interpolates
    instead; bending keeps the person's path shape and timing, and replays a demonstration
    exactly in its own environment)."""

    name: str = "nearest-segments"

    def fit(self, demos: Sequence[Demonstration]) -> tuple[Demonstration, ...]:
        for index, demo in enumerate(demos):
            if demo.labels is None:
                raise ValueError(f"training demonstration {index} has no labels")
        return tuple(demos)

    def generate(self, model: tuple[Demonstration, ...], objects: Objects, start: np.ndarray,
                 end: np.ndarray) -> Generation:
        index = nearest_index(model, objects)
        demo = model[index]
        return replay_segments(demo, labelled_segments(demo), objects, start, end,
                               source=index)


def replay_segments(demo: Demonstration, segments: Sequence[SegmentTuple], objects: Objects,
                    start: np.ndarray, end: np.ndarray, source: int | None = None
                    ) -> Generation:
    """``demo`` with every segment moved by its object into ``objects`` (the background
    stays), joined by the recorded moves bent to meet them (:func:`bridge`); from pose
    ``start`` to pose ``end``."""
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
        out[previous_end : first + 1] = bridge(demo.poses[previous_end : first + 1],
                                               previous_pose, piece[0])
        out[first : last + 1] = piece
        previous_end, previous_pose = last, piece[-1]
    out[previous_end:] = bridge(demo.poses[previous_end:], previous_pose,
                                np.asarray(end, dtype=np.float64))
    return Generation(out, demo.rate, delicate=tuple((s, e) for s, e, _ in segments),
                      events=tuple(segments), source=source)


@dataclass(frozen=True)
class RawNearestMethod:
    """The nearest demonstration replayed exactly as recorded (the floor)."""

    name: str = "nearest-raw"

    def fit(self, demos: Sequence[Demonstration]) -> tuple[Demonstration, ...]:
        return tuple(demos)

    def generate(self, model: tuple[Demonstration, ...], objects: Objects, start: np.ndarray,
                 end: np.ndarray) -> Generation:
        index = nearest_index(model, objects)
        return Generation(np.array(model[index].poses), model[index].rate, source=index)
