"""The FASTRAK model: rate, latency, Table 4.1 errors, tremor."""

import dataclasses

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


def test_errors_have_the_table_4_1_rms():
    script = MotionScript(tool_pose([0.3, 0.0, 0.1], 0.0), np.random.default_rng(0))
    script.pause(200.0)  # still, so what is recorded is the error alone
    poses, _ = record(script, np.random.default_rng(2), FASTRAK, STILL_HAND)
    position_rms = np.sqrt(np.mean((poses[:, :3] - [0.3, 0.0, 0.1]) ** 2, axis=0))
    np.testing.assert_allclose(position_rms, FASTRAK.position_accuracy, rtol=0.25)
    rotation = log_map(quaternion_multiply(poses[:, 3:], [1.0, 0.0, 0.0, 0.0]))
    np.testing.assert_allclose(
        np.sqrt(np.mean(rotation**2, axis=0)), FASTRAK.orientation_accuracy, rtol=0.25
    )
    steps = np.linalg.norm(np.diff(poses[:, :3], axis=0), axis=1)
    white = 1.596 * np.sqrt(2.0) * FASTRAK.position_accuracy  # mean 3-D step of white noise
    assert steps.mean() < 0.5 * white  # the static error varies slowly: not jitter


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


def test_the_lab_map_of_the_field_undoes_its_distortion():
    from sim.demonstrators.profiles import LAB, TIDY
    from sim.demonstrators.tracker import distortion, world_from_tracker

    rng = np.random.default_rng(4)
    world = np.column_stack([rng.uniform(0.1, 0.6, 200), rng.uniform(-0.4, 0.4, 200),
                             rng.uniform(0.0, 0.3, 200), np.ones(200), np.zeros((200, 3))])
    recorded = world.copy()
    recorded[:, :3] += distortion(world[:, :3], LAB.distortion, LAB.distortion_wavelength)
    assert np.abs(recorded[:, :3] - world[:, :3]).max() > 0.02  # centimetres of distortion
    corrected = world_from_tracker(recorded, LAB)
    assert np.abs(corrected[:, :3] - world[:, :3]).max() < 1e-5
    np.testing.assert_array_equal(corrected[:, 3:], recorded[:, 3:])
    np.testing.assert_array_equal(world_from_tracker(recorded, TIDY), recorded)  # no field
    np.testing.assert_array_equal(world_from_tracker(recorded, None), recorded)
    from sim.demonstrators.tracker import tracker_from_world

    np.testing.assert_array_equal(tracker_from_world(world, LAB), recorded)  # the field itself
    np.testing.assert_array_equal(tracker_from_world(world, None), world)
    round_trip = world_from_tracker(tracker_from_world(world, LAB), LAB)
    assert np.abs(round_trip[:, :3] - world[:, :3]).max() < 1e-6
    too_strong = dataclasses.replace(LAB, distortion=0.2)  # gradient > 1: no inverse
    with pytest.raises(ValueError, match="cannot be inverted"):
        world_from_tracker(recorded, too_strong)
