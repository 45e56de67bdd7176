"""The FASTRAK model: rate, latency, Table 4.1 errors, tremor."""


import numpy as np
import pytest

from sim.demonstrators.script import MotionScript
from sim.demonstrators.tracker import FASTRAK, TREMOR, Tracker, Tremor, record
from sim.poses import log_map, quaternion_multiply, tool_pose

SILENT = Tracker(
    position_accuracy=0.0,
    orientation_accuracy=0.0,
    position_resolution=0.0,
    orientation_resolution=0.0,
)
STILL_HAND = Tremor(position_amplitude=0.0, orientation_amplitude=0.0)


def _script(duration: float = 2.0) -> MotionScript:
    script = MotionScript(tool_pose([0.3, 0.0, 0.0], 0.0), np.random.default_rng(0))
    script.reach(tool_pose([0.5, 0.1, 0.2], 0.5, 0.3), duration, paced=False)
    return script


def test_table_4_1_constants():
    assert FASTRAK.rate == 30.0
    assert FASTRAK.latency == pytest.approx(0.004)
    assert FASTRAK.position_accuracy == pytest.approx(0.03 * 0.0254)
    assert FASTRAK.orientation_accuracy == pytest.approx(np.radians(0.15))


def test_samples_at_30_hz_showing_the_hand_4_ms_earlier():
    script = _script(2.0)
    poses, labels = record(script, np.random.default_rng(1), SILENT, STILL_HAND)
    assert poses.shape == (61, 7) and labels.shape == (61,)
    times = np.arange(61) / 30.0 - 0.004
    expected = script.trajectory().poses_at(np.clip(times, 0.0, None))
    np.testing.assert_allclose(poses, expected, atol=1e-12)
    assert np.abs(poses[10] - script.trajectory().poses_at(np.array([10 / 30]))[0]).max() > 1e-4


def test_errors_have_the_table_4_1_rms_over_space_and_are_static():
    # A still sensor reads one error (static accuracy is an error of where it is): over many
    # recordings (sensors) that error has Table 4.1's RMS per axis.
    errors, rotations = [], []
    for seed in range(300):
        script = MotionScript(tool_pose([0.3, 0.0, 0.1], 0.0), np.random.default_rng(0))
        script.pause(1.0)
        poses, _ = record(script, np.random.default_rng(seed), FASTRAK, STILL_HAND)
        drift = np.abs(poses[:, :3] - poses[0, :3]).max()
        assert drift < 10 * FASTRAK.position_resolution  # static: only the resolution's jitter
        errors.append(poses[0, :3] - [0.3, 0.0, 0.1])
        rotations.append(log_map(quaternion_multiply(poses[0, 3:], [1.0, 0.0, 0.0, 0.0])))
    np.testing.assert_allclose(np.sqrt(np.mean(np.square(errors), axis=0)),
                               FASTRAK.position_accuracy, rtol=0.2)
    np.testing.assert_allclose(np.sqrt(np.mean(np.square(rotations), axis=0)),
                               FASTRAK.orientation_accuracy, rtol=0.2)


def test_the_static_error_changes_smoothly_along_a_motion():
    script = _script(4.0)
    poses, _ = record(script, np.random.default_rng(2), FASTRAK, STILL_HAND)
    clean, _ = record(script, np.random.default_rng(2), SILENT, STILL_HAND)
    error = poses[:, :3] - clean[:, :3]
    assert np.abs(error).max() > 0.2 * FASTRAK.position_accuracy  # there is an error
    steps = np.linalg.norm(np.diff(error, axis=0), axis=1)
    white = 1.596 * np.sqrt(2.0) * FASTRAK.position_accuracy  # mean 3-D step of white noise
    assert steps.mean() < 0.1 * white  # smooth in space: it adds almost nothing to a path


def test_tremor_is_absent_at_rest_and_present_in_the_hand():
    script = _script(3.0)
    script.pause(0.2)
    rng = np.random.default_rng(3)
    poses, _ = record(script, rng, SILENT, TREMOR)
    smooth, _ = record(script, np.random.default_rng(3), SILENT, STILL_HAND)
    np.testing.assert_allclose(poses[0], smooth[0], atol=1e-12)
    np.testing.assert_allclose(poses[-1], smooth[-1], atol=1e-12)
    wobble = np.abs(poses[20:70, :3] - smooth[20:70, :3]).max()
    assert 2e-5 < wobble < 3 * TREMOR.components * TREMOR.position_amplitude


def test_same_generator_state_same_record():
    a, _ = record(_script(), np.random.default_rng(4))
    b, _ = record(_script(), np.random.default_rng(4))
    c, _ = record(_script(), np.random.default_rng(5))
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)
    np.testing.assert_allclose(np.linalg.norm(a[:, 3:], axis=1), 1.0, atol=1e-12)


def test_a_field_acts_on_the_recording_and_the_lab_map_undoes_it():
    from sim.demonstrators.profiles import LAB, STRESS, TIDY
    from sim.demonstrators.tracker import tracker_from_world, world_from_tracker

    script = _script(2.0)
    plain, _ = record(script, np.random.default_rng(4), profile=LAB)
    distorted, _ = record(script, np.random.default_rng(4), profile=STRESS)
    assert np.abs(distorted[:, :3] - plain[:, :3]).max() > 0.02  # centimetres of field
    turned = log_map(quaternion_multiply(distorted[:, 3:], plain[:, 3:] * [1, -1, -1, -1]))
    assert np.degrees(np.linalg.norm(turned, axis=1)).max() > 2.0  # and degrees of turn
    back = world_from_tracker(distorted, STRESS)
    np.testing.assert_allclose(back[:, :3], plain[:, :3], atol=1e-6)
    assert np.abs(np.abs(np.sum(back[:, 3:] * plain[:, 3:], axis=1)) - 1.0).max() < 1e-9
    np.testing.assert_array_equal(world_from_tracker(plain, TIDY), plain)  # no field
    np.testing.assert_array_equal(world_from_tracker(plain, None), plain)
    np.testing.assert_allclose(tracker_from_world(back, STRESS), distorted, atol=1e-6)


def test_objects_are_measured_with_their_own_errors():
    from sim.demonstrators.profiles import STRESS
    from sim.demonstrators.tracker import measure_objects, scene_objects

    objects = {"B": (0.3, -0.1, 0.0, 0.0), "C": (0.4, 0.1, 0.0, 0.0)}
    draws = [measure_objects(objects, np.random.default_rng(seed)) for seed in range(400)]
    xy = np.array([[m[n][:2] for n in objects] for m in draws]) - [[0.3, -0.1], [0.4, 0.1]]
    np.testing.assert_allclose(np.sqrt(np.mean(xy**2, axis=0)), FASTRAK.position_accuracy,
                               rtol=0.2)
    assert all(m[n][2] == 0.0 for m in draws for n in objects)  # on the table
    yaw = np.array([[m[n][3] for n in objects] for m in draws])
    np.testing.assert_allclose(np.sqrt(np.mean(yaw**2, axis=0)), FASTRAK.orientation_accuracy,
                               rtol=0.2)
    first = measure_objects(objects, np.random.default_rng(0))
    assert first["B"] != first["C"] and np.any(np.abs(np.subtract(first["B"], first["C"])
                                                      - [-0.1, -0.2, 0.0, 0.0]) > 0)
    stressed = measure_objects(objects, np.random.default_rng(0), STRESS)
    assert abs(stressed["B"][0] - first["B"][0]) > 0.005  # the field moves the objects too
    standing = scene_objects(stressed, STRESS)  # an unmapped field: taken off for the scene
    np.testing.assert_allclose(standing["B"], first["B"], atol=1e-6)
    assert scene_objects(first, None) == first


def test_a_mapped_field_is_corrected_in_the_recording_before_anything_learns():
    import dataclasses as dc

    from deduction import Demonstration
    from sim.demonstrators.field import Field
    from sim.demonstrators.profiles import STRESS
    from sim.demonstrators.tracker import corrected, measure_objects

    mapped = dc.replace(STRESS, field=Field(STRESS.field.rms, STRESS.field.wavelength, True))
    script = _script(2.0)
    clean, labels = record(script, np.random.default_rng(5))
    seen, _ = record(script, np.random.default_rng(5), profile=mapped)
    objects = {"B": (0.3, -0.1, 0.0, 0.0)}
    demo = Demonstration(seen, measure_objects(objects, np.random.default_rng(6), mapped), 30.0,
                         labels)
    fixed = corrected(demo, mapped)
    np.testing.assert_allclose(fixed.poses[:, :3], clean[:, :3], atol=1e-6)
    np.testing.assert_allclose(fixed.objects["B"],
                               measure_objects(objects, np.random.default_rng(6))["B"],
                               atol=1e-6)
    assert corrected(demo, STRESS) is demo  # unmapped: the recording stays as read
