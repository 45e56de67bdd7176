"""Plausible magnitudes of a recording (deduction/magnitudes.py): absurd values, unit slips,
the quaternion order from the tool's rests, a high E*/L."""

from __future__ import annotations

import math

import numpy as np
import pytest

from deduction import Demonstration, DemonstrationError, deduce
from deduction.magnitudes import (
    HIGH_ERROR,
    absurd_demonstration,
    absurd_position,
    error_warning,
    object_findings,
    position_findings,
    rests_look_scalar_last,
    scalar_last_warning,
)


def quaternion(axis, angle):
    axis = np.asarray(axis, dtype=float) / np.linalg.norm(axis)
    return np.r_[math.cos(angle / 2), math.sin(angle / 2) * axis]


def multiply(a, b):
    w = a[0] * b[0] - a[1:] @ b[1:]
    return np.r_[w, a[0] * b[1:] + b[0] * a[1:] + np.cross(a[1:], b[1:])]


def rests(yaws, mount):
    """Rest quaternions: each a yaw about the vertical times the sensor's mount rotation."""
    return np.array([multiply(quaternion([0, 0, 1], yaw), mount) for yaw in yaws])


MOUNT = quaternion([1, 0.3, 0], math.radians(65))


def test_rests_turning_about_the_vertical_are_right_and_scalar_last_ones_are_caught() -> None:
    right = rests([0.0, 0.8, -0.6, 1.9], MOUNT)
    assert not rests_look_scalar_last(right)
    assert rests_look_scalar_last(right[:, [1, 2, 3, 0]])  # the file's columns x, y, z, w


def test_rests_that_never_turn_tell_nothing() -> None:
    same = rests([0.3, 0.3 + 1e-3, 0.3], MOUNT)
    assert not rests_look_scalar_last(same)
    assert not rests_look_scalar_last(same[:, [1, 2, 3, 0]])
    assert not rests_look_scalar_last(same[:1])


@pytest.mark.parametrize("seed", range(20))
def test_random_mounts_never_false_alarm(seed) -> None:
    rng = np.random.default_rng(seed)
    mount = rng.normal(size=4)
    right = rests(rng.uniform(-np.pi, np.pi, 5), mount / np.linalg.norm(mount))
    right *= rng.choice([-1.0, 1.0], size=(5, 1))  # q and -q are the same rotation
    assert not rests_look_scalar_last(right)


def test_scalar_last_warning_names_the_files_and_the_layout() -> None:
    swapped = rests([0.0, 1.0, 2.0], MOUNT)[:, [1, 2, 3, 0]]
    warning = scalar_last_warning(swapped, ["a.csv", "b.csv", "c.csv", "d.csv"])
    assert warning.startswith("a.csv, b.csv, c.csv, ...") and "qw,qx,qy,qz" in warning
    assert scalar_last_warning(rests([0.0, 1.0], MOUNT), ["a.csv"]) is None


def test_positions_millimetres_refused_centimetres_warned_metres_quiet() -> None:
    poses = np.zeros((5, 7))
    poses[:, 3] = 1.0
    poses[:, :3] = [0.3, -0.2, 0.1]
    assert position_findings("a.csv", poses) == ([], [])
    poses[2, :3] = [300.0, -200.0, 100.0]
    refusals, warnings = position_findings("a.csv", poses)
    assert len(refusals) == 1 and "sample 2" in refusals[0] and "divide by 1000" in refusals[0]
    poses[2, :3] = [4.5, 0.0, 0.0]
    refusals, warnings = position_findings("a.csv", poses)
    assert not refusals and "centimetres or millimetres?" in warnings[0]


def test_object_yaw_in_degrees_and_positions_in_millimetres_are_refused() -> None:
    assert object_findings("t.csv", {"B": (0.3, 0.1, 0.0, 6.28)}) == []
    assert object_findings("t.csv", {"B": (0.3, 0.1, 0.0, -6.28)}) == []
    (yaw,) = object_findings("t.csv", {"B": (0.3, 0.1, 0.0, 90.0)})
    assert "'B'" in yaw and "degrees?" in yaw and "t.csv" in yaw
    (far,) = object_findings("t.csv", {"C": (300.0, 100.0, 0.0, 0.0)})
    assert "'C'" in far and "millimetres?" in far


def test_absurd_values_are_named_and_a_demonstration_may_still_hold_them() -> None:
    poses = np.tile([0.3, 0.0, 0.1, 1.0, 0.0, 0.0, 0.0], (4, 1))
    assert absurd_position(poses[:, :3]) is None
    objects = {"B": (0.3, 0.0, 0.0, 0.0)}
    assert absurd_demonstration(Demonstration(poses, objects, 30.0)) is None
    poses[2, 1] = 1e308
    assert absurd_position(poses[:, :3]) == 2
    held = Demonstration(poses, objects, 30.0)  # a value holds any finite number ...
    assert "sample 2 has a position 1e+308 m" in absurd_demonstration(held)
    with pytest.raises(DemonstrationError, match="demonstration 1: sample 2 has a position"):
        deduce([Demonstration(poses * [1, 0, 1, 1, 1, 1, 1], objects, 30.0), held],
               min_duration=0.05)  # ... deduce refuses it
    poses[2, 1] = 0.0
    spun = Demonstration(poses, {"B": (0.3, 0.0, 0.0, 1e300)}, 30.0)
    assert "object 'B' has a yaw of 1e+300 rad" in absurd_demonstration(spun)
    far = Demonstration(poses, {"B": (0.3, -2e3, 0.0, 0.0)}, 30.0)
    assert "object 'B' has a position" in absurd_demonstration(far)
    degrees = Demonstration(poses, {"B": (0.3, 0.0, 0.0, 360.0)}, 30.0)
    assert absurd_demonstration(degrees) is None  # degrees: the command line's to judge


def test_a_high_error_is_warned_above_the_peoples_range() -> None:
    assert error_warning(0.42, [0.3, 0.42]) is None
    assert error_warning(HIGH_ERROR, [HIGH_ERROR]) is None
    warning = error_warning(0.9, [0.8, 0.9])
    assert "E*/L = 0.9" in warning and "best demonstration 0.8" in warning
    assert error_warning(float("nan"), []) is None
