"""The values the deduction works on: demonstrations and segments of them.

A demonstration is what a motion tracker records while a person does a task once: the pose of
the held tool at a fixed rate, and the pose of every object on the table (docs/method.md, Data).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

QUATERNION_NORM_TOLERANCE = 1e-2  # |1 - |q||: farther is refused, closer renormalised
UNIT_NORM_EXACT = 1e-12  # |1 - |q|| taken as unit already: a saved file reloads bit for bit
DEFAULT_RATE = 30.0  # Hz, the FASTRAK sampling rate of the dissertation (section 4.1)
BACKGROUND = "background"  # name of the background object (dissertation section 3.3)


class DemonstrationError(ValueError):
    """A demonstration, or a set of them, that the deduction cannot use."""


def _as_poses(poses: object) -> np.ndarray:
    array = np.array(poses, dtype=np.float64, copy=True)
    if array.ndim != 2 or array.shape[1] != 7:
        raise DemonstrationError(
            f"poses must have shape (L, 7) (x, y, z, qw, qx, qy, qz); got {array.shape}"
        )
    bad_rows = np.flatnonzero(~np.isfinite(array).all(axis=1))
    if bad_rows.size:
        raise DemonstrationError(
            f"sample {bad_rows[0]} has a non-finite pose {array[bad_rows[0]].tolist()}"
            + (f" ({bad_rows.size} such samples)" if bad_rows.size > 1 else "")
        )
    norms = np.linalg.norm(array[:, 3:], axis=1)
    far = np.flatnonzero(np.abs(norms - 1.0) > QUATERNION_NORM_TOLERANCE)
    if far.size:
        raise DemonstrationError(
            f"sample {far[0]} has a quaternion of norm {norms[far[0]]:.6g}, more than "
            f"{QUATERNION_NORM_TOLERANCE} from a unit quaternion"
        )
    off_unit = np.abs(norms - 1.0) > UNIT_NORM_EXACT
    array[off_unit, 3:] /= norms[off_unit, None]
    array.flags.writeable = False
    return array


def _as_objects(objects: Mapping[str, object]) -> Mapping[str, tuple[float, float, float, float]]:
    if not isinstance(objects, Mapping):
        raise DemonstrationError(
            f"objects must map names to (x, y, z, yaw); got {type(objects).__name__}"
        )
    checked: dict[str, tuple[float, float, float, float]] = {}
    for name, pose in objects.items():
        if not isinstance(name, str) or not name:
            raise DemonstrationError(f"object names must be non-empty strings; got {name!r}")
        values = np.asarray(pose, dtype=np.float64)
        if values.shape != (4,):
            raise DemonstrationError(
                f"object {name!r} must have a pose (x, y, z, yaw); got shape {values.shape}"
            )
        if not np.isfinite(values).all():
            raise DemonstrationError(f"object {name!r} has a non-finite pose {values.tolist()}")
        checked[name] = tuple(float(v) for v in values)  # type: ignore[assignment]
    return MappingProxyType(checked)


@dataclass(frozen=True, eq=False)
class Demonstration:
    """One recorded execution of a task.

    Parameters
    ----------
    poses : array_like, shape (L, 7)
        Tool pose per sample: position ``x, y, z`` in metres, then a unit quaternion
        ``qw, qx, qy, qz`` (scalar first, as MuJoCo). Quaternions within 1e-2 of unit norm are
        renormalised; farther ones are refused.
    objects : Mapping[str, (x, y, z, yaw)]
        Pose of every object in this demonstration's environment: metres, and radians about
        world +z. Round objects have yaw 0. The order of the names is the object index.
    rate : float
        Sampling rate in Hz.
    labels : array_like of str, shape (L,), optional
        Ground-truth action per sample, ``"<action>:<object>"`` (``"pour:B"``) or ``""`` for
        none. The deduction never reads them; generators and evaluations do.

    Raises
    ------
    DemonstrationError
        A ``ValueError`` naming the sample or object that is wrong.
    """

    poses: np.ndarray
    objects: Mapping[str, tuple[float, float, float, float]] = field(
        default_factory=lambda: MappingProxyType({})
    )
    rate: float = DEFAULT_RATE
    labels: np.ndarray | None = None

    def __post_init__(self) -> None:
        poses = _as_poses(self.poses)
        object.__setattr__(self, "poses", poses)
        object.__setattr__(self, "objects", _as_objects(self.objects))
        rate = float(self.rate)
        if not np.isfinite(rate) or rate <= 0:
            raise DemonstrationError(f"rate must be a positive number of Hz; got {self.rate!r}")
        object.__setattr__(self, "rate", rate)
        if self.labels is not None:
            labels = np.asarray(self.labels, dtype=np.str_)
            if labels.shape != (len(poses),):
                raise DemonstrationError(
                    f"labels must have one entry per sample, shape ({len(poses)},); "
                    f"got {labels.shape}"
                )
            labels = labels.copy()
            labels.flags.writeable = False
            object.__setattr__(self, "labels", labels)

    @property
    def length(self) -> int:
        """Number of samples ``L``."""
        return int(self.poses.shape[0])

    @property
    def duration(self) -> float:
        """Time from the first to the last sample, in seconds."""
        return (self.length - 1) / self.rate

    @property
    def object_names(self) -> tuple[str, ...]:
        """Object names in index order."""
        return tuple(self.objects)

    def object_array(self, names: tuple[str, ...] | None = None) -> np.ndarray:
        """Object poses as an array, shape (S, 4), in the order of ``names`` (default: own)."""
        names = self.object_names if names is None else names
        return np.array([self.objects[name] for name in names], dtype=np.float64).reshape(-1, 4)

    def with_objects(self, objects: Mapping[str, object]) -> Demonstration:
        """The same motion in another environment state."""
        return Demonstration(self.poses, objects, self.rate, self.labels)


@dataclass(frozen=True, order=True)
class Segment:
    """A delicate motion: the inclusive sample range ``start..end`` acting on object ``obj``."""

    start: int
    end: int
    obj: str

    @property
    def length(self) -> int:
        """Number of samples in the segment."""
        return self.end - self.start + 1
