"""Motion scripts: timing, pacing, action labels."""

import numpy as np
import pytest

from sim.demonstrators.rotations import tool_pose
from sim.demonstrators.script import MotionScript

START = tool_pose([0.0, 0.0, 0.0], 0.0)


def test_unpaced_reaches_and_pauses_add_up():
    script = MotionScript(START, np.random.default_rng(0))
    script.reach(tool_pose([0.1, 0, 0], 0.0), 0.5, paced=False)
    script.pause(0.25)
    assert script.time == pytest.approx(0.75)
    np.testing.assert_allclose(script.pose, tool_pose([0.1, 0, 0], 0.0))


def test_paced_reach_scales_by_the_person_and_the_movement():
    script = MotionScript(START, np.random.default_rng(0), pace=2.0)
    script.reach(tool_pose([0.1, 0, 0], 0.0), 1.0)
    assert 2.0 * 0.5 <= script.time <= 2.0 * 2.0 and script.time != pytest.approx(2.0)


def test_labels_cover_exactly_the_actions():
    script = MotionScript(START, np.random.default_rng(0))
    script.reach(tool_pose([0.1, 0, 0], 0.0), 1.0, paced=False)
    with script.action("pour:B"):
        script.reach(tool_pose([0.2, 0, 0], 0.0), 1.0, paced=False)
    script.reach(tool_pose([0.3, 0, 0], 0.0), 1.0, paced=False)
    labels = script.labels_at(np.array([0.5, 0.99, 1.0, 1.5, 2.0, 2.01, 2.9]))
    assert labels.tolist() == ["", "", "pour:B", "pour:B", "pour:B", "", ""]
    assert script.actions == ((1.0, 2.0, "pour:B"),)


def test_actions_cannot_nest():
    script = MotionScript(START, np.random.default_rng(0))
    with pytest.raises(ValueError, match="inside action 'pour:B'"):
        with script.action("pour:B"):
            with script.action("pour:C"):
                pass


def test_bad_reaches_are_refused_with_their_time():
    script = MotionScript(START, np.random.default_rng(0))
    with pytest.raises(ValueError, match="duration must be positive"):
        script.reach(START, 0.0)
    with pytest.raises(ValueError, match="bad pose"):
        script.reach(np.full(7, np.nan), 1.0)
    with pytest.raises(ValueError, match="shape"):
        MotionScript(np.zeros(3), np.random.default_rng(0))


def test_trajectory_ends_where_the_script_ends():
    script = MotionScript(START, np.random.default_rng(0))
    script.reach(tool_pose([0.1, 0.2, 0.3], 0.4), 1.0)
    trajectory = script.trajectory()
    assert trajectory.duration == pytest.approx(script.time)
    np.testing.assert_allclose(
        trajectory.poses_at(np.array([script.time]))[0], script.pose, atol=1e-12
    )


def test_hesitation_pauses_sometimes_and_briefly():
    script = MotionScript(START, np.random.default_rng(0))
    times = []
    for _ in range(400):
        before = script.time
        script.hesitate(0.25, (0.1, 0.2))
        times.append(script.time - before)
    times = np.array(times)
    assert 0.18 < np.mean(times > 0) < 0.32
    assert ((times == 0) | ((times >= 0.1) & (times <= 0.2))).all()
