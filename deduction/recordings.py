"""Bringing a researcher's own tracker recording into the deduction's frame and rate.

Three steps, in this order (all optional):

1. **Tool offset** ``O = (x, y, z, qw, qx, qy, qz)``, the tool's pose in the sensor's frame,
   right-multiplied: ``T_tool = T_sensor ⊗ O``, i.e. ``p = p_s + R(q_s) o``, ``q = q_s ⊗ q_o``.
2. **Frame** ``F``, the tracker frame's pose in the robot (world) frame, left-multiplied on tool
   poses, ``T = F ⊗ T_tool``, and on object poses: ``p = R(q_f) p_o + t_f`` and the new yaw is
   the heading of the object's x axis after the rotation. Objects carry only a yaw, so ``F``
   must keep the vertical vertical: its rotation maps +z to +z or -z (a tracker mounted with z
   down is fine), within ``VERTICAL_TOLERANCE``.
3. **Resampling** to another rate: times ``t_0 + k / rate`` from the first to the last
   recorded time, positions interpolated linearly, quaternions by spherical linear
   interpolation (slerp), labels from the nearest recorded sample. The recorded times may be
   uneven (jitter, dropped samples): they are interpolated onto the uniform grid.

Quaternions are scalar first (``qw, qx, qy, qz``) throughout; the rotation algebra is
:class:`scipy.spatial.transform.Rotation` and its :class:`~scipy.spatial.transform.Slerp`.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from deduction.demonstration import Demonstration

VERTICAL_TOLERANCE = 1e-3  # |1 - |R_zz||: how far a frame may tilt the vertical, unitless
MIN_RESAMPLED = 2  # samples a resampled recording must keep


def _rotations(quaternions: np.ndarray):
    """scipy rotations of w-first quaternions, shape (..., 4) flattened to (N,); scipy is
    imported only when a recording is transformed (the command line starts without it)."""
    from scipy.spatial.transform import Rotation

    return Rotation.from_quat(np.asarray(quaternions, dtype=np.float64).reshape(-1, 4),
                              scalar_first=True)


def _pose(pose: Sequence[float] | np.ndarray, what: str) -> np.ndarray:
    values = np.asarray(pose, dtype=np.float64)
    if values.shape != (7,) or not np.isfinite(values).all():
        raise ValueError(f"{what} must be 7 finite numbers x,y,z,qw,qx,qy,qz; got {pose!r}")
    norm = float(np.linalg.norm(values[3:]))
    if abs(norm - 1.0) > 1e-2:
        raise ValueError(f"{what} has a quaternion of norm {norm:.6g}, not a unit quaternion")
    return np.concatenate([values[:3], values[3:] / norm])


def with_tool_offset(demo: Demonstration, offset: Sequence[float] | np.ndarray) -> Demonstration:
    """Tool poses from sensor poses: ``T_sensor ⊗ offset`` per sample (module docstring, 1).

    Parameters
    ----------
    demo : Demonstration
        Sensor poses, metres.
    offset : array_like, shape (7,)
        The tool's pose in the sensor frame: metres, unit quaternion.
    """
    o = _pose(offset, "the tool offset")
    poses = np.asarray(demo.poses)
    out = np.empty_like(poses)
    sensor = _rotations(poses[:, 3:])
    out[:, :3] = poses[:, :3] + sensor.apply(o[:3])
    out[:, 3:] = (sensor * _rotations(o[3:])).as_quat(scalar_first=True)
    return Demonstration(out, demo.objects, demo.rate, demo.labels)


def in_frame(demo: Demonstration, frame: Sequence[float] | np.ndarray) -> Demonstration:
    """Tool and object poses in the robot frame, given the tracker frame's pose ``frame`` there.

    Parameters
    ----------
    demo : Demonstration
        Poses in the tracker frame, metres.
    frame : array_like, shape (7,)
        The tracker frame's pose in the robot frame: metres, a unit quaternion whose rotation
        maps +z to +z or -z.

    Raises
    ------
    ValueError
        When the frame tilts the vertical (object yaws would be meaningless).
    """
    f = _pose(frame, "the frame")
    turn = _rotations(f[3:])
    rotation = turn.as_matrix()[0]
    if abs(1.0 - abs(rotation[2, 2])) > VERTICAL_TOLERANCE:
        raise ValueError(
            f"the frame turns +z to {np.round(rotation[:, 2], 4).tolist()}, off the vertical by "
            f"{math.degrees(math.acos(min(1.0, abs(rotation[2, 2])))):.3g} deg; objects carry "
            "only a yaw, so the frame's rotation must map +z to +z or -z"
        )
    poses = np.asarray(demo.poses)
    out = np.empty_like(poses)
    out[:, :3] = poses[:, :3] @ rotation.T + f[:3]
    out[:, 3:] = (turn * _rotations(poses[:, 3:])).as_quat(scalar_first=True)
    objects = {}
    for name, (x, y, z, yaw) in demo.objects.items():
        position = rotation @ np.array([x, y, z]) + f[:3]
        heading = rotation @ np.array([math.cos(yaw), math.sin(yaw), 0.0])
        objects[name] = (*(float(v) for v in position), math.atan2(heading[1], heading[0]))
    return Demonstration(out, objects, demo.rate, demo.labels)


def resampled(demo: Demonstration, rate: float, times: np.ndarray | None = None
              ) -> Demonstration:
    """The recording at ``rate`` Hz: linear positions, slerp quaternions (module docstring, 3).

    Parameters
    ----------
    demo : Demonstration
        The recording, shape (L, 7) at ``demo.rate``.
    rate : float
        The new rate, Hz.
    times : ndarray, shape (L,), optional
        The recorded sample times, s, increasing but possibly uneven (a tracker's jitter,
        ``deduction.io.load_recording_csv``); None: ``k / demo.rate``.

    Returns
    -------
    Demonstration
        ``floor(duration · rate) + 1`` samples at times ``t_0 + k / rate`` s (the duration
        from the first to the last recorded time); objects unchanged.
    """
    if not math.isfinite(rate) or rate <= 0:
        raise ValueError(f"the resampling rate must be a positive number of Hz; got {rate}")
    uniform = times is None
    if uniform:
        times = np.arange(demo.length) / demo.rate
    times = np.asarray(times, dtype=np.float64)
    if times.shape != (demo.length,) or not np.all(np.diff(times) > 0):
        raise ValueError(f"times must be {demo.length} increasing sample times, s")
    duration = float(times[-1] - times[0])
    count = math.floor(duration * rate + 1e-9) + 1
    if count < MIN_RESAMPLED:
        raise ValueError(
            f"a recording of {duration:.3g} s keeps {count} sample at {rate} Hz; "
            f"needs at least {MIN_RESAMPLED}"
        )
    new_times = np.minimum(times[0] + np.arange(count) / rate, times[-1])
    poses = np.asarray(demo.poses)
    out = np.empty((count, 7))
    for k in range(3):
        out[:, k] = np.interp(new_times, times, poses[:, k])
    from scipy.spatial.transform import Slerp

    slerp = Slerp(times, _rotations(poses[:, 3:]))
    out[:, 3:] = slerp(new_times).as_quat(scalar_first=True)
    labels = None
    if demo.labels is not None and uniform:
        nearest = np.clip(np.rint(new_times * demo.rate).astype(np.int64), 0, demo.length - 1)
        labels = np.asarray(demo.labels)[nearest]
    elif demo.labels is not None:
        after = np.clip(np.searchsorted(times, new_times), 0, demo.length - 1)
        before = np.clip(after - 1, 0, demo.length - 1)
        closer = np.abs(times[before] - new_times) <= np.abs(times[after] - new_times)
        labels = np.asarray(demo.labels)[np.where(closer, before, after)]
    return Demonstration(out, demo.objects, rate, labels)
