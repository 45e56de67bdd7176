"""What generation shares, in ``V*``'s order or another: checked inputs, moved pieces and the
Hermite moves that join them (eqs. 3.1-3.3, docs/method.md)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from deduction.demonstration import (
    BACKGROUND,
    QUATERNION_NORM_TOLERANCE,
    DemonstrationError,
    as_real_array,
)
from deduction.intention import Deduction  # it imports nothing from here
from deduction.magnitudes import absurd_message, absurd_object, absurd_position
from deduction.moves import hermite_curve


def checked_pose(pose: Sequence[float] | np.ndarray, what: str) -> np.ndarray:
    """A tool pose checked as docs/method.md asks: real, shape (7,), finite, unit quaternion."""
    if pose is None:
        raise TypeError(f"{what} must be a tool pose (x, y, z, qw, qx, qy, qz); got None")
    values = as_real_array(pose, what)
    if values.shape != (7,) or not np.isfinite(values).all():
        raise DemonstrationError(
            f"{what} must be a finite pose (x, y, z, qw, qx, qy, qz); got {values.tolist()}"
        )
    if absurd_position(values[None, :3]) is not None:
        raise DemonstrationError(absurd_message(f"{what} has a position",
                                                float(np.abs(values[:3]).max()), "m"))
    norm = np.linalg.norm(values[3:])
    if abs(norm - 1.0) > QUATERNION_NORM_TOLERANCE:
        raise DemonstrationError(
            f"{what} has a quaternion of norm {norm:.6g}, not a unit quaternion"
        )
    return np.concatenate([values[:3], values[3:] / norm])


def check_arguments(result: object, objects: object) -> None:
    """Refuse a ``result`` that is not a Deduction and ``objects`` that are not a mapping."""
    if not isinstance(result, Deduction):
        raise TypeError(
            f"result must be the Deduction returned by deduction.deduce; got "
            f"{type(result).__name__}"
        )
    if not isinstance(objects, Mapping):
        raise TypeError(
            f"objects must map object names to poses (x, y, z, yaw); got "
            f"{type(objects).__name__}"
        )


def object_poses(
    objects: Mapping[str, Sequence[float]], names: tuple[str, ...], needed: set[str]
) -> dict[str, np.ndarray]:
    poses = {}
    for name in sorted(needed):
        if name == BACKGROUND and name not in objects:
            poses[name] = np.zeros(4)
            continue
        if name not in objects:
            raise DemonstrationError(
                f"the new environment has no object {name!r}, which the intention acts on; "
                f"it has {sorted(objects)} (the deduction knew {list(names)})"
            )
        pose = as_real_array(objects[name], f"object {name!r}")
        if pose.shape != (4,) or not np.isfinite(pose).all():
            raise DemonstrationError(f"object {name!r} must have a finite pose (x, y, z, yaw)")
        absurd = absurd_object(name, pose)
        if absurd:
            raise DemonstrationError(absurd)
        poses[name] = pose
    return poses


def end_velocity(piece: np.ndarray, at: int) -> np.ndarray:
    """Finite difference per sample at the piece's first (``at=0``) or last (``-1``) sample."""
    if len(piece) < 2:
        return np.zeros(piece.shape[1])
    return piece[1] - piece[0] if at == 0 else piece[-1] - piece[-2]


def join(out: np.ndarray, t0: int, t1: int, p0: np.ndarray, v0: np.ndarray, p1: np.ndarray,
         v1: np.ndarray) -> None:
    """Fill samples ``t0 .. t1`` (where they are not a piece) with the Hermite curve."""
    if t1 > t0:
        out[t0 : t1 + 1] = hermite_curve(p0, v0, p1, v1, t0, t1)
    else:
        out[t0] = p0
