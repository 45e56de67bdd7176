"""The coffee-making demonstrator: actions, scoops below the rim, stirring inside B, reach."""

import mujoco
import numpy as np
import pytest

from sim.demonstrators.coffee import HANDLE_YAW, TASK_SCOOPS, coffee, sample_coffee_environment
from sim.demonstrators.labels import actions, label_runs
from sim.poses import tool_axis
from sim.robot.grasps import SPOON_TOOL, flange_pose_from_tool
from sim.robot.kinematics import reachable
from sim.robot.resampling import resample_poses
from sim.task.replay import fixed_props
from sim.world import scene as scenes
from sim.world.layout import COFFEE_AREA, COFFEE_JAR_PLACES
from sim.world.props import JAR, SPOON, VESSEL


@pytest.fixture(scope="module")
def demos():
    return {task: coffee(task, 3, np.random.default_rng(task), profile="tidy") for task in (1, 2)}


def _expected(task):
    steps = []
    for jar in TASK_SCOOPS[task]:
        steps += [("scoop", jar), ("pour", "B")]
    return steps + [("stir", "B")]


def test_actions_follow_section_4_3(demos):
    for task, group in demos.items():
        for demo in group:
            assert actions(demo) == _expected(task)
            assert demo.object_names == ("B",)


def test_scoops_dip_below_the_jar_rim_inside_the_jar(demos):
    for group in demos.values():
        for demo in group:
            bowl = demo.poses[:, :3]
            for run in label_runs(demo.labels):
                if run.action != "scoop":
                    continue
                jar = np.array(COFFEE_JAR_PLACES[run.target][:2])
                inside = bowl[run.start:run.end + 1]
                below = inside[:, 2] < JAR.height - 0.015
                assert below.sum() >= 3
                radial = np.linalg.norm(inside[below, :2] - jar, axis=1)
                assert radial.max() < JAR.inner_radius - SPOON.bowl_radius
                spoon = demo.poses[run.start:run.end + 1]
                for along in np.linspace(SPOON.bowl_radius, SPOON.handle_end, 12):
                    point = spoon[:, :3] + along * tool_axis(spoon[:, 3:], 0)
                    deep = point[:, 2] < JAR.height
                    gap = JAR.inner_radius - 0.5 * SPOON.handle_width
                    assert (np.linalg.norm(point[deep, :2] - jar, axis=1) < gap).all()
                lifted = demo.poses[run.end, 3:]
                assert tool_axis(lifted, 2)[2] > np.cos(np.radians(25.0))  # bowl lifted level


def test_the_bowl_enters_jars_and_cup_only_inside_their_actions(demos):
    for group in demos.values():
        for demo in group:
            bowl = demo.poses[:, :3]
            places = {**COFFEE_JAR_PLACES, "B": demo.objects["B"]}
            for name, (x, y, _, _) in places.items():
                rim = VESSEL.height if name == "B" else JAR.height
                radius = VESSEL.outer_radius if name == "B" else JAR.radius
                low = (np.linalg.norm(bowl[:, :2] - [x, y], axis=1) < radius) & (bowl[:, 2] < rim)
                assert (demo.labels[low] != "").all(), name


def test_the_spoon_is_carried_over_cup_b_not_through_it():
    """Outside its actions in B the bowl passes near the cup only above the rim (the way
    from the resting spoon to the first jar often crosses the cup)."""
    crossings = 0
    for demo in coffee(1, 24, np.random.default_rng(7), profile="tidy"):
        bowl, (x, y) = demo.poses[:, :3], demo.objects["B"][:2]
        reach = VESSEL.outer_radius + SPOON.bowl_radius
        near = np.linalg.norm(bowl[:, :2] - [x, y], axis=1) < reach
        free = ~np.char.endswith(demo.labels.astype(str), ":B")
        crossings += bool((near & free).any())
        assert (bowl[near & free, 2] > VESSEL.height + 0.01).all()
    assert crossings >= 3  # the case arises


def test_stirring_circles_inside_b_below_its_rim(demos):
    for group in demos.values():
        for demo in group:
            run = label_runs(demo.labels)[-1]
            assert run.action == "stir"
            bowl = demo.poses[run.start:run.end + 1, :3]
            deep = bowl[bowl[:, 2] < VESSEL.height - 0.015]
            offset = deep[:, :2] - demo.objects["B"][:2]
            assert len(deep) >= 15
            assert np.linalg.norm(offset, axis=1).max() < VESSEL.inner_radius - SPOON.bowl_radius
            angle = np.unwrap(np.arctan2(offset[:, 1], offset[:, 0]))
            assert abs(angle[-1] - angle[0]) > 1.5 * 2 * np.pi  # at least one and a half turns
            spoon = demo.poses[run.start:run.end + 1]
            for along in np.linspace(SPOON.bowl_radius, SPOON.handle_end, 12):
                point = spoon[:, :3] + along * tool_axis(spoon[:, 3:], 0)
                deep = point[:, 2] < VESSEL.height
                gap = VESSEL.inner_radius - 0.5 * SPOON.handle_width
                assert (np.linalg.norm(point[deep, :2] - demo.objects["B"][:2], axis=1)
                        < gap).all()


def test_emptying_tips_the_bowl_over_b(demos):
    for group in demos.values():
        for demo in group:
            for run in label_runs(demo.labels):
                if run.action != "pour":
                    continue
                normals = tool_axis(demo.poses[run.start:run.end + 1, 3:], 2)
                assert normals[:, 2].min() < np.cos(np.radians(90.0))
                over = demo.poses[run.start:run.end + 1, :2] - demo.objects["B"][:2]
                assert np.linalg.norm(over, axis=1).max() < VESSEL.inner_radius - SPOON.bowl_radius


def test_the_handle_points_the_same_way_in_every_action(demos):
    for group in demos.values():
        for demo in group:
            handle = tool_axis(demo.poses[demo.labels != "", 3:], 0)
            yaw = np.arctan2(handle[:, 1], handle[:, 0])
            assert np.abs(np.angle(np.exp(1j * (yaw - HANDLE_YAW)))).max() < np.radians(20.0)


def test_every_sample_is_reachable_by_the_rv2a(demos):
    for task, group in demos.items():
        for index, demo in enumerate(group):
            report = reachable(demo.poses, SPOON_TOOL.tool_in_flange)
            assert report.all_reachable, f"task {task} #{index}: {report.summary()}"


def test_environment_keeps_spoon_and_cup_in_the_area():
    rng = np.random.default_rng(3)
    for _ in range(50):
        env = sample_coffee_environment(rng)
        assert COFFEE_AREA.contains(np.array(env.objects["B"][:2]))
        assert COFFEE_AREA.contains(np.array(env.spoon[:2]))
        assert env.jars == COFFEE_JAR_PLACES


def test_a_person_takes_about_twelve_seconds(demos):
    durations = [demo.duration for group in demos.values() for demo in group]
    assert 8.0 < np.mean(durations) < 14.0


def test_determinism_and_bad_requests():
    a, b = coffee(1, 1, np.random.default_rng(9)), coffee(1, 1, np.random.default_rng(9))
    np.testing.assert_array_equal(a[0].poses, b[0].poses)
    with pytest.raises(ValueError, match="1 or 2"):
        coffee(3, 1, np.random.default_rng(0))
    with pytest.raises(ValueError, match="explicit"):
        coffee(1, 1)


def _gaps_outside_actions(demo) -> dict[str, float]:
    """Least distance (m) between the spoon's geoms and each jar's and cup B's, over the
    samples outside every labelled action and three poses between each two (linear, slerp)."""
    scene = scenes.build_scene("coffee", dict(demo.objects), fixed=fixed_props("coffee"),
                               robot=False)
    model, data = scene.model, mujoco.MjData(scene.model)
    spoon = [g for g in range(model.ngeom) if model.geom(g).name.startswith("tool/")]
    props = {name: [g for g in range(model.ngeom) if model.geom(g).name.startswith(f"{name}/")]
             for name in ("B", *COFFEE_JAR_PLACES)}
    gaps = dict.fromkeys(props, np.inf)
    free = np.flatnonzero(demo.labels == "")
    moves = np.split(free, np.flatnonzero(np.diff(free) > 1) + 1)  # runs of free samples
    for move in moves:
        if len(move) < 2:
            continue
        _, path = resample_poses(demo.poses[move], demo.rate, 4 * demo.rate)
        for flange in flange_pose_from_tool(path, scene.tool):
            scenes.set_mocap_flange(scene, data, flange)
            mujoco.mj_kinematics(model, data)
            for name, geoms in props.items():
                gaps[name] = min(gaps[name], *(mujoco.mj_geomDistance(model, data, a, b, 0.02,
                                                                      None)
                                               for a in spoon for b in geoms))
    return gaps


@pytest.mark.parametrize("profile", ["tidy", "lab"])
def test_between_its_actions_the_spoon_passes_every_jar_and_cup_clear(profile):
    """Outside the scoops, emptyings and the stir the spoon stays 2 mm clear of the jars and
    of cup B, between the samples too. Lifted to 70-100 mm after the pick-up and before the
    put-down, the lab people's bowl rose across the first jar's rim and sank across B's
    (these 10 people: -1.3 mm; in robot-success the RV-2A replaying them struck jar C)."""
    for index, demo in enumerate(coffee(2, 10, np.random.default_rng(2), profile=profile)):
        gaps = _gaps_outside_actions(demo)
        assert min(gaps.values()) > 0.002, (index, gaps)
