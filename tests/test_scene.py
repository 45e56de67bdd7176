"""Scene composition (sim/world/scene.py), and the prop files against sim/world/props.py."""

from __future__ import annotations

import mujoco
import numpy as np
import pytest

from sim.robot import grasps
from sim.world import props, scene
from sim.world.layout import COFFEE_JAR_PLACES

ENVIRONMENTS = {
    "pouring": {"B": (0.30, 0.10, 0, 0), "C": (0.30, -0.10, 0, 0), "D": (0.38, 0.0, 0, 0),
                "E": (0.25, -0.28, 0, 0)},
    "coffee": {"B": (0.50, -0.05, 0, 0)},
    "jam": {"jar": (0.45, 0.15, 0, 0), "toast": (0.48, -0.05, 0, 0.3)},
}
FIXED = {"pouring": {}, "coffee": COFFEE_JAR_PLACES, "jam": {}}


def _warnings(data: mujoco.MjData) -> dict[str, int]:
    return {mujoco.mjtWarning(i).name: data.warning[i].number
            for i in range(len(data.warning)) if data.warning[i].number}


@pytest.mark.parametrize("task", grasps.TASKS)
def test_every_scene_compiles_and_steps_without_warnings(task: str) -> None:
    built = scene.build_scene(task, ENVIRONMENTS[task], fixed=FIXED[task])
    model = built.model
    data = mujoco.MjData(model)
    mujoco.mj_resetDataKeyframe(model, data, model.key("home").id)
    data.ctrl[:6] = data.qpos[:6]  # position servos hold home
    scene.place_granules(built, data)
    mujoco.mj_step(model, data, nstep=200)
    assert _warnings(data) == {}
    assert np.isfinite(data.qpos).all()
    expected = {"pouring": 150, "coffee": 3 * scene.COFFEE_GRANULES_PER_JAR, "jam": 0}[task]
    assert built.granule_bodies.size == expected


def test_held_tool_sits_at_the_grasp_offset_of_the_flange() -> None:
    built = scene.build_scene("jam", ENVIRONMENTS["jam"], granules=False)
    data = mujoco.MjData(built.model)
    mujoco.mj_resetDataKeyframe(built.model, data, 0)
    mujoco.mj_forward(built.model, data)
    site = built.model.site(scene.FLANGE_SITE).id
    flange_q = np.empty(4)
    mujoco.mju_mat2Quat(flange_q, data.site_xmat[site])
    flange = np.concatenate([data.site_xpos[site], flange_q])
    expected = grasps.tool_pose_from_flange(flange, grasps.KNIFE_TOOL)
    body = built.tool_body
    np.testing.assert_allclose(data.xpos[body], expected[:3], atol=1e-9)
    assert abs(np.dot(data.xquat[body], expected[3:])) == pytest.approx(1.0, abs=1e-9)


def test_props_stand_at_their_poses() -> None:
    built = scene.build_scene("jam", ENVIRONMENTS["jam"], granules=False, robot=False)
    data = mujoco.MjData(built.model)
    mujoco.mj_forward(built.model, data)
    x, y, z, yaw = ENVIRONMENTS["jam"]["toast"]
    body = built.object_body("toast")
    np.testing.assert_allclose(data.xpos[body], [x, y, z], atol=1e-12)
    np.testing.assert_allclose(data.xquat[body], [np.cos(yaw / 2), 0, 0, np.sin(yaw / 2)],
                               atol=1e-12)


def test_granules_start_inside_vessel_a_and_stay_there() -> None:
    built = scene.build_scene("pouring", ENVIRONMENTS["pouring"], robot=False)
    data = mujoco.MjData(built.model)
    rest = np.array([0.35, -0.2, 0.0, 1.0, 0.0, 0.0, 0.0])
    scene.set_mocap_flange(built, data, grasps.flange_pose_from_tool(rest, built.tool))
    scene.place_granules(built, data)
    mujoco.mj_step(built.model, data, nstep=280)  # 0.5 s
    local = data.xpos[built.granule_bodies] - rest[:3]
    radial = np.hypot(local[:, 0], local[:, 1])
    assert radial.max() < props.VESSEL.inner_radius
    assert local[:, 2].min() > props.VESSEL.bottom
    assert local[:, 2].max() < props.VESSEL.height
    assert _warnings(data) == {}


def test_vessel_file_matches_the_contract() -> None:
    model = mujoco.MjModel.from_xml_path(str(scene.ASSETS / "props" / "vessel.xml"))
    data = mujoco.MjData(model)
    mujoco.mj_forward(model, data)
    walls = [g for g in range(model.ngeom) if "wall" in model.geom(g).name]
    assert len(walls) == props.VESSEL.wall_segments
    bottom = model.geom("vessel_bottom")
    assert bottom.size[0] == pytest.approx(props.VESSEL.outer_radius)
    centres = data.geom_xpos[walls]
    outer = np.hypot(centres[:, 0], centres[:, 1]) + model.geom_size[walls, 0]
    np.testing.assert_allclose(outer, props.VESSEL.outer_radius, atol=1e-5)  # 5 decimals
    tops = centres[:, 2] + model.geom_size[walls, 2]
    np.testing.assert_allclose(tops, props.VESSEL.height, atol=1e-6)


def test_jar_toast_knife_and_spoon_files_match_the_contract() -> None:
    def load(name: str) -> mujoco.MjModel:
        return mujoco.MjModel.from_xml_path(str(scene.ASSETS / "props" / f"{name}.xml"))

    jar = load("jam_jar")
    assert jar.geom("jam_jar_bottom").size[0] == pytest.approx(props.JAR.radius)
    assert jar.geom("jam").size[1] * 2 == pytest.approx(0.03)  # scoring.JAM_DEPTH
    toast = load("toast").geom("toast")
    np.testing.assert_allclose(toast.size * 2, [props.TOAST.size_x, props.TOAST.size_y,
                                                props.TOAST.thickness])
    blade = load("knife").geom("knife_blade")
    np.testing.assert_allclose(blade.size[:2] * 2, [props.KNIFE.blade_length,
                                                    props.KNIFE.blade_width])
    spoon = load("spoon")
    handle = spoon.geom("spoon_handle")
    assert handle.pos[0] + handle.size[0] == pytest.approx(props.SPOON.handle_end, abs=1e-4)
    assert spoon.geom("spoon_bowl").size[0] == pytest.approx(props.SPOON.bowl_radius)


def test_bad_environments_are_refused_with_the_object_named() -> None:
    with pytest.raises(scene.SceneError, match="'F'"):
        scene.build_scene("pouring", {**ENVIRONMENTS["pouring"], "F": (0, 0, 0, 0)})
    with pytest.raises(scene.SceneError, match="'E'"):
        scene.build_scene("pouring", {k: v for k, v in ENVIRONMENTS["pouring"].items()
                                      if k != "E"})
    with pytest.raises(scene.SceneError, match="'B'"):
        scene.build_scene("coffee", {"B": (0.5, np.nan, 0, 0)}, fixed=COFFEE_JAR_PLACES)
    with pytest.raises(ValueError, match="pouring, coffee, jam"):
        scene.build_scene("baking", {})


def test_hollow_props_have_an_opening_and_the_toast_none() -> None:
    coffee = scene.build_scene("coffee", ENVIRONMENTS["coffee"], fixed=FIXED["coffee"],
                               robot=False, granules=False)
    assert coffee.opening("B") == pytest.approx(props.VESSEL.outer_radius - props.VESSEL.wall)
    assert coffee.opening("C") == pytest.approx(props.JAR.radius - props.JAR.wall)
    jam = scene.build_scene("jam", ENVIRONMENTS["jam"], robot=False, granules=False)
    assert jam.opening("jar") == pytest.approx(props.JAR.radius - props.JAR.wall)
    assert jam.opening("toast") is None
    with pytest.raises(scene.SceneError, match="'F'"):
        jam.opening("F")


def test_mocap_flange_is_refused_when_the_robot_is_in_the_scene() -> None:
    built = scene.build_scene("jam", ENVIRONMENTS["jam"], granules=False)
    with pytest.raises(scene.SceneError, match="robot"):
        scene.set_mocap_flange(built, mujoco.MjData(built.model), np.zeros(7))


def test_the_names_moved_to_sim_granules_are_re_exported() -> None:
    from sim.world import granules

    shared = set(scene.__all__) & set(vars(granules))
    assert shared
    for name in shared:
        assert getattr(scene, name) is getattr(granules, name), name
