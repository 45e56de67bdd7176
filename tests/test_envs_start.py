"""Episode starts (sim/envs/start.py): the arm must reach the resting tool and stand clear of
the props; refused tables are redrawn from the same generator."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim import demonstrators
from sim.envs.start import robot_penetrations, sample_start
from sim.robot import grasps
from sim.robot.execution import set_configuration
from sim.robot.inverse_kinematics import inverse_kinematics
from sim.robot.rv2a import HOME
from sim.world import scene as scenes


def build_pouring(objects: dict) -> scenes.Scene:
    return scenes.build_scene("pouring", objects, granules=False)


def test_a_held_vessel_inside_another_is_found() -> None:
    environment = demonstrators.sample_environment("pouring", np.random.default_rng(0))
    q = inverse_kinematics(grasps.flange_pose_from_tool(environment.rest_pose, grasps.VESSEL_A),
                           HOME)
    objects = dict(environment.objects)
    objects["B"] = (environment.rest_pose[0] + 0.02, environment.rest_pose[1], 0.0, 0.0)
    scene = build_pouring(objects)
    data = mujoco.MjData(scene.model)
    set_configuration(scene.model, data, q)
    found = robot_penetrations(scene.model, data)
    assert found and all("in B/vessel by" in text for text in found)
    assert any(text.startswith("tool/") for text in found)


def test_the_start_is_clear_reachable_and_seeded() -> None:
    for seed in range(6):
        start = sample_start("pouring", build_pouring, np.random.default_rng(seed))
        again = sample_start("pouring", build_pouring, np.random.default_rng(seed))
        np.testing.assert_array_equal(start.q, again.q)
        assert start.environment.objects == again.environment.objects
        data = mujoco.MjData(start.scene.model)
        set_configuration(start.scene.model, data, start.q)
        assert not robot_penetrations(start.scene.model, data)


def test_a_task_without_any_feasible_table_is_refused(monkeypatch) -> None:
    environment = demonstrators.sample_environment("pouring", np.random.default_rng(0))
    x, y = environment.rest_pose[:2]
    blocked = demonstrators.PouringEnvironment({**environment.objects, "B": (x, y, 0.0, 0.0)},
                                               environment.vessel_a)
    monkeypatch.setattr("sim.envs.start.demonstrators.sample_environment",
                        lambda task, rng: blocked)  # vessel B where vessel A rests, always
    monkeypatch.setattr("sim.envs.start.START_TRIES", 3)
    with pytest.raises(ValueError, match="no feasible pouring table in 3 samples; the last: "
                                         "the arm at the resting tool stands in a prop: tool/"):
        sample_start("pouring", build_pouring, np.random.default_rng(0))


def test_a_given_table_is_used_as_it_is() -> None:
    table = demonstrators.sample_environment("jam", np.random.default_rng(9))
    start = sample_start("jam", lambda o: scenes.build_scene("jam", o), np.random.default_rng(0),
                         table)
    assert start.environment is table and start.refused == 0
    with pytest.raises(TypeError, match="JamEnvironment"):
        sample_start("jam", build_pouring, np.random.default_rng(0),
                     demonstrators.sample_environment("pouring", np.random.default_rng(0)))


def test_an_infeasible_given_table_is_refused() -> None:
    environment = demonstrators.sample_environment("pouring", np.random.default_rng(0))
    x, y = environment.rest_pose[:2]
    blocked = demonstrators.PouringEnvironment({**environment.objects, "B": (x, y, 0.0, 0.0)},
                                               environment.vessel_a)
    with pytest.raises(ValueError, match="the given pouring table is not a feasible start"):
        sample_start("pouring", build_pouring, np.random.default_rng(0), blocked)
