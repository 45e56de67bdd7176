"""Policies that play tool trajectories (sim/envs/policies.py), in the light FruitJam env."""

from __future__ import annotations

import numpy as np
import pytest

import deduction
from sim import demonstrators
from sim.envs.actions import COMMAND_PERIOD
from sim.envs.jam import FruitJamEnv
from sim.envs.policies import DeducedTrajectoryPolicy, ToolTrajectoryPolicy
from sim.robot.resampling import COMMAND_RATE
from sim.task.replay import SETTLE_AFTER

RATE = 30.0  # Hz


def lift_and_back(start: np.ndarray, height: float, duration: float) -> np.ndarray:
    """Tool poses (L, 7) at 30 Hz rising ``height`` m and coming back, rest to rest."""
    t = np.linspace(0.0, 1.0, int(duration * RATE) + 1)
    poses = np.repeat(start[None], len(t), axis=0)
    poses[:, 2] += height * 0.5 * (1.0 - np.cos(2.0 * np.pi * t))
    return poses


def test_plays_the_trajectory_then_holds_and_finishes() -> None:
    env = FruitJamEnv()
    observation, _ = env.reset(seed=1)
    start = observation["tool_pose"].copy()
    policy = ToolTrajectoryPolicy("jam", lift_and_back(start, 0.05, 2.0), RATE)
    commands = policy.reset(observation)
    assert policy.time_scale == 1.0  # slow enough for the joints
    assert len(commands) == int(2.0 * COMMAND_RATE) + 1
    np.testing.assert_allclose(commands[0], observation["joint_pos"], atol=np.radians(2.0))
    heights, steps = [], 0
    while not policy.finished:
        action = policy(observation)
        observation, _, terminated, truncated, _ = env.step(action)
        heights.append(observation["tool_pose"][2])
        steps += 1
        assert not (terminated or truncated)
    assert steps == len(commands) - 1 + int(round(SETTLE_AFTER * COMMAND_RATE))
    np.testing.assert_array_equal(action, commands[-1])  # the hold repeats the last command
    assert max(heights) - start[2] == pytest.approx(0.05, abs=0.004)
    assert heights[-1] == pytest.approx(start[2], abs=0.004)


def test_a_trajectory_too_fast_for_the_joints_is_slowed_down() -> None:
    env = FruitJamEnv()
    observation, _ = env.reset(seed=1)
    fast = lift_and_back(observation["tool_pose"], 0.2, 0.4)
    slowed = ToolTrajectoryPolicy("jam", fast, RATE)
    commands = slowed.reset(observation)
    assert slowed.time_scale > 1.0
    assert len(commands) == pytest.approx(0.4 * slowed.time_scale * COMMAND_RATE, abs=2)
    assert np.abs(np.diff(commands, axis=0)).max(axis=0).max() < np.radians(330) * COMMAND_PERIOD
    raw = ToolTrajectoryPolicy("jam", fast, RATE, slow_to_limits=False)
    assert len(raw.reset(observation)) < len(commands) and raw.time_scale == 1.0


@pytest.mark.parametrize("task", ["pouring", "coffee", "jam"])
def test_a_policy_times_its_trajectory_as_the_experiments_do(
        task: str, monkeypatch: pytest.MonkeyPatch) -> None:
    """The pours and the spoon's empties at the pour pace (sim.task.replay.slow_tilt_of), as
    in sim.task.replay.execute_and_score; the knife at its own."""
    from sim.envs import policies
    from sim.task import replay

    asked = []

    def spy(*args, **kwargs):
        asked.append(kwargs.get("slow_tilt", args[6] if len(args) > 6 else None))
        return replay.commanded_joints(*args, **kwargs)

    monkeypatch.setattr(policies, "commanded_joints", spy)
    env = FruitJamEnv()
    observation, _ = env.reset(seed=1)
    policy = ToolTrajectoryPolicy(task, lift_and_back(observation["tool_pose"], 0.05, 1.0), RATE)
    policy.reset(observation)
    assert asked == [replay.slow_tilt_of(task)]
    assert (asked[0] is None) == (task == "jam")


def test_observed_objects_by_name_and_bad_shapes() -> None:
    policy = ToolTrajectoryPolicy("jam", np.zeros((2, 7)))
    objects = policy.objects({"object_poses": np.array([[0.4, 0.1, 0.0, 0.0],
                                                        [0.3, 0.0, 0.0, 0.2]])})
    assert objects == {"jar": (0.4, 0.1, 0.0, 0.0), "toast": (0.3, 0.0, 0.0, 0.2)}
    with pytest.raises(ValueError, match=r"shape \(2, 4\) for the jam task"):
        policy.objects({"object_poses": np.zeros((4, 4))})
    with pytest.raises(RuntimeError, match="reset"):
        policy({})
    with pytest.raises(ValueError, match="tool_poses"):
        ToolTrajectoryPolicy("jam").plan({})


@pytest.fixture(scope="module")
def jam_deduction() -> deduction.Deduction:
    return deduction.deduce(demonstrators.jam(3, np.random.default_rng(0)))


def test_deduced_policy_generates_for_the_observed_table(jam_deduction) -> None:
    env = FruitJamEnv()
    observation, _ = env.reset(seed=5)
    policy = DeducedTrajectoryPolicy(jam_deduction, "jam", clear_moves=False)
    planned = policy.plan(observation)
    objects = {name: tuple(env.environment.objects[name]) for name in ("jar", "toast")}
    expected = deduction.generate(jam_deduction, objects, start=observation["tool_pose"],
                                  end=observation["tool_pose"])
    np.testing.assert_allclose(planned, expected, atol=1e-9)
    cleared = DeducedTrajectoryPolicy(jam_deduction, "jam").plan(observation)
    np.testing.assert_allclose(cleared[:, 3:], expected[:, 3:], atol=1e-12)  # moves only rise
    assert np.all(cleared[:, 2] >= expected[:, 2] - 1e-12)
    done = deduction.ordered_trajectory(jam_deduction, objects, observation["tool_pose"],
                                        observation["tool_pose"])
    for segment in done.segments:  # the delicate motions where the generation put them
        np.testing.assert_allclose(cleared[segment.start : segment.end + 1],
                                   expected[segment.start : segment.end + 1], atol=1e-12)
    # between the delicate motions nothing goes sideways; off and back to the rest pose the
    # knife rises first (sim.world.clearance.sideways_share): it keeps a share of the way
    first, last = done.segments[0].start, done.segments[-1].end
    np.testing.assert_allclose(cleared[first:last + 1, :2], expected[first:last + 1, :2],
                               atol=1e-12)
    rest = expected[0, :2]
    for index in [*range(first), *range(last + 1, len(expected))]:
        way, kept = expected[index, :2] - rest, cleared[index, :2] - rest
        share = float(np.dot(kept, way) / max(np.dot(way, way), 1e-18))
        assert -1e-9 <= share <= 1 + 1e-9
        np.testing.assert_allclose(kept, share * way, atol=1e-12)
    assert policy.rate == jam_deduction.validating.rate
    other, _ = env.reset(seed=6)
    assert not np.allclose(policy.plan(other)[len(planned) // 2], planned[len(planned) // 2])


def test_trajectories_are_commanded_as_given_and_a_field_is_seen_not_corrected(
        jam_deduction) -> None:
    """Issue 26: no output is corrected; a policy whose people's tracker had an unmapped
    field (stress) observes the table through that field, as the lab's robot would."""
    from sim.demonstrators.field import distort_objects
    from sim.demonstrators.profiles import STRESS
    from sim.demonstrators.tracker import tracker_from_world

    env = FruitJamEnv()
    observation, _ = env.reset(seed=5)
    recorded = lift_and_back(observation["tool_pose"], 0.05, 1.0)
    for tracker in (None, "lab", "stress"):
        played = ToolTrajectoryPolicy("jam", recorded, RATE, tracker=tracker).plan(observation)
        np.testing.assert_array_equal(played, recorded)  # never corrected
    objects = {name: tuple(env.environment.objects[name]) for name in ("jar", "toast")}
    for tracker in (None, "lab"):  # no field: the observation as it is
        planned = DeducedTrajectoryPolicy(jam_deduction, "jam", clear_moves=False,
                                          tracker=tracker).plan(observation)
        expected = deduction.generate(jam_deduction, objects, start=observation["tool_pose"],
                                      end=observation["tool_pose"])
        np.testing.assert_allclose(planned, expected, atol=1e-9)
    stressed = DeducedTrajectoryPolicy(jam_deduction, "jam", clear_moves=False, tracker=STRESS)
    planned = stressed.plan(observation)
    start = tracker_from_world(observation["tool_pose"][None], STRESS)[0]  # as the tracker sees
    expected = deduction.generate(jam_deduction, distort_objects(objects, STRESS.field),
                                  start=start, end=start)
    np.testing.assert_allclose(planned, expected, atol=1e-9)
    assert np.abs(planned[0, :3] - observation["tool_pose"][:3]).max() > 0.005  # in its frame
    with pytest.raises(ValueError, match="profile"):
        ToolTrajectoryPolicy("jam", recorded, RATE, tracker="lob")


def test_deduced_policy_plans_the_same_for_either_sign_of_the_observed_quaternion(
        jam_deduction) -> None:
    env = FruitJamEnv()
    observation, _ = env.reset(seed=5)
    policy = DeducedTrajectoryPolicy(jam_deduction, "jam")
    planned = policy.plan(observation).copy()
    flipped = dict(observation)
    flipped["tool_pose"] = np.concatenate([observation["tool_pose"][:3],
                                           -observation["tool_pose"][3:]])
    np.testing.assert_allclose(policy.plan(flipped), planned, atol=1e-12)
    quaternions = planned[:, 3:]
    assert np.all(np.sum(quaternions[1:] * quaternions[:-1], axis=1) > 0.9)  # no flip inside


def test_deduced_policy_refuses_another_tasks_deduction(jam_deduction) -> None:
    with pytest.raises(ValueError, match="does not observe"):
        DeducedTrajectoryPolicy(jam_deduction, "coffee")
