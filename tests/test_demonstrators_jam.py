"""The fruit-jam demonstrator: dip into the jar, zigzag in contact with the toast, reach."""

import numpy as np
import pytest

from sim.demonstrators.jam import HANDLE_YAW, jam, sample_jam_environment
from sim.demonstrators.labels import actions, label_runs
from sim.poses import tilt_angle, tool_axis
from sim.robot.grasps import KNIFE_TOOL
from sim.robot.kinematics import reachable
from sim.task.scoring import JAM_DEPTH
from sim.world.layout import JAM_JAR_REGION, JAM_REGION, JAM_TOAST_REGION, JAM_TOAST_YAW
from sim.world.props import JAR, KNIFE, TOAST


@pytest.fixture(scope="module")
def demos():
    return jam(5, np.random.default_rng(4), profile="tidy")


def _runs(demo):
    return {run.action: run for run in label_runs(demo.labels)}


def test_actions_follow_section_4_4(demos):
    for demo in demos:
        assert actions(demo) == [("scoop", "jar"), ("spread", "toast")]
        assert demo.object_names == ("jar", "toast")


def test_the_blade_dips_into_the_jar(demos):
    for demo in demos:
        run = _runs(demo)["scoop"]
        blade = demo.poses[run.start:run.end + 1]
        tip = blade[:, :3] - 0.5 * KNIFE.blade_length * tool_axis(blade[:, 3:], 0)
        jar = np.array(demo.objects["jar"][:2])
        assert tip[:, 2].min() < JAR.bottom + JAM_DEPTH - 0.006  # well into the jam
        for along in np.linspace(-0.5, 0.5, 11) * KNIFE.blade_length:  # the whole blade
            point = blade[:, :3] + along * tool_axis(blade[:, 3:], 0)
            deep = point[:, 2] < JAR.height
            assert (np.linalg.norm(point[deep, :2] - jar, axis=1) < JAR.inner_radius).all()


def test_spreading_is_flat_in_contact_with_the_top_face(demos):
    for demo in demos:
        run = _runs(demo)["spread"]
        blade = demo.poses[run.start:run.end + 1]
        contact = blade[np.abs(blade[:, 2] - TOAST.thickness - 0.003) < 0.003]
        assert len(contact) >= 20
        assert np.degrees(tilt_angle(contact[:, 3:])).max() < 8.0  # the flat of the blade
        x, y, _, yaw = demo.objects["toast"]
        local = (contact[:, :2] - [x, y]) @ np.array([[np.cos(yaw), -np.sin(yaw)],
                                                      [np.sin(yaw), np.cos(yaw)]])
        assert (np.abs(local) < 0.5 * TOAST.size_x).all()  # the blade centre over the toast


def test_the_zigzag_follows_the_toast_yaw(demos):
    relative = []
    for demo in demos:
        run = _runs(demo)["spread"]
        handle = tool_axis(demo.poses[run.start:run.end + 1, 3:], 0)
        yaw = np.arctan2(handle[:, 1], handle[:, 0])
        relative.append(np.angle(np.exp(1j * (yaw - demo.objects["toast"][3] - HANDLE_YAW))))
        blade = demo.poses[run.start:run.end + 1, :2]
        across = np.array([-np.sin(yaw.mean()), np.cos(yaw.mean())])
        sideways = np.diff(blade @ across)
        reversals = np.sum(np.sign(sideways[1:]) != np.sign(sideways[:-1]))
        assert reversals >= 3  # zigzag strokes, not one sweep
    assert np.abs(np.concatenate(relative)).max() < np.radians(10.0)
    assert np.ptp([d.objects["toast"][3] for d in demos]) > np.radians(5.0)


def test_every_sample_is_reachable_by_the_rv2a(demos):
    for index, demo in enumerate(demos):
        report = reachable(demo.poses, KNIFE_TOOL.tool_in_flange)
        assert report.all_reachable, f"#{index}: {report.summary()}"


def test_environment_places_things_apart_in_their_regions():
    rng = np.random.default_rng(8)
    for _ in range(50):
        env = sample_jam_environment(rng)
        jar, toast = np.array(env.objects["jar"]), np.array(env.objects["toast"])
        assert JAM_JAR_REGION.contains(jar[:2]) and JAM_REGION.contains(np.array(env.knife[:2]))
        assert JAM_TOAST_REGION.contains(toast[:2]) and abs(toast[3]) <= JAM_TOAST_YAW
        assert np.linalg.norm(jar[:2] - toast[:2]) > JAR.radius + TOAST.size_x * np.sqrt(0.5)


def test_duration_and_determinism(demos):
    assert 3.5 < np.mean([d.duration for d in demos]) < 7.0
    a, b = jam(1, np.random.default_rng(2)), jam(1, np.random.default_rng(2))
    np.testing.assert_array_equal(a[0].poses, b[0].poses)
    with pytest.raises(ValueError, match="explicit"):
        jam(1)
