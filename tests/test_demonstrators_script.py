"""Motion scripts: timing, pacing, action labels."""

import numpy as np
import pytest

from sim.demonstrators.script import MotionScript
from sim.poses import tool_pose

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


def test_put_back_lowers_the_tool_near_its_rest_from_above():
    rest = tool_pose([0.3, -0.2, 0.01], 0.5, 0.0)
    script = MotionScript(rest, np.random.default_rng(4))
    script.reach(tool_pose([0.4, 0.0, 0.2], 0.5, 0.0), 1.0)
    aboves = []

    def above_reach(pose: np.ndarray) -> None:
        aboves.append(pose.copy())
        script.carry(pose, 0.1, 0.09, (0.0, (0.1, 0.2)), via=True)

    script.put_back(rest, 0.01, (0.08, 0.12), above_reach, 0.3)
    assert len(aboves) == 1 and 0.08 <= aboves[0][2] <= 0.12
    np.testing.assert_allclose(aboves[0][:2], script.pose[:2])
    assert np.linalg.norm(script.pose[:2] - rest[:2]) <= 0.01
    np.testing.assert_array_equal(script.pose[2:], rest[2:])


def test_carry_hesitates_only_when_it_stops():
    start = tool_pose([0.3, 0.0, 0.1], 0.0, 0.0)
    always = (1.0, (0.5, 0.5))
    stopping = MotionScript(start, np.random.default_rng(5), pace=1.0)
    stopping.carry(tool_pose([0.4, 0.0, 0.1], 0.0, 0.0), 0.1, 0.09, always)
    passing = MotionScript(start, np.random.default_rng(5), pace=1.0)
    passing.carry(tool_pose([0.4, 0.0, 0.1], 0.0, 0.0), 0.1, 0.09, always, via=True)
    assert stopping.moving_span()[0] == pytest.approx(0.5)  # left after the 0.5 s pause
    assert passing.moving_span()[0] == 0.0
