"""Coordinate frames the baselines express tool poses in: objects (position and yaw), the
background (the world, where the fixed coffee jars stand, as the deduction's background
object), and the start and end tool poses.

A pose ``(p, q)`` seen from a frame ``(o, r)`` is ``(R(r)^T (p - o), r^-1 ⊗ q)``; both maps
are linear in the 7-vector ``[p, q]``, so a frame is one 7x7 matrix ``A`` and offset ``b``
with ``global = A @ local + b`` (Calinon's task parameters).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from deduction import BACKGROUND, Demonstration

START, END = "start", "end"  # names of the tool-pose frames


@dataclass(frozen=True, eq=False)
class Frame:
    """A task parameter: ``global = A @ local + b`` on 7-vectors ``[x, y, z, qw, qx, qy, qz]``.

    Attributes
    ----------
    name : str
        Object name, ``"background"``, ``"start"`` or ``"end"``.
    A : ndarray, shape (7, 7)
        Block diagonal: the frame's rotation on positions, its left quaternion product on
        quaternions (orthogonal).
    b : ndarray, shape (7,)
        The frame's origin (m) then four zeros.
    """

    name: str
    A: np.ndarray
    b: np.ndarray

    def to_local(self, poses: np.ndarray) -> np.ndarray:
        """Poses (L, 7) seen from this frame."""
        return (np.asarray(poses) - self.b) @ self.A  # A orthogonal: A^-1 = A^T

    def to_global(self, local: np.ndarray) -> np.ndarray:
        """Local poses (L, 7) back in the world."""
        return np.asarray(local) @ self.A.T + self.b


def left_product_matrix(q: np.ndarray) -> np.ndarray:
    """``L(q)`` with ``q ⊗ p = L(q) @ p`` for scalar-first quaternions, shape (4, 4)."""
    w, x, y, z = q
    return np.array([[w, -x, -y, -z], [x, w, -z, y], [y, z, w, -x], [z, -y, x, w]])


def frame_of_pose(name: str, position: Sequence[float], quaternion: Sequence[float]) -> Frame:
    """The frame at ``position`` (m) turned by unit ``quaternion`` (qw, qx, qy, qz)."""
    q = np.asarray(quaternion, dtype=np.float64)
    q = q / np.linalg.norm(q)
    A = np.zeros((7, 7))
    A[:3, :3] = Rotation.from_quat(q, scalar_first=True).as_matrix()
    A[3:, 3:] = left_product_matrix(q)
    return Frame(name, A, np.concatenate([np.asarray(position, dtype=np.float64), np.zeros(4)]))


def frame_of_object(name: str, pose: Sequence[float]) -> Frame:
    """The frame of an object at ``(x, y, z, yaw)`` (m, rad about world +z)."""
    x, y, z, yaw = (float(v) for v in pose)
    return frame_of_pose(name, (x, y, z), (np.cos(yaw / 2), 0.0, 0.0, np.sin(yaw / 2)))


def environment_frames(objects: Mapping[str, Sequence[float]], names: Sequence[str],
                       start: np.ndarray | None = None, end: np.ndarray | None = None
                       ) -> list[Frame]:
    """Frames of ``names`` (objects, ``background``, ``start``, ``end``) in one environment.

    Raises
    ------
    ValueError
        An object named in ``names`` is missing from ``objects`` (one line naming it).
    """
    frames = []
    for name in names:
        if name == BACKGROUND:
            frames.append(frame_of_object(name, (0.0, 0.0, 0.0, 0.0)))
        elif name in (START, END):
            pose = start if name == START else end
            if pose is None:
                raise ValueError(f"frame {name!r} needs the {name} pose")
            frames.append(frame_of_pose(name, pose[:3], pose[3:]))
        elif name in objects:
            frames.append(frame_of_object(name, objects[name]))
        else:
            raise ValueError(f"the environment has no object {name!r}; it has {sorted(objects)}")
    return frames


def demonstration_frames(demo: Demonstration, names: Sequence[str]) -> list[Frame]:
    """Frames of ``names`` in ``demo``'s environment (its own first and last tool pose)."""
    return environment_frames(demo.objects, names, demo.poses[0], demo.poses[-1])


def continuous_quaternions(poses: np.ndarray, reference: np.ndarray | None = None) -> np.ndarray:
    """``poses`` (L, 7) with quaternion signs made continuous, the first sample in the
    hemisphere of ``reference`` (4,) when given (q and -q are the same rotation)."""
    out = np.array(poses, dtype=np.float64)
    q = out[:, 3:]
    signs = np.ones(len(q))
    signs[1:] = np.where(np.sum(q[1:] * q[:-1], axis=1) < 0.0, -1.0, 1.0)
    q *= np.cumprod(signs)[:, None]
    if reference is not None and float(q[0] @ reference) < 0.0:
        q *= -1.0
    return out


def in_hemisphere(pose: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """A copy of pose (7,) whose quaternion lies in ``reference``'s (4,) hemisphere."""
    out = np.array(pose, dtype=np.float64)
    if float(out[3:] @ reference) < 0.0:
        out[3:] *= -1.0
    return out


def environment_distance(a: Mapping[str, Sequence[float]], b: Mapping[str, Sequence[float]],
                         yaw_weight: float = 0.1) -> float:
    """How far apart two environments are: the summed distances (m) of the objects they
    share, yaw differences counted ``yaw_weight`` m per rad (a 0.1 m lever: a prop's size)."""
    total = 0.0
    for name in sorted(set(a) & set(b)):
        pa, pb = np.asarray(a[name], dtype=np.float64), np.asarray(b[name], dtype=np.float64)
        turn = np.angle(np.exp(1j * (pa[3] - pb[3])))
        total += float(np.linalg.norm(pa[:3] - pb[:3])) + yaw_weight * abs(float(turn))
    return total


def object_names(demos: Sequence[Demonstration]) -> tuple[str, ...]:
    """The objects every demonstration has, in the first one's order.

    Raises
    ------
    ValueError
        No demonstrations, or no object they all share.
    """
    if not demos:
        raise ValueError("no training demonstrations")
    shared = set(demos[0].objects)
    for demo in demos[1:]:
        shared &= set(demo.objects)
    return tuple(n for n in demos[0].object_names if n in shared)
