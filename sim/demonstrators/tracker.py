"""What the Polhemus FASTRAK makes of a motion: 30 Hz samples, its latency and its errors,
plus the hand's physiological tremor (tracker v4).

Table 4.1 gives a static accuracy of 0.03 in (0.76 mm) RMS in position and 0.15 degrees RMS
in orientation, a resolution of 0.0002 in and 0.025 degrees, and a latency of 4 ms. That is
the base of every reading, of the held tool and of each object (section 4.2 measured the
vessels with the same tracker: :func:`measure_objects`). Static accuracy is an error of
where the sensor is, not sample-to-sample jitter: each sensor's own smooth function of
position with that RMS per axis (wavelength 0.5 m, assumption), plus white noise at the
resolution; on a standing object it is one draw per demonstration. (v3 modelled it as an
error over time, autoregressive with a 0.5 s correlation: its sample-to-sample steps added
about 5 cm to a 2-cup demonstration's path, which a static error does not.)

A static metal field (``sim.demonstrators.field``, its figures and sources there) is
optional: a profile's ``field`` moves and turns every reading, tool and objects. A lab that
mapped its field corrects every recording before anything learns from it
(:func:`corrected`); a generated trajectory is never corrected.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from deduction import Demonstration
from sim.demonstrators.field import (
    NO_FIELD,
    ObjectPoses,
    distort,
    distort_objects,
    undistort,
    undistort_objects,
)
from sim.demonstrators.profiles import Profile, integer, uniform
from sim.demonstrators.script import MotionScript
from sim.poses import continuous, exp_map, quaternion_multiply

_INCH = 0.0254  # m


@dataclass(frozen=True)
class Tracker:
    """A motion tracker's sampling and errors (defaults: FASTRAK, Table 4.1)."""

    rate: float = 30.0  # Hz, section 4.1
    latency: float = 0.004  # s, Table 4.1
    position_accuracy: float = 0.03 * _INCH  # m RMS per axis, Table 4.1
    orientation_accuracy: float = float(np.radians(0.15))  # rad RMS per axis, Table 4.1
    position_resolution: float = 0.0002 * _INCH  # m, Table 4.1
    orientation_resolution: float = float(np.radians(0.025))  # rad, Table 4.1
    error_wavelength: float = 0.5  # m, assumption: the static error is smooth over tens of cm
    error_waves: int = 3  # plane waves per axis of a sensor's static error


@dataclass(frozen=True)
class Tremor:
    """Physiological hand tremor: a few sinusoids at 8-12 Hz (assumption from the literature
    on postural tremor, ~0.1-0.3 mm at the hand), absent while the tool rests on the table."""

    position_amplitude: float = 0.00015  # m per axis and component (assumption)
    orientation_amplitude: float = float(np.radians(0.08))  # rad per axis and component
    frequency_range: tuple[float, float] = (8.0, 12.0)  # Hz
    components: int = 3
    onset: float = 0.15  # s: tremor fades in after pick-up and out before put-down


FASTRAK = Tracker()
TREMOR = Tremor()


def _tremor(times: np.ndarray, span: tuple[float, float], tremor: Tremor,
            rng: np.random.Generator) -> np.ndarray:
    """Tremor offsets at motion times (s): (N,) -> (N, 6) position (m) and rotation (rad).

    ``span`` is when the hand holds the tool: from the pick-up to the put-down (s)."""
    shape = (tremor.components, 6)
    frequency = rng.uniform(*tremor.frequency_range, size=shape)
    phase = rng.uniform(0.0, 2.0 * np.pi, size=shape)
    amplitude = np.repeat([[tremor.position_amplitude] * 3 + [tremor.orientation_amplitude] * 3],
                          tremor.components, axis=0)
    waves = amplitude * np.sin(2.0 * np.pi * frequency * times[:, None, None] + phase)
    envelope = np.clip(np.minimum(times - span[0], span[1] - times) / tremor.onset, 0.0, 1.0)
    return waves.sum(axis=1) * envelope[:, None]


def _tracker_error(positions: np.ndarray, tracker: Tracker, rng: np.random.Generator
                   ) -> np.ndarray:
    """One sensor's measurement errors at ``positions`` (count, 3) m -> (count, 6): position
    (m), rotation (rad).

    Static accuracy is an error of *where* the sensor is, the same whenever it is there
    (the residual of the tracker's calibration, smooth as the field it corrects): per axis a
    sum of ``error_waves`` plane waves of ``error_wavelength`` in random directions and
    phases, drawn for this sensor and recording, scaled to Table 4.1's RMS over space. It
    stretches a path by about 2 pi RMS / wavelength (0.1 %). On top, white noise at the
    resolution. Draws the waves' directions and phases, then the noise."""
    count = len(positions)
    sigma = np.array([tracker.position_accuracy] * 3 + [tracker.orientation_accuracy] * 3)
    directions = rng.normal(size=(6, tracker.error_waves, 3))
    directions /= np.linalg.norm(directions, axis=2, keepdims=True)
    phases = rng.uniform(0.0, 2.0 * np.pi, size=(6, tracker.error_waves))
    number = 2.0 * np.pi / tracker.error_wavelength
    waves = np.sin(number * np.einsum("lc,awc->law", positions, directions) + phases)
    error = waves.sum(axis=2) * sigma * np.sqrt(2.0 / tracker.error_waves)
    jitter = np.array([tracker.position_resolution] * 3 + [tracker.orientation_resolution] * 3)
    return error + rng.normal(size=(count, 6)) * jitter


def world_from_tracker(poses: np.ndarray, profile: Profile | None) -> np.ndarray:
    """Recorded poses (L, 7) in the world: ``profile``'s tracker field taken off
    (``sim.demonstrators.field.undistort``: positions and orientations). A copy; unchanged
    without a field (None, or a profile without one)."""
    return undistort(poses, NO_FIELD if profile is None else profile.field)


def tracker_from_world(poses: np.ndarray, profile: Profile | None) -> np.ndarray:
    """World poses (L, 7) as ``profile``'s tracker reads them, without noise: its field
    (``sim.demonstrators.field.distort``); the inverse of :func:`world_from_tracker`."""
    return distort(poses, NO_FIELD if profile is None else profile.field)


def _unmapped(profile: Profile | None):
    """``profile``'s field if it is present and not mapped out of its recordings, else none."""
    if profile is None or not profile.field.present or profile.field.mapped:
        return NO_FIELD
    return profile.field


def seen_by_tracker(poses: np.ndarray, profile: Profile | None) -> np.ndarray:
    """World poses (L, 7) as what was learned from ``profile``'s recordings sees them: through
    an unmapped field (``field.distort``); unchanged when there is none or it was mapped."""
    return distort(poses, _unmapped(profile))


def objects_seen_by_tracker(objects: Mapping[str, Sequence[float]], profile: Profile | None
                            ) -> ObjectPoses:
    """World object poses as their sensors read them through an unmapped field (as
    :func:`seen_by_tracker`); unchanged otherwise."""
    return distort_objects(objects, _unmapped(profile))


def measure_objects(objects: Mapping[str, Sequence[float]], rng: np.random.Generator,
                    profile: Profile | None = None, tracker: Tracker = FASTRAK) -> ObjectPoses:
    """The objects' poses (x, y, z, yaw) as their own tracker sensors read them (section 4.2
    measured the vessels with the FASTRAK too): each x and y with its own static error
    (``tracker.position_accuracy`` RMS per axis), each yaw with ``orientation_accuracy``
    RMS, then ``profile``'s field (``field.distort_objects``); z stays the table's (a
    vessel stands on it). Draws three normals per object, in the objects' order."""
    measured = {}
    for name, pose in objects.items():
        x, y, z, yaw = (float(v) for v in pose)
        error = rng.normal(size=3) * np.array([tracker.position_accuracy] * 2
                                              + [tracker.orientation_accuracy])
        measured[name] = (x + float(error[0]), y + float(error[1]), z, yaw + float(error[2]))
    return distort_objects(measured, NO_FIELD if profile is None else profile.field)


def corrected(demonstration: Demonstration, profile: Profile | None) -> Demonstration:
    """``demonstration`` as a lab that mapped its tracker's field uses it: the field taken
    off the tool's poses and off every object (``Field.mapped``); unchanged (the same
    object) when ``profile``'s field is absent or not mapped."""
    if profile is None or not (profile.field.present and profile.field.mapped):
        return demonstration
    return Demonstration(undistort(demonstration.poses, profile.field),
                         undistort_objects(demonstration.objects, profile.field),
                         demonstration.rate, demonstration.labels)


def scene_objects(objects: Mapping[str, Sequence[float]], profile: Profile | None
                  ) -> ObjectPoses:
    """Where the objects of a recording stand in the world, for building the robot's scene:
    a recording of an unmapped field holds the tracker's readings, so the field is taken off
    them (within Table 4.1's accuracy of where they stand); otherwise as given."""
    field = NO_FIELD if profile is None else profile.field
    if field.present and not field.mapped:
        return undistort_objects(objects, field)
    return {name: tuple(float(v) for v in pose) for name, pose in objects.items()}


def artefacts(poses: np.ndarray, profile: Profile, rng: np.random.Generator) -> np.ndarray:
    """A FASTRAK's artefacts near metal: rare spikes and held samples, (L, 7) -> (L, 7).

    A spike moves one sample's position by ``profile.spike_size`` (m) in a random direction;
    a hold repeats the sample before it for ``profile.hold_samples`` samples (the tracker
    sends its last value while the field is disturbed). Their counts are Poisson with the
    profile's rates per sample; the first and last samples are never touched (the start and
    end poses of a demonstration are where its tool rests). No draw when both rates are 0.
    """
    if profile.spike_rate <= 0.0 and profile.hold_rate <= 0.0:
        return poses
    poses = np.array(poses, dtype=np.float64)
    count = len(poses)
    if count < 3:
        return poses
    for _ in range(int(rng.poisson(profile.hold_rate * count))):
        first = int(rng.integers(1, count - 1))
        last = min(first + integer(rng, profile.hold_samples), count - 1)
        poses[first:last] = poses[first - 1]
    for _ in range(int(rng.poisson(profile.spike_rate * count))):
        index = int(rng.integers(1, count - 1))
        direction = rng.normal(size=3)
        poses[index, :3] += direction / max(float(np.linalg.norm(direction)), 1e-12) * uniform(
            rng, profile.spike_size)
    return poses


def record(script: MotionScript, rng: np.random.Generator, tracker: Tracker = FASTRAK,
           tremor: Tremor = TREMOR, profile: Profile | None = None
           ) -> tuple[np.ndarray, np.ndarray]:
    """Sample a scripted motion as the tracker records it.

    Sample ``k`` is taken at ``k / rate`` and shows the hand ``latency`` earlier; its label is
    the action the hand was doing then. Tremor and tracker errors are added; quaternions are
    kept continuous in sign; ``profile``'s field (``sim.demonstrators.field``: position and
    orientation) acts on the reading, and its tracker artefacts (:func:`artefacts`) last.

    Returns
    -------
    poses : numpy.ndarray, shape (L, 7)
        ``x, y, z`` (m), ``qw, qx, qy, qz``.
    labels : numpy.ndarray of str, shape (L,)
    """
    trajectory = script.trajectory()
    count = int(np.floor(trajectory.duration * tracker.rate + 1e-9)) + 1
    motion_times = np.clip(np.arange(count) / tracker.rate - tracker.latency, 0.0, None)
    poses = trajectory.poses_at(motion_times)
    offsets = _tremor(motion_times, script.moving_span(), tremor, rng)
    offsets += _tracker_error(poses[:, :3], tracker, rng)
    positions = poses[:, :3] + offsets[:, :3]
    quaternions = quaternion_multiply(exp_map(offsets[:, 3:]), poses[:, 3:])
    quaternions /= np.linalg.norm(quaternions, axis=1, keepdims=True)
    recorded = np.concatenate([positions, quaternions], axis=1)
    if profile is not None and profile.field.present:
        recorded = distort(recorded, profile.field)
    recorded[:, 3:] = continuous(recorded[:, 3:])
    if profile is not None:
        recorded = artefacts(recorded, profile, rng)
    return recorded, script.labels_at(motion_times)
