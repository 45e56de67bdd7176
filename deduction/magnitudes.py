"""Plausible magnitudes of a recording: the unit and convention slips a hand-made file has.

Two levels. **Absurd** values are refused wherever a recording comes in (the loaders,
``deduce``, ``generate``; a ``Demonstration`` itself holds any finite number): no
tool-handling recording has a position a kilometre from the tracker (:data:`ABSURD_POSITION`)
or a yaw of a thousand radians (:data:`ABSURD_YAW`, beyond any angle in radians or degrees);
such numbers (1e308 m) only overflow the deduction's arithmetic.

**Likely mistakes** are what the command line (``python -m deduction``) checks in the files it
reads, each reported in one line that names the fix (:func:`unit_findings`):

- a position beyond :data:`ROOM_SPAN` (20 m) is refused: no tracker's room is that large,
  millimetres are (the layout is metres: divide by 1000); one beyond :data:`TABLE_SPAN` (3 m,
  beyond a long-range FASTRAK's calibrated 1.8 m) is warned (centimetres?);
- an object yaw beyond 2π is refused: degrees (multiply by π/180);
- quaternions whose rests turn about a tilted axis, but about the vertical when read
  x, y, z, w (:func:`rests_look_scalar_last`), are warned: scalar-last order where w, x, y, z
  is expected;
- after the deduction, an ``E*/L`` above :data:`HIGH_ERROR` is warned (:func:`error_warning`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

ABSURD_POSITION = 1e3  # m from the tracker's origin: refused everywhere
ABSURD_YAW = 1e3  # rad: beyond any angle in radians or degrees (360)
ROOM_SPAN = 20.0  # m: no tracker's room is larger; the command line refuses farther positions
# m: the command line warns beyond; a long-range FASTRAK transmitter is calibrated up to 1.8 m
# (Day et al., J. Biomech. 33:1039, 2000)
TABLE_SPAN = 3.0
YAW_SPAN = 2 * math.pi * (1 + 1e-9)  # rad: a yaw beyond one turn is taken for degrees
# A tool's rests differ by a turn about the vertical (rests_look_scalar_last): turns of more
# than REST_TURN count; as read, an axis tilted more than WRONG_TILT is wrong; read x,y,z,w,
# all within RIGHT_TILT is right. Measured on the virtual people (docs/recordings.md): right
# order at most 1.6 deg of tilt, scalar-last about 70 deg (tests/benchmarks/recording_mistakes.py).
REST_TURN = np.radians(10.0)
WRONG_TILT = np.radians(20.0)
RIGHT_TILT = np.radians(5.0)
# E*/L of the virtual people: 0.02-0.42 (tidy 0.02-0.12, lab 0.13-0.42; 3 sets of 4 per task
# and profile, tests/benchmarks/recording_mistakes.py); unrelated random walks give ~0.8, the
# scalar-last recordings of issue 28 gave 0.8-1.25.
HIGH_ERROR = 0.6


def absurd_position(positions: np.ndarray) -> int | None:
    """Index of the first row of ``positions`` (N, 3) farther than :data:`ABSURD_POSITION`
    from the origin, else None."""
    far = np.flatnonzero(np.abs(np.asarray(positions, dtype=np.float64)).max(axis=-1)
                         > ABSURD_POSITION)
    return int(far[0]) if far.size else None


def absurd_demonstration(demo: object) -> str | None:
    """Why a ``deduction.Demonstration`` has an absurd position or yaw (module docstring), or
    None; the message names the sample or object."""
    poses = np.asarray(demo.poses)  # type: ignore[attr-defined]
    sample = absurd_position(poses[:, :3])
    if sample is not None:
        return absurd_message(f"sample {sample} has a position",
                              float(np.abs(poses[sample, :3]).max()), "m")
    for name, pose in demo.objects.items():  # type: ignore[attr-defined]
        found = absurd_object(name, np.asarray(pose, dtype=np.float64))
        if found:
            return found
    return None


def absurd_object(name: str, pose: np.ndarray) -> str | None:
    """Why an object pose (x, y, z, yaw) is absurd, naming the object, or None."""
    if absurd_position(np.asarray(pose)[None, :3]) is not None:
        return absurd_message(f"object {name!r} has a position", float(np.abs(pose[:3]).max()),
                              "m")
    if abs(float(pose[3])) > ABSURD_YAW:
        return absurd_message(f"object {name!r} has a yaw of", float(pose[3]), "rad")
    return None


def absurd_message(what: str, value: float, unit: str) -> str:
    """The refusal of an absurd position (``unit`` "m") or yaw ("rad"), naming ``what``."""
    if unit == "m":
        return (f"{what} {value:.6g} m from the origin, beyond {ABSURD_POSITION:g} m: not a "
                "position in metres of a tool-handling recording")
    return (f"{what} {value:.6g} rad, beyond {ABSURD_YAW:g} rad: not an angle in radians "
            "(nor in degrees)")


def _turns(quaternions: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(angle, tilt of the axis from the vertical), rad, of the relative rotation of every
    pair of the w, x, y, z quaternions (N, 4)."""
    q = np.asarray(quaternions, dtype=np.float64)
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    i, j = np.triu_indices(len(q), k=1)
    a, b = q[i], q[j] * [1.0, -1.0, -1.0, -1.0]  # q_i and the conjugate of q_j
    w = a[:, 0] * b[:, 0] - np.sum(a[:, 1:] * b[:, 1:], axis=1)
    v = a[:, :1] * b[:, 1:] + b[:, :1] * a[:, 1:] + np.cross(a[:, 1:], b[:, 1:])
    sine = np.linalg.norm(v, axis=1)
    angle = 2.0 * np.arctan2(sine, np.abs(w))
    tilt = np.arccos(np.clip(np.abs(v[:, 2]) / np.maximum(sine, 1e-300), 0.0, 1.0))
    return angle, tilt


def rests_look_scalar_last(rests: np.ndarray) -> bool:
    """Whether the tool's resting orientations look read in the wrong quaternion order.

    ``rests`` (N, 4) are the tool's quaternions where it rests on the table (the first and
    last sample of every recording), w, x, y, z as read. A tool set down on a table turns
    only about the vertical from one rest to another, whatever the tracker's sensor mount (a
    tool offset multiplies on the right and cancels; a frame that keeps the vertical keeps
    the axes vertical). So when rests differ by a clear turn (:data:`REST_TURN`), the turns'
    axes tilt from the vertical by more than :data:`WRONG_TILT` as read, and read x, y, z, w
    they are all within :data:`RIGHT_TILT` of it, the columns are scalar-last.
    """
    q = np.asarray(rests, dtype=np.float64)
    if len(q) < 2:
        return False
    angle, tilt = _turns(q)
    swapped_angle, swapped_tilt = _turns(q[:, [3, 0, 1, 2]])
    clear, swapped_clear = angle > REST_TURN, swapped_angle > REST_TURN
    if not clear.any() or not swapped_clear.any():
        return False
    return bool(tilt[clear].max() > WRONG_TILT and swapped_tilt[swapped_clear].max() < RIGHT_TILT)


def unit_findings(source: str, poses: np.ndarray, objects: dict[str, Sequence[float]],
                  side: str) -> tuple[list[str], list[str]]:
    """(refusals, warnings) of the likely unit mistakes of one recording: positions and yaws
    (module docstring; the quaternion order is judged over all recordings,
    :func:`scalar_last_warning`).

    Parameters
    ----------
    source : str
        The pose file as the message names it.
    poses : ndarray, shape (L, 7)
        Tool poses as read, x, y, z (m), qw, qx, qy, qz.
    objects : dict of name -> (x, y, z, yaw)
        Object poses as read (m, rad).
    side : str
        Where the objects were read from (the side file, or ``source``).
    """
    refusals, warnings = position_findings(source, poses)
    refusals += object_findings(side, objects)
    return refusals, warnings


def position_findings(source: str, poses: np.ndarray) -> tuple[list[str], list[str]]:
    """(refusals, warnings) of the tool positions (L, 7 or 3) of one recording, metres."""
    refusals: list[str] = []
    warnings: list[str] = []
    positions = np.asarray(poses)[:, :3]
    reach = float(np.abs(positions).max())
    sample = int(np.argmax(np.abs(positions).max(axis=1)))
    if reach > ROOM_SPAN:
        refusals.append(f"{source}: sample {sample} has a coordinate of {reach:.6g} m, beyond "
                        f"{ROOM_SPAN:g} m: millimetres? positions are metres (divide by 1000)")
    elif reach > TABLE_SPAN:
        warnings.append(f"{source}: sample {sample} has a coordinate of {reach:.4g} m, beyond "
                        f"{TABLE_SPAN:g} m of a tracker's reach: centimetres or millimetres? "
                        "positions are metres")
    return refusals, warnings


def object_findings(side: str, objects: dict[str, Sequence[float]]) -> list[str]:
    """Refusals of the object poses (x, y, z, yaw) read from ``side``: metres, radians."""
    refusals: list[str] = []
    for name, (x, y, z, yaw) in objects.items():
        far = max(abs(x), abs(y), abs(z))
        if far > ROOM_SPAN:
            refusals.append(f"{side}: object {name!r} has a coordinate of {far:.6g} m, beyond "
                            f"{ROOM_SPAN:g} m: millimetres? positions are metres (divide by "
                            "1000)")
        if abs(yaw) > YAW_SPAN:
            refusals.append(f"{side}: object {name!r} has yaw {yaw:.6g}, beyond 2π: degrees? "
                            "yaw is in radians (multiply by π/180)")
    return refusals


def scalar_last_warning(rests: np.ndarray, sources: Sequence[str]) -> str | None:
    """The warning of quaternions that look scalar-last (:func:`rests_look_scalar_last`)."""
    if not rests_look_scalar_last(rests):
        return None
    return (f"{', '.join(sources[:3])}{', ...' if len(sources) > 3 else ''}: the quaternions "
            "look scalar-last (x,y,z,w): the tool's rests turn about a tilted axis as read, "
            "about the vertical read x,y,z,w; the layout is qw,qx,qy,qz (move the last "
            "quaternion column to the front)")


def error_warning(error: float, scores: Iterable[float]) -> str | None:
    """The warning of an ``E*/L`` far above the virtual people's, else None."""
    if not error > HIGH_ERROR:
        return None
    lowest = min(scores, default=error)
    return (f"E*/L = {error:.3g} (best demonstration {lowest:.3g}) is far above the "
            f"0.02-0.42 the virtual people give (warned above {HIGH_ERROR:g}): check the units "
            "(metres, radians), the quaternion order (qw first), --frame and --tool-offset, "
            "and that the demonstrations do the same task")
