"""Realistic synthetic pouring demonstrations for benchmarking the deduction.

A held vessel is lifted from its rest pose, carried through a via point to beside each target
cup, tilted ~100 degrees about the world x axis (a person at the table tilts the same way every
time), held for the pour, and carried back. Minimum-jerk segments, tracker noise as FASTRAK
(Table 4.1). Independent of ``sim``: the deduction's benchmarks must not need MuJoCo.
"""

from __future__ import annotations

import numpy as np

from deduction import Demonstration

RATE = 30.0  # Hz, FASTRAK (section 4.1)
POSITION_NOISE = 0.03 * 0.0254  # m RMS, Table 4.1
ORIENTATION_NOISE = np.deg2rad(0.15)  # rad RMS, Table 4.1
CUP_NAMES = ("B", "C", "D", "E")


def _min_jerk(start: np.ndarray, goal: np.ndarray, samples: int) -> np.ndarray:
    s = np.linspace(0.0, 1.0, samples)[:, None]
    return start + (goal - start) * (10 * s**3 - 15 * s**4 + 6 * s**5)


def _tilt_quaternion(angle: np.ndarray) -> np.ndarray:
    return np.stack(
        [np.cos(angle / 2), np.sin(angle / 2), np.zeros_like(angle), np.zeros_like(angle)], 1
    )


def pouring_demonstration(
    rng: np.random.Generator, targets: int = 4, duration: float = 6.0
) -> Demonstration:
    """One demonstration pouring into the first ``targets`` cups, about ``duration`` s long."""
    cups = {}
    for name in CUP_NAMES:
        cups[name] = (rng.uniform(0.28, 0.48), rng.uniform(-0.25, 0.25), 0.0, 0.0)
    rest = np.array([rng.uniform(0.25, 0.35), rng.uniform(-0.3, -0.2), 0.0])
    order = list(CUP_NAMES[:targets])
    rng.shuffle(order)
    move_time = duration / (2 * targets + 1)
    keyframes: list[tuple[np.ndarray, float, float]] = [(rest, 0.0, 0.0)]
    for name in order:
        cup = np.array(cups[name][:3])
        beside = cup + np.array([0.0, 0.06, 0.12])
        keyframes.append((beside, 0.0, move_time * rng.uniform(0.7, 1.3)))
        tilt = np.deg2rad(rng.uniform(95, 110))
        keyframes.append((beside, tilt, move_time * rng.uniform(0.7, 1.3)))
    keyframes.append((rest, 0.0, move_time * rng.uniform(0.7, 1.3)))
    positions, angles = [rest[None]], [np.zeros(1)]
    current, angle = rest, 0.0
    for goal, goal_angle, seconds in keyframes[1:]:
        samples = max(int(round(seconds * RATE)), 3)
        if goal_angle > 0:  # tilt, hold, untilt in place
            tilt = _min_jerk(np.array([0.0]), np.array([goal_angle]), samples // 3)[:, 0]
            hold = np.full(samples - 2 * (samples // 3), goal_angle)
            angles += [tilt, hold, tilt[::-1]]
            positions.append(np.repeat(current[None], samples, axis=0))
        else:
            positions.append(_min_jerk(current, goal, samples)[1:])
            angles.append(np.zeros(samples - 1))
            current = goal
        angle = goal_angle
    del angle
    position = np.concatenate(positions)
    tilt = np.concatenate(angles)[: len(position)]
    position = position + rng.normal(scale=POSITION_NOISE, size=position.shape)
    quaternion = _tilt_quaternion(tilt + rng.normal(scale=ORIENTATION_NOISE, size=tilt.shape))
    return Demonstration(np.hstack([position, quaternion]), cups, RATE)


def pouring_demonstrations(
    count: int, rng: np.random.Generator, targets: int = 4, duration: float = 6.0
) -> list[Demonstration]:
    """``count`` demonstrations of the same pouring setting."""
    return [pouring_demonstration(rng, targets, duration) for _ in range(count)]
