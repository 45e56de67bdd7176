"""Seeded generators of small demonstration sets for the reference and exactness tests.

Two kinds: ``random_demonstrations`` (random walks of the tool, objects anywhere with any yaw)
and ``pouring_demonstrations`` (a held vessel visiting objects and tilting over each, the
pour fixed in the object's frame so that it moves with the object's position and yaw, at a
different speed and order per demonstration). ``with_flipped_signs`` negates quaternions of a
recorded demonstration (q and -q are the same rotation), as trackers do.

All randomness comes from the ``numpy.random.Generator`` argument.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from deduction import Demonstration

RATE = 10.0  # Hz, small test trajectories (the dissertation records at 30 Hz)
_STEP = 0.02  # m, standard deviation of a random-walk step of the tool
_TURN = 0.15  # rad, standard deviation of a random-walk rotation step
_TABLE = 0.3  # m, half side of the square where objects are placed
_JITTER = 0.002  # m, tracker noise on structured motions
_TILT = 1.6  # rad, peak tilt of a pour (about 90 degrees)
_ABOVE = np.array([-0.06, 0.0, 0.12])  # m, vessel mouth position over an object, object frame
_HOME = np.array([0.35, 0.0, 0.25])  # m, tool rest position


def _quaternion_product(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    aw, ax, ay, az = a
    bw, bx, by, bz = b
    return np.array(
        [
            aw * bw - ax * bx - ay * by - az * bz,
            aw * bx + ax * bw + ay * bz - az * by,
            aw * by - ax * bz + ay * bw + az * bx,
            aw * bz + ax * by - ay * bx + az * bw,
        ]
    )


def _axis_angle(axis: np.ndarray, angle: float) -> np.ndarray:
    axis = np.asarray(axis, dtype=np.float64) / np.linalg.norm(axis)
    return np.concatenate([[math.cos(angle / 2.0)], math.sin(angle / 2.0) * axis])


def _rotate_z(vector: np.ndarray, yaw: float) -> np.ndarray:
    c, s = math.cos(yaw), math.sin(yaw)
    return np.array([c * vector[0] - s * vector[1], s * vector[0] + c * vector[1], vector[2]])


def random_objects(
    rng: np.random.Generator, names: Sequence[str], yaw_spread: float = math.pi
) -> dict[str, tuple[float, float, float, float]]:
    """Objects at random places on the table, yaw uniform in ``[-yaw_spread, yaw_spread)`` rad."""
    objects = {}
    for name in names:
        x, y = rng.uniform(-_TABLE, _TABLE, size=2)
        yaw = float(rng.uniform(-yaw_spread, yaw_spread))
        objects[name] = (float(x), float(y), float(rng.uniform(0.0, 0.05)), yaw)
    return objects


def random_demonstration(
    rng: np.random.Generator, length: int, names: Sequence[str], rate: float = RATE
) -> Demonstration:
    """A random walk of the tool pose of ``length`` samples among randomly placed objects."""
    positions = _HOME + np.cumsum(rng.normal(0.0, _STEP, size=(length, 3)), axis=0)
    quaternions = np.empty((length, 4))
    quaternions[0] = _axis_angle(rng.normal(size=3), float(rng.uniform(0.0, math.pi)))
    for t in range(1, length):
        turn = _axis_angle(rng.normal(size=3), float(rng.normal(0.0, _TURN)))
        quaternions[t] = _quaternion_product(turn, quaternions[t - 1])
    poses = np.concatenate([positions, quaternions], axis=1)
    return Demonstration(poses, random_objects(rng, names), rate)


def random_demonstrations(
    rng: np.random.Generator,
    count: int,
    lengths: tuple[int, int],
    names: Sequence[str] = ("B", "C"),
    rate: float = RATE,
) -> list[Demonstration]:
    """``count`` random demonstrations, lengths drawn from ``lengths[0]..lengths[1]`` inclusive."""
    return [
        random_demonstration(rng, int(rng.integers(lengths[0], lengths[1] + 1)), names, rate)
        for _ in range(count)
    ]


def _smoothstep(samples: int) -> np.ndarray:
    """Fractions 0 < f <= 1 of a smooth move over ``samples`` samples."""
    u = np.arange(1, samples + 1) / samples
    return 3 * u**2 - 2 * u**3


def _pour(obj: tuple[float, float, float, float], samples: int, rest: np.ndarray) -> np.ndarray:
    """Tool poses (samples, 7) tilting over ``obj`` and back, all in the object's frame (yaw)."""
    x, y, z, yaw = obj
    mouth = np.array([x, y, z]) + _rotate_z(_ABOVE, yaw)
    turn = _axis_angle(np.array([0.0, 0.0, 1.0]), yaw)
    angles = _TILT * np.sin(np.pi * np.arange(samples) / (samples - 1))
    poses = np.empty((samples, 7))
    for k, angle in enumerate(angles):
        poses[k, :3] = mouth + _rotate_z(np.array([0.0, 0.03 * math.sin(angle), 0.0]), yaw)
        tilt = _axis_angle(np.array([1.0, 0.0, 0.0]), float(angle))
        poses[k, 3:] = _quaternion_product(turn, _quaternion_product(tilt, rest))
    return poses


def _move(start: np.ndarray, goal: np.ndarray, samples: int) -> np.ndarray:
    """Smooth move (samples, 7) from pose ``start`` (excluded) to pose ``goal`` (included)."""
    if float(start[3:] @ goal[3:]) < 0.0:  # interpolate the short way round
        goal = np.concatenate([goal[:3], -goal[3:]])
    fractions = _smoothstep(samples)[:, None]
    poses = start + fractions * (goal - start)
    poses[:, 3:] /= np.linalg.norm(poses[:, 3:], axis=1, keepdims=True)
    return poses


def pouring_demonstration(
    rng: np.random.Generator,
    objects: dict[str, tuple[float, float, float, float]],
    order: Sequence[str],
    pour_samples: int,
    move_samples: int,
    rate: float = RATE,
) -> Demonstration:
    """Home, then a pour over each object of ``order``, then home; labelled ``pour:<name>``."""
    rest = _axis_angle(np.array([0.0, 0.0, 1.0]), 0.3)
    home = np.concatenate([_HOME, rest])
    pieces, labels = [home[None]], [""]
    for name in order:
        pour = _pour(objects[name], pour_samples, rest)
        pieces.append(_move(pieces[-1][-1], pour[0], move_samples))
        pieces.append(pour)
        labels += [""] * move_samples + [f"pour:{name}"] * pour_samples
    pieces.append(_move(pieces[-1][-1], home, move_samples))
    labels += [""] * move_samples
    poses = np.concatenate(pieces)
    poses[:, :3] += rng.normal(0.0, _JITTER, size=(len(poses), 3))
    return Demonstration(poses, objects, rate, np.array(labels))


def pouring_demonstrations(
    rng: np.random.Generator,
    count: int,
    names: Sequence[str] = ("B", "C"),
    pour_samples: tuple[int, int] = (4, 6),
    move_samples: tuple[int, int] = (2, 3),
    shuffle_order: bool = False,
    yaw_spread: float = 0.0,
    rate: float = RATE,
) -> list[Demonstration]:
    """``count`` pouring demonstrations, objects re-placed and speeds drawn per demonstration.

    Round cups have yaw 0 (``yaw_spread = 0``): every pour then tilts the same way in the world,
    as a person standing at a table does. With ``yaw_spread > 0`` the objects turn and the
    whole pour turns with them (keep it below pi/2 so quaternion signs stay comparable).
    """
    demos = []
    for _ in range(count):
        order = list(rng.permutation(names)) if shuffle_order else list(names)
        demos.append(
            pouring_demonstration(
                rng,
                random_objects(rng, names, yaw_spread),
                order,
                int(rng.integers(pour_samples[0], pour_samples[1] + 1)),
                int(rng.integers(move_samples[0], move_samples[1] + 1)),
                rate,
            )
        )
    return demos


def with_flipped_signs(
    rng: np.random.Generator, demo: Demonstration, whole: bool = False
) -> Demonstration:
    """``demo`` with the quaternion of every sample negated at random (or all when ``whole``)."""
    signs = -np.ones(demo.length) if whole else rng.choice([-1.0, 1.0], size=demo.length)
    poses = demo.poses.copy()
    poses[:, 3:] *= signs[:, None]
    return Demonstration(poses, demo.objects, demo.rate, demo.labels)


def new_table(rng: np.random.Generator, names: Sequence[str]
              ) -> dict[str, tuple[float, float, float, float]]:
    """Vessels placed anew for generation (x 0.28-0.48 m, y -0.25-0.25 m, yaw 0), for the
    synthetic pouring demonstrations of ``tests/benchmarks/synthetic_pouring.py``."""
    return {n: (rng.uniform(0.28, 0.48), rng.uniform(-0.25, 0.25), 0.0, 0.0) for n in names}
