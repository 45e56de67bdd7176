"""The RV-2A can follow the virtual demonstrations: reach, limit margin, slow-down."""

import numpy as np
import pytest

from deduction import Demonstration
from sim.demonstrators import coffee, jam, pouring
from sim.demonstrators.feasibility import robot_demand
from sim.poses import tool_pose

REPLAY_SLOW_DOWN = 4.0  # the replay slows a demonstration by at most this (sim/task/replay.py)


@pytest.mark.parametrize("profile", ["tidy", "lab"])
@pytest.mark.parametrize("task", ["pouring", "coffee", "jam"])
def test_demonstrations_need_at_most_the_replays_slow_down(task, profile):
    rng = np.random.default_rng(31)
    demos = {"pouring": lambda: pouring(("B", "C", "D", "E"), "arbitrary", 3, rng,
                                        profile=profile),
             "coffee": lambda: coffee(1, 2, rng, profile=profile),
             "jam": lambda: jam(3, rng, profile=profile)}[task]()
    for index, demo in enumerate(demos):
        demand = robot_demand(demo, task, profile)  # as the robot is commanded (tracker map)
        assert demand.reachable, f"{task} #{index}: {demand.summary}"
        assert demand.limit_margin > 2.0, f"{task} #{index}: {demand.limit_margin:.1f} deg"
        assert demand.slow_down < 1.1 * REPLAY_SLOW_DOWN, f"{task} #{index}"
        assert demand.wrist_margin > 12.0, f"{task} #{index}: J5 {demand.wrist_margin:.1f} deg"
        assert np.isfinite(demand.slow_down) and demand.slow_down > 0.0
        # The arm's collision radii are conservative (the wrist housing's corner): allow 1 cm.
        assert demand.clearance > -0.01, f"{task} #{index}: arm {demand.clearance:.3f} m"


def test_an_unreachable_demonstration_is_reported():
    poses = np.array([tool_pose([2.0, 0.0, 0.0], 0.0)] * 3)
    demand = robot_demand(Demonstration(poses, {}), "pouring")
    assert not demand.reachable and "unreachable" in demand.summary


def test_an_arm_through_a_vessel_has_negative_clearance():
    from sim.demonstrators.feasibility import arm_clearance
    from sim.robot.rv2a import HOME, arm_points

    wrist = arm_points(HOME[None])[0, 3]
    gaps = arm_clearance(HOME[None], {"in": (wrist[0], wrist[1], 0.03, wrist[2] + 0.1),
                                      "far": (wrist[0] + 1.0, wrist[1], 0.03, 0.09)})
    assert gaps["in"] < -0.03 and gaps["far"] > 0.5
