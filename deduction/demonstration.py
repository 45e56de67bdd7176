"""The values the deduction works on: demonstrations and segments of them.

A demonstration is what a motion tracker records while a person does a task once: the pose of
the held tool at a fixed rate, and the pose of every object on the table (docs/method.md, Data).
"""

from __future__ import annotations

import numbers
from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

QUATERNION_NORM_TOLERANCE = 1e-2  # |1 - |q||: farther is refused, closer renormalised
UNIT_NORM_EXACT = 1e-12  # |1 - |q|| taken as unit already: a saved file reloads bit for bit
DEFAULT_RATE = 30.0  # Hz, the FASTRAK sampling rate of the dissertation (section 4.1)
BACKGROUND = "background"  # name of the background object (dissertation section 3.3)
MIN_SAMPLES = 1  # a demonstration of 0 samples has no pose and a negative duration


class DemonstrationError(ValueError):
    """A demonstration, or a set of them, that the deduction cannot use."""


class DemonstrationTypeError(DemonstrationError, TypeError):
    """A demonstration argument of the wrong type (complex or text poses, a text rate, ...).

    Both a :class:`DemonstrationError` (so a ``ValueError``) and a ``TypeError``: callers
    catching either see it.
    """


def _is_real_scalar(value: object) -> bool:
    """Whether ``value`` is one real number (Python or numpy; not a bool, not complex)."""
    if isinstance(value, bool | np.bool_):
        return False
    if isinstance(value, np.ndarray):
        return value.ndim == 0 and value.dtype.kind in "fiu"
    return isinstance(value, numbers.Real)


def as_real_array(value: object, what: str) -> np.ndarray:
    """``value`` as a new float64 array, refusing anything but real numbers.

    Parameters
    ----------
    value : array_like
        Nested sequences or an array of real numbers (ints or floats, Python or numpy).
    what : str
        What ``value`` is, for the message (``"poses"``, ``"object 'B'"``).

    Raises
    ------
    DemonstrationTypeError
        Complex numbers, text, booleans, ``None`` or other objects: casting them would be
        silently wrong (a complex pose loses its imaginary part, ``"1.5"`` becomes 1.5).
    DemonstrationError
        A ragged nesting that has no array shape.
    """
    try:
        array = np.asarray(value)
    except (ValueError, TypeError) as error:
        raise DemonstrationError(f"{what} must be an array of real numbers; {error}") from error
    kind = array.dtype.kind
    if kind == "O" and all(_is_real_scalar(v) for v in array.flat):
        kind = "f"
    if kind not in "fiu":
        found = array.dtype if kind != "O" else _first_not_real(array)
        raise DemonstrationTypeError(f"{what} must be real numbers; got {found}")
    return np.array(array, dtype=np.float64, copy=True)


def _first_not_real(array: np.ndarray) -> str:
    for value in array.flat:
        if not _is_real_scalar(value):
            return f"a {type(value).__name__} {value!r}"
    return str(array.dtype)


def _as_poses(poses: object) -> np.ndarray:
    array = as_real_array(poses, "poses")
    if array.ndim != 2 or array.shape[1] != 7:
        raise DemonstrationError(
            f"poses must have shape (L, 7) (x, y, z, qw, qx, qy, qz); got {array.shape}"
        )
    if array.shape[0] < MIN_SAMPLES:
        raise DemonstrationError(
            f"poses must have at least {MIN_SAMPLES} sample; got shape {array.shape}"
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


def _as_labels(labels: object, length: int) -> np.ndarray:
    """Labels as a new read-only str array, shape (length,); numbers are not labels."""
    try:
        array = np.asarray(labels)
    except (ValueError, TypeError) as error:
        raise DemonstrationError(f"labels must be an array of str; {error}") from error
    text = array.dtype.kind in "US" or (
        array.dtype.kind == "O" and all(isinstance(v, str) for v in array.flat)
    )
    if not text:
        found = array.dtype if array.dtype.kind != "O" else "objects that are not all str"
        raise DemonstrationTypeError(f"labels must be text (str); got {found}")
    if array.shape != (length,):
        raise DemonstrationError(
            f"labels must have one entry per sample, shape ({length},); got {array.shape}"
        )
    result = np.array(array, dtype=np.str_, copy=True)
    result.flags.writeable = False
    return result


def _as_objects(objects: Mapping[str, object]) -> Mapping[str, tuple[float, float, float, float]]:
    if not isinstance(objects, Mapping):
        raise DemonstrationTypeError(
            f"objects must map names to (x, y, z, yaw); got {type(objects).__name__}"
        )
    checked: dict[str, tuple[float, float, float, float]] = {}
    for name, pose in objects.items():
        if not isinstance(name, str):
            raise DemonstrationTypeError(f"object names must be strings; got {name!r}")
        if not name:
            raise DemonstrationError(f"object names must be non-empty strings; got {name!r}")
        values = as_real_array(pose, f"object {name!r}")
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
        A ``ValueError`` naming the sample or object that is wrong; no samples at all.
    DemonstrationTypeError
        Also a ``TypeError``: poses, object poses or the rate that are not real numbers
        (complex, text, booleans), object names or labels that are not strings, objects not a
        mapping.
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
        if not _is_real_scalar(self.rate):
            raise DemonstrationTypeError(
                f"rate must be a real number of Hz; got {type(self.rate).__name__} {self.rate!r}"
            )
        rate = float(self.rate)
        if not np.isfinite(rate) or rate <= 0:
            raise DemonstrationError(f"rate must be a positive number of Hz; got {self.rate!r}")
        object.__setattr__(self, "rate", rate)
        if self.labels is not None:
            object.__setattr__(self, "labels", _as_labels(self.labels, len(poses)))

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
