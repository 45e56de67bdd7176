"""Segment, assign, DMP (what a multi-step user builds, after Niekum et al. 2012): cut the
demonstrations into segments, give each kind of segment the frame in which its end points
vary least, and reproduce the nearest demonstration's sequence of segments with one
Cartesian DMP per segment (``movement-primitives``), each moved with its frame and started
where the previous one ended. The oracle variant cuts on the ground-truth labels: the
ceiling of this family.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from movement_primitives.dmp import CartesianDMP
from scipy.spatial.transform import Rotation

from baselines.frames import (
    END,
    START,
    continuous_quaternions,
    environment_frames,
    in_hemisphere,
    object_names,
)
from baselines.interface import Generation, Objects
from baselines.nearest import nearest_index
from baselines.segmentation import Run, hmm_segmentation, label_segmentation
from deduction import BACKGROUND, Demonstration

DELICATE_SPREAD = 0.02  # m: RMS spread of a segment kind's start and end points in its
# object's frame below which it acts on that object (the deduction's pours vary ~1 cm)
DMP_WEIGHTS = 20  # basis functions per dimension (10, the library's default, lost the
# shape of 4 s coffee segments: measured here)
DMP_SUBSTEPS = 10  # integration steps per sample: at the sample period itself the DMP of a
# 0.4 s segment diverged (measured here)
DMP_REGULARIZATION = 1e-8  # ridge term of the weights' fit: without it a segment of as many
# samples as weights (20) is fitted exactly and its DMP ran off to tens of metres (9 of 296
# lab training segments, max 58 m off its own demonstration); with it the worst is 6 cm, the
# median 3.6 mm as before; 1e-4 blurs short segments, 1e-2 all (measured on the training
# segments of three pouring splits and one coffee split)


@dataclass(frozen=True, eq=False)
class SegmentModel:
    """Training demonstrations, their segments, a frame per segment kind.

    Attributes
    ----------
    demos : tuple of Demonstration
    runs : tuple (per demonstration) of tuple of (start, end, key)
    frames : dict of key to frame name (object, background, start or end)
    delicate : frozenset of str
        Keys whose segments act on their frame's object.
    bic : dict of int to float
        The HMM's BIC per number of states (empty for the oracle).
    """

    demos: tuple[Demonstration, ...]
    runs: tuple[tuple[Run, ...], ...]
    frames: dict[str, str]
    delicate: frozenset[str]
    bic: dict[int, float]


def _spread(points: np.ndarray) -> float:
    """RMS distance of points (n, 3) from their mean, m."""
    return float(np.sqrt(np.mean(np.sum((points - points.mean(axis=0)) ** 2, axis=1))))


def assign_frames(demos: Sequence[Demonstration], runs: Sequence[Sequence[Run]],
                  names: Sequence[str]) -> tuple[dict[str, str], frozenset[str]]:
    """Per key, the frame where its instances' end points vary least (a key seen once: the
    frame whose origin is nearest its end point), and the keys that are delicate."""
    candidates = (*names, START, END)
    ends: dict[str, list[np.ndarray]] = {}
    starts: dict[str, list[np.ndarray]] = {}
    for demo, demo_runs in zip(demos, runs, strict=True):
        frames = environment_frames(demo.objects, candidates, demo.poses[0], demo.poses[-1])
        for first, last, key in demo_runs:
            ends.setdefault(key, []).append(np.array([f.to_local(demo.poses[last][None])[0, :3]
                                                      for f in frames]))
            starts.setdefault(key, []).append(
                np.array([f.to_local(demo.poses[first][None])[0, :3] for f in frames]))
    chosen, delicate = {}, set()
    for key, points in ends.items():
        stacked = np.array(points)  # (instances, frames, 3)
        if len(stacked) < 2:
            index = int(np.argmin(np.linalg.norm(stacked[0], axis=1)))
        else:
            index = int(np.argmin([_spread(stacked[:, j]) for j in range(len(candidates))]))
        chosen[key] = candidates[index]
        if len(stacked) >= 2 and candidates[index] not in (START, END):
            begun = np.array(starts[key])[:, index]
            if max(_spread(stacked[:, index]), _spread(begun)) < DELICATE_SPREAD:
                delicate.add(key)
    return chosen, frozenset(delicate)


def _start_velocity(piece: np.ndarray, rate: float) -> np.ndarray:
    """Linear (m/s) and angular (rad/s, world axes) velocity at a piece's first sample."""
    turn = (Rotation.from_quat(piece[1, 3:], scalar_first=True)
            * Rotation.from_quat(piece[0, 3:], scalar_first=True).inv())
    return np.r_[(piece[1, :3] - piece[0, :3]) * rate, turn.as_rotvec() * rate]


def _dmp_piece(piece: np.ndarray, start: np.ndarray, rate: float) -> np.ndarray:
    """A Cartesian DMP imitating ``piece`` (n, 7), run from ``start`` (with the piece's own
    start velocity) to the piece's last pose; shape (n, 7)."""
    samples = len(piece)
    if samples < 3:
        return np.vstack([start, piece[1:]]) if samples == 2 else start[None]
    times = np.arange(samples) / rate
    dmp = CartesianDMP(execution_time=float(times[-1]), dt=1.0 / (rate * DMP_SUBSTEPS),
                       n_weights_per_dim=DMP_WEIGHTS)
    dmp.imitate(times, piece, regularization_coefficient=DMP_REGULARIZATION)
    dmp.configure(start_y=in_hemisphere(start, piece[0, 3:]), goal_y=piece[-1],
                  start_yd=_start_velocity(piece, rate))
    _, poses = dmp.open_loop()
    poses = poses[::DMP_SUBSTEPS]
    if len(poses) < samples:
        poses = np.vstack([poses, np.repeat(poses[-1:], samples - len(poses), axis=0)])
    return poses[:samples]


def reproduce(model: SegmentModel, objects: Objects, start: np.ndarray, end: np.ndarray
              ) -> Generation:
    """The nearest demonstration's segments, each moved with its frame, one DMP each."""
    index = nearest_index(model.demos, objects)
    demo, runs = model.demos[index], model.runs[index]
    names = sorted(set(model.frames.values()))
    old = {f.name: f for f in environment_frames(demo.objects, names, demo.poses[0],
                                                 demo.poses[-1])}
    new = {f.name: f for f in environment_frames(objects, names, start, end)}
    poses = continuous_quaternions(demo.poses, np.asarray(start)[3:])
    out = np.empty((demo.length, 7))
    current = in_hemisphere(np.asarray(start, dtype=np.float64), poses[0, 3:])
    delicate, events = [], []
    for first, last, key in runs:
        frame = model.frames[key]
        begin = first - 1 if first > 0 else first
        piece = continuous_quaternions(new[frame].to_global(old[frame].to_local(
            poses[begin : last + 1])), current[3:])
        generated = _dmp_piece(piece, current, demo.rate)
        out[first : last + 1] = generated[first - begin :]
        current = out[last]
        if key in model.delicate:
            delicate.append((first, last))
            events.append((first, last, frame))
    return Generation(out, demo.rate, delicate=tuple(delicate), events=tuple(events),
                      source=index)


@dataclass(frozen=True)
class SegmentDMPMethod:
    """HMM segments, frames by least end-point variance, a DMP per segment.

    Parameters
    ----------
    states : tuple of int
        Numbers of HMM states tried; the lowest BIC on the training data wins.
    min_duration : float
        Shortest segment, s (shorter runs join their neighbour; the deduction's 0.3 s).
    seed : int
        The HMM's initialisation.
    """

    name: str = "segment-dmp"
    states: tuple[int, ...] = (4, 6, 8, 10, 13, 16)
    min_duration: float = 0.3
    seed: int = 0

    def fit(self, demos: Sequence[Demonstration]) -> SegmentModel:
        demos = tuple(demos)
        names = (*object_names(demos), BACKGROUND)
        min_samples = max(1, int(round(self.min_duration * demos[0].rate)))
        runs, scores = hmm_segmentation(demos, names, self.states, min_samples, self.seed)
        frames, delicate = assign_frames(demos, runs, names)
        return SegmentModel(demos, tuple(tuple(r) for r in runs), frames, delicate, scores)

    def generate(self, model: SegmentModel, objects: Objects, start: np.ndarray,
                 end: np.ndarray) -> Generation:
        return reproduce(model, objects, start, end)


@dataclass(frozen=True)
class OracleSegmentDMPMethod:
    """The same on the ground-truth segments (labels): the ceiling of the family."""

    name: str = "segment-dmp-oracle"

    def fit(self, demos: Sequence[Demonstration]) -> SegmentModel:
        demos = tuple(demos)
        names = (*object_names(demos), BACKGROUND)
        runs = [label_segmentation(d) for d in demos]
        frames, _ = assign_frames(demos, runs, names)
        delicate = frozenset(key for r in runs for _, _, key in r if not key.startswith("move"))
        return SegmentModel(demos, tuple(tuple(r) for r in runs), frames, delicate, {})

    def generate(self, model: SegmentModel, objects: Objects, start: np.ndarray,
                 end: np.ndarray) -> Generation:
        return reproduce(model, objects, start, end)
