"""Checks across demonstrations and the preprocessing of docs/method.md.

Quaternion continuity, the common position scale ``σ``, the background object and the
shortest delicate motion ``m``. The search works in *scaled* coordinates: tool and object
positions minus the mean tool position, divided by ``σ``; quaternions unchanged. Errors are
translation invariant (the Hermite weights of the two end poses add up to one), so removing the
mean changes no error and keeps the numbers near 1.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from deduction.demonstration import BACKGROUND, Demonstration, DemonstrationError
from deduction.magnitudes import absurd_demonstration

MIN_DEMONSTRATIONS = 2  # docs/method.md: every demonstration validates against the others
MIN_SAMPLES_FLOOR = 1  # a one-sample delicate motion has zero start and end velocity


def continuous_quaternions(quaternions: np.ndarray) -> np.ndarray:
    """Flip ``q[t]`` whenever ``q[t]·q[t-1] < 0`` (after the earlier flips), shape (L, 4)."""
    result = np.array(quaternions, dtype=np.float64, copy=True)
    for t in range(1, len(result)):
        if float(result[t] @ result[t - 1]) < 0.0:
            result[t] = -result[t]
    return result


@dataclass(frozen=True, eq=False)
class Prepared:
    """Demonstrations ready for the search.

    Attributes
    ----------
    names : tuple of str, length S
        Object names in index order (the background last when it was appended).
    poses : tuple of ndarray, each (L_r, 7)
        Tool poses in metres with continuous quaternions, all in demonstration 0's hemisphere.
    objects : ndarray, shape (R, S, 4)
        Object poses per demonstration, metres and radians.
    scaled_poses : tuple of ndarray, each (L_r, 7)
        ``poses`` with positions ``(p - centre) / sigma``.
    scaled_objects : ndarray, shape (R, S, 4)
        ``objects`` with positions ``(o - centre) / sigma``; yaw unchanged.
    centre : ndarray, shape (3,)
        Mean tool position over all samples, metres.
    sigma : float
        Position scale of docs/method.md, metres.
    min_samples : int
        ``m``, samples in the shortest delicate motion.
    rate : float
        Sampling rate in Hz.
    """

    names: tuple[str, ...]
    poses: tuple[np.ndarray, ...]
    objects: np.ndarray
    scaled_poses: tuple[np.ndarray, ...]
    scaled_objects: np.ndarray
    centre: np.ndarray
    sigma: float
    min_samples: int
    rate: float


def min_samples_for(min_duration: float, rate: float) -> int:
    """``m = ceil(min_duration · rate - 1e-9)``: the 1e-9 absorbs float noise (0.3 · 10 > 3)."""
    if not math.isfinite(min_duration) or min_duration <= 0:
        raise ValueError(f"min_duration must be a positive number of seconds; got {min_duration}")
    m = math.ceil(min_duration * rate - 1e-9)
    if m < MIN_SAMPLES_FLOOR:
        raise ValueError(
            f"min_duration {min_duration} s at {rate} Hz gives m = {m} samples; delicate motions "
            f"need at least {MIN_SAMPLES_FLOOR}"
        )
    return m


def check_demonstrations(demonstrations: Sequence[Demonstration], min_samples: int) -> None:
    """Refuse a set of demonstrations that cannot be deduced from together."""
    if len(demonstrations) < MIN_DEMONSTRATIONS:
        raise DemonstrationError(
            f"need at least {MIN_DEMONSTRATIONS} demonstrations; got {len(demonstrations)}"
        )
    for index, demo in enumerate(demonstrations):
        if not isinstance(demo, Demonstration):
            raise DemonstrationError(
                f"demonstration {index} is a {type(demo).__name__}, not a deduction.Demonstration"
            )
    first = demonstrations[0]
    for index, demo in enumerate(demonstrations):
        if demo.rate != first.rate:
            raise DemonstrationError(
                f"demonstration {index} is sampled at {demo.rate} Hz, demonstration 0 at "
                f"{first.rate} Hz; all must share one rate"
            )
        if set(demo.object_names) != set(first.object_names):
            missing = sorted(set(first.object_names) - set(demo.object_names))
            extra = sorted(set(demo.object_names) - set(first.object_names))
            raise DemonstrationError(
                f"demonstration {index} has objects {list(demo.object_names)}, demonstration 0 "
                f"{list(first.object_names)} (missing {missing}, unexpected {extra})"
            )
        if demo.length < min_samples:
            raise DemonstrationError(
                f"demonstration {index} has {demo.length} samples, fewer than the shortest "
                f"delicate motion m = {min_samples}"
            )
        absurd = absurd_demonstration(demo)
        if absurd:
            raise DemonstrationError(f"demonstration {index}: {absurd}")


def object_names_with_background(names: tuple[str, ...], background: bool) -> tuple[str, ...]:
    """Append the background object unless asked not to or already present."""
    if background and BACKGROUND not in names:
        return (*names, BACKGROUND)
    return names


def prepare(
    demonstrations: Sequence[Demonstration], min_duration: float, background: bool
) -> Prepared:
    """Check, then preprocess as docs/method.md: continuity, hemisphere, background, scale."""
    if len(demonstrations) == 0:
        raise DemonstrationError(f"need at least {MIN_DEMONSTRATIONS} demonstrations; got 0")
    rate = demonstrations[0].rate
    min_samples = min_samples_for(min_duration, rate)
    check_demonstrations(demonstrations, min_samples)
    names = object_names_with_background(demonstrations[0].object_names, background)
    objects = np.zeros((len(demonstrations), len(names), 4))
    for r, demo in enumerate(demonstrations):
        for s, name in enumerate(names):
            if name in demo.objects:
                objects[r, s] = demo.objects[name]
    poses = []
    for demo in demonstrations:
        pose = np.array(demo.poses)
        pose[:, 3:] = continuous_quaternions(pose[:, 3:])
        poses.append(pose)
    reference = poses[0][0, 3:]
    for pose in poses[1:]:
        if float(pose[0, 3:] @ reference) < 0.0:
            pose[:, 3:] = -pose[:, 3:]
    positions = np.concatenate([p[:, :3] for p in poses])
    centre = positions.mean(axis=0)
    sigma = float(np.sqrt(np.mean(np.sum((positions - centre) ** 2, axis=1)) / 3.0))
    if not sigma > 0:
        raise DemonstrationError("the tool never moves: the position scale σ is 0")
    scaled = []
    for pose in poses:
        s = pose.copy()
        s[:, :3] = (pose[:, :3] - centre) / sigma
        scaled.append(s)
    scaled_objects = objects.copy()
    scaled_objects[..., :3] = (objects[..., :3] - centre) / sigma
    return Prepared(
        names=names,
        poses=tuple(poses),
        objects=objects,
        scaled_poses=tuple(scaled),
        scaled_objects=scaled_objects,
        centre=centre,
        sigma=sigma,
        min_samples=min_samples,
        rate=rate,
    )
