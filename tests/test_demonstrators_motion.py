"""Minimum-jerk trajectories through via points, and pacing."""

import numpy as np
import pytest

from sim.demonstrators.motion import (
    PACE_RANGE,
    Knot,
    Trajectory,
    movement_pace,
    path_length,
    reach_duration,
)
from sim.poses import tilt_angle, tool_pose

START = tool_pose([0.0, 0.0, 0.0], 0.0)
END = tool_pose([0.3, 0.0, 0.1], 0.0, 1.0)


def test_stop_to_stop_is_the_minimum_jerk_profile():
    trajectory = Trajectory([Knot(0.0, START), Knot(2.0, END)])
    s = np.linspace(0.0, 1.0, 11)
    expected = 10 * s**3 - 15 * s**4 + 6 * s**5  # Flash & Hogan 1985
    poses = trajectory.poses_at(2.0 * s)
    np.testing.assert_allclose(poses[:, 0] / 0.3, expected, atol=1e-12)
    np.testing.assert_allclose(tilt_angle(poses[:, 3:]), expected * 1.0, atol=1e-9)


def test_passes_through_every_knot_and_holds_outside():
    knots = [Knot(0.0, START), Knot(0.5, tool_pose([0.1, 0.1, 0.05], 0.2), False), Knot(1.0, END)]
    trajectory = Trajectory(knots)
    poses = trajectory.poses_at(np.array([-1.0, 0.0, 0.5, 1.0, 5.0]))
    for pose, knot in zip(poses[1:4], knots, strict=True):
        np.testing.assert_allclose(pose, knot.pose, atol=1e-12)
    np.testing.assert_allclose(poses[0], START, atol=1e-12)
    np.testing.assert_allclose(poses[-1], END, atol=1e-12)


def _derivatives(trajectory, t, h=1e-4):
    before, at, after = trajectory.values_at(np.array([t - h, t, t + h]))
    return (after - before) / (2 * h), (after - 2 * at + before) / h**2


def test_stops_have_zero_velocity_and_vias_do_not():
    via = tool_pose([0.1, 0.1, 0.05], 0.0)
    trajectory = Trajectory(
        [Knot(0.0, START), Knot(0.5, via, False), Knot(1.0, END), Knot(1.5, START)]
    )
    velocity_via, _ = _derivatives(trajectory, 0.5)
    velocity_stop, _ = _derivatives(trajectory, 1.0)
    assert np.linalg.norm(velocity_via[:3]) > 0.1
    assert np.linalg.norm(velocity_stop) < 1e-6


def test_acceleration_is_continuous_at_a_via_point():
    via = tool_pose([0.1, 0.1, 0.05], 0.0)
    trajectory = Trajectory([Knot(0.0, START), Knot(0.5, via, False), Knot(1.0, END)])
    _, left = _derivatives(trajectory, 0.5 - 1e-5, 1e-6)
    _, right = _derivatives(trajectory, 0.5 + 1e-5, 1e-6)
    _, typical = _derivatives(trajectory, 0.25, 1e-6)
    assert np.abs(typical).max() > 1.0  # m/s^2 (rad/s^2): the motion does accelerate
    assert np.abs(left - right).max() < 0.02  # no jump at the via point


def test_knots_must_advance_in_time():
    with pytest.raises(ValueError, match="knot 1"):
        Trajectory([Knot(0.0, START), Knot(0.0, END)])
    with pytest.raises(ValueError, match="at least two"):
        Trajectory([Knot(0.0, START)])


def test_pace_stays_in_range_with_mean_one():
    rng = np.random.default_rng(0)
    paces = np.array([movement_pace(rng) for _ in range(5000)])
    assert paces.min() >= PACE_RANGE[0] and paces.max() <= PACE_RANGE[1]
    assert paces.mean() == pytest.approx(1.0, abs=0.02)
    assert paces.std() > 0.15


def test_reach_duration_grows_slower_than_distance():
    short, long = reach_duration(0.1, 0.1, 0.1), reach_duration(0.2, 0.1, 0.1)
    assert short < long < 2 * short
    assert reach_duration(0.0, 0.1, 0.1) == pytest.approx(0.1)
    with pytest.raises(ValueError):
        reach_duration(-0.1, 0.1, 0.1)


def test_path_length_of_a_hand_computed_polyline():
    assert path_length(np.array([[0, 0, 0], [3, 4, 0], [3, 4, 2.0]])) == pytest.approx(7.0)
