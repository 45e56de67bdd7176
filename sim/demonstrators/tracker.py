"""What the Polhemus FASTRAK makes of a motion: 30 Hz samples, its latency and its errors,
plus the hand's physiological tremor.

Table 4.1 gives a static accuracy of 0.03 in RMS in position and 0.15 degrees RMS in
orientation, a resolution of 0.0002 in and 0.025 degrees, and a latency of 4 ms. Static
accuracy is an error that changes slowly with where the sensor is (field distortion), not
sample-to-sample jitter, so it is modelled as a first-order autoregressive error with that
RMS per axis and a correlation time of half a second (assumption), plus white noise at the
resolution.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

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
    error_correlation_time: float = 0.5  # s, assumption (slowly varying static error)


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


def _tracker_error(count: int, tracker: Tracker, rng: np.random.Generator) -> np.ndarray:
    """Measurement errors of ``count`` samples, (count, 6): position (m), rotation (rad)."""
    sigma = np.array([tracker.position_accuracy] * 3 + [tracker.orientation_accuracy] * 3)
    keep = np.exp(-1.0 / (tracker.rate * tracker.error_correlation_time))
    innovation = rng.normal(size=(count, 6)) * sigma * np.sqrt(1.0 - keep**2)
    error = np.empty((count, 6))
    error[0] = rng.normal(size=6) * sigma
    for k in range(1, count):
        error[k] = keep * error[k - 1] + innovation[k]
    jitter = np.array([tracker.position_resolution] * 3 + [tracker.orientation_resolution] * 3)
    return error + rng.normal(size=(count, 6)) * jitter


# The fixed distortion field's plane waves: (unit wave direction, phase in rad) per axis; the
# values are arbitrary but fixed (one lab, one field), three waves per axis.
_WAVES = tuple(
    tuple((np.array(direction, dtype=np.float64) / np.linalg.norm(direction), phase)
          for direction, phase in axis)
    for axis in (
        (((1.0, 0.3, 0.2), 0.4), ((-0.4, 1.0, 0.1), 2.1), ((0.6, -0.7, 0.5), 4.0)),
        (((0.2, 1.0, -0.3), 1.3), ((1.0, -0.5, 0.2), 5.2), ((-0.7, -0.6, 0.4), 3.1)),
        (((0.8, 0.8, 0.3), 0.9), ((-1.0, 0.2, 0.4), 2.7), ((0.3, -1.0, -0.2), 5.9)),
    ))


def distortion(positions: np.ndarray, rms: float, wavelength: float) -> np.ndarray:
    """The fixed field distortion of a tracker near metal at ``positions``, (L, 3) -> (L, 3) m.

    Per axis a sum of three plane waves of ``wavelength`` (m) with fixed directions and
    phases, scaled to ``rms`` (m) per axis over space.
    """
    positions = np.asarray(positions, dtype=np.float64)
    error = np.zeros_like(positions)
    if rms <= 0.0:
        return error
    number = 2.0 * np.pi / wavelength
    for axis, waves in enumerate(_WAVES):
        for direction, phase in waves:
            error[:, axis] += np.sin(number * positions @ direction + phase)
    return error * rms * np.sqrt(2.0 / len(_WAVES[0]))


CALIBRATION_TOLERANCE = 1e-7  # m: world_from_tracker iterates until no position moves more
CALIBRATION_MAX_ITERATIONS = 100  # a field whose gradient nears 1 cannot be inverted this way


def world_from_tracker(poses: np.ndarray, profile: Profile | None) -> np.ndarray:
    """Recorded tool poses (L, 7) in the world, with the lab's map of the field distortion.

    A lab whose tracker works near metal maps the field once (the metal does not move) and
    corrects what it commands the robot with; this is that correction for ``profile``'s field
    (:func:`distortion`): the world position ``q`` with ``q + distortion(q) = p`` for each
    recorded position ``p``, by fixed-point iteration until no position moves more than
    CALIBRATION_TOLERANCE (the lab field's gradient is at most about 0.6, so each step
    shrinks the error at least by that). Orientations and the tracker's other errors are
    left as recorded; without a distortion (``tidy``, None) the poses come back unchanged (a
    copy). A field too strong to invert this way raises ValueError.
    """
    poses = np.array(poses, dtype=np.float64)
    if profile is None or profile.distortion <= 0.0:
        return poses
    recorded = poses[:, :3].copy()
    world = recorded.copy()
    for _ in range(CALIBRATION_MAX_ITERATIONS):
        step = recorded - distortion(world, profile.distortion, profile.distortion_wavelength)
        moved = float(np.abs(step - world).max(initial=0.0))
        world = step
        if moved <= CALIBRATION_TOLERANCE:
            poses[:, :3] = world
            return poses
    raise ValueError(f"the {profile.name} tracker field ({profile.distortion} m RMS, "
                     f"wavelength {profile.distortion_wavelength} m) cannot be inverted by "
                     f"fixed-point iteration: it is too strong for its wavelength")


def tracker_from_world(poses: np.ndarray, profile: Profile | None) -> np.ndarray:
    """World tool poses (L, 7) as ``profile``'s tracker would place them: each position moved
    by the field distortion (:func:`distortion`), orientations unchanged, no noise; the
    inverse of :func:`world_from_tracker` (to CALIBRATION_TOLERANCE). A copy; unchanged
    without a distortion (``tidy``, None)."""
    poses = np.array(poses, dtype=np.float64)
    if profile is None or profile.distortion <= 0.0:
        return poses
    poses[:, :3] += distortion(poses[:, :3], profile.distortion, profile.distortion_wavelength)
    return poses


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
    kept continuous in sign; ``profile``'s tracker artefacts (:func:`artefacts`) last.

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
    offsets += _tracker_error(count, tracker, rng)
    positions = poses[:, :3] + offsets[:, :3]
    quaternions = quaternion_multiply(exp_map(offsets[:, 3:]), poses[:, 3:])
    quaternions /= np.linalg.norm(quaternions, axis=1, keepdims=True)
    if profile is not None and profile.distortion > 0.0:
        positions = positions + distortion(poses[:, :3], profile.distortion,
                                           profile.distortion_wavelength)
    recorded = np.concatenate([positions, continuous(quaternions)], axis=1)
    if profile is not None:
        recorded = artefacts(recorded, profile, rng)
    return recorded, script.labels_at(motion_times)
