"""Resampling a pose trajectory (30 Hz, or any rate) at the RV-2A's command rate.

The dissertation (section 4.1) resamples the generated trajectory at the robot's 7.1 ms
operation control time (about 141 Hz). Here positions are interpolated linearly and quaternions
by slerp between neighbouring samples (:func:`sim.poses.slerp`); poses are 7-vectors
``x, y, z, qw, qx, qy, qz`` (metres, unit quaternions scalar first).
"""

from __future__ import annotations

import numpy as np

from sim.poses import as_poses, slerp

COMMAND_RATE = 141.0  # Hz, 7.1 ms operation control time of the RV-2A, dissertation 4.1


def resample_poses(
    poses: np.ndarray, rate: float, command_rate: float = COMMAND_RATE
) -> tuple[np.ndarray, np.ndarray]:
    """Resample a pose trajectory at ``command_rate``.

    Parameters
    ----------
    poses : array_like, shape (L, 7)
        Poses ``x, y, z, qw, qx, qy, qz`` (metres, unit quaternions) sampled at ``rate``.
    rate : float
        Sampling rate of ``poses``, Hz.
    command_rate : float
        Output rate, Hz.

    Returns
    -------
    times : ndarray, shape (N,)
        ``k / command_rate`` for every ``k`` with ``k / command_rate <= (L - 1) / rate``
        (the last output sample lies at most one command period before the last input).
    resampled : ndarray, shape (N, 7)
        Positions interpolated linearly, quaternions by slerp between neighbouring samples.
    """
    poses = as_poses(poses, "tool poses")
    if poses.ndim != 2 or len(poses) < 2:
        raise ValueError(f"tool poses need at least 2 samples; got shape {np.shape(poses)}")
    if not (rate > 0.0 and command_rate > 0.0):
        raise ValueError(f"rates must be positive; got rate={rate}, command_rate={command_rate}")
    duration = (len(poses) - 1) / rate
    count = int(np.floor(duration * command_rate + 1e-9)) + 1
    times = np.arange(count) / command_rate
    position_in_source = np.minimum(times * rate, len(poses) - 1)
    index = np.minimum(np.floor(position_in_source).astype(int), len(poses) - 2)
    fraction = position_in_source - index
    start, end = poses[index], poses[index + 1]
    positions = start[:, :3] + fraction[:, None] * (end[:, :3] - start[:, :3])
    quaternions = slerp(start[:, 3:], end[:, 3:], fraction)
    return times, np.concatenate([positions, quaternions], axis=1)
