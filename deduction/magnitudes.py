"""Plausible magnitudes of a recording: the unit and convention slips a hand-made file has.

Two levels. **Absurd** values are refused everywhere (``Demonstration``, the loaders,
``generate``): no tool-handling recording has a position a kilometre from the tracker
(:data:`ABSURD_POSITION`) or a yaw of a thousand radians (:data:`ABSURD_YAW`, beyond any angle
in radians or degrees); such numbers (1e308 m) only overflow the deduction's arithmetic.

**Likely mistakes** are what the command line (``python -m deduction``) checks in the files it
reads, each reported in one line that names the fix (:func:`unit_findings`):

- a position beyond :data:`ROOM_SPAN` (20 m) is refused: no tracker's room is that large,
  millimetres are (the layout is metres: divide by 1000); one beyond :data:`TABLE_SPAN` (3 m,
  the reach of a long-range FASTRAK is 1.8 m, DESIGN.md) is warned (centimetres?);
- an object yaw beyond 2π is refused: degrees (multiply by π/180);
- quaternions whose last column keeps one sign in every sample while the first column takes
  both (:func:`looks_scalar_last`) are warned: x, y, z, w order where w, x, y, z is expected;
- after the deduction, an ``E*/L`` above :data:`HIGH_ERROR` is warned (:func:`error_warning`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence

import numpy as np

ABSURD_POSITION = 1e3  # m from the tracker's origin: refused everywhere
ABSURD_YAW = 1e3  # rad: beyond any angle in radians or degrees (360)
ROOM_SPAN = 20.0  # m: no tracker's room is larger; the command line refuses farther positions
TABLE_SPAN = 3.0  # m: the command line warns beyond (long-range FASTRAK reach 1.8 m, DESIGN.md)
YAW_SPAN = 2 * math.pi * (1 + 1e-9)  # rad: a yaw beyond one turn is taken for degrees
SIGN_NOISE = 0.05  # a quaternion column "takes both signs" only beyond +-this
# E*/L of the virtual people: tidy 0.03-0.15, lab 0.1-0.35 (measured on pouring, coffee and
# jam, docs/recordings.md); scalar-last quaternions gave 0.8-1.25 (issue 28).
HIGH_ERROR = 0.5


def absurd_position(positions: np.ndarray) -> int | None:
    """Index of the first row of ``positions`` (N, 3) farther than :data:`ABSURD_POSITION`
    from the origin, else None."""
    far = np.flatnonzero(np.abs(np.asarray(positions, dtype=np.float64)).max(axis=-1)
                         > ABSURD_POSITION)
    return int(far[0]) if far.size else None


def absurd_message(what: str, value: float, unit: str) -> str:
    """The refusal of an absurd position (``unit`` "m") or yaw ("rad"), naming ``what``."""
    if unit == "m":
        return (f"{what} is {value:.6g} m from the origin, beyond {ABSURD_POSITION:g} m: not a "
                "position in metres of a tool-handling recording")
    return (f"{what} is {value:.6g} rad, beyond {ABSURD_YAW:g} rad: not an angle in radians "
            "(nor in degrees)")


def looks_scalar_last(quaternions: np.ndarray) -> bool:
    """Whether w, x, y, z quaternions (N, 4) look like x, y, z, w read in the wrong order.

    A tracker's scalar part keeps one sign (its SDK keeps w >= 0, or the tool never turns
    half a turn from the sensor's reference), while a vector part changes sign as the tool
    tilts one way and the other. So: the last column keeps one sign (within
    :data:`SIGN_NOISE`) with a typical size of a scalar (median above 0.5), and the first
    column takes both signs beyond the noise.
    """
    q = np.asarray(quaternions, dtype=np.float64)
    first, last = q[:, 0], q[:, -1]
    last_one_sign = bool(np.all(last >= -SIGN_NOISE) or np.all(last <= SIGN_NOISE))
    first_both = bool(first.min() < -SIGN_NOISE and first.max() > SIGN_NOISE)
    return last_one_sign and first_both and float(np.median(np.abs(last))) > 0.5


def unit_findings(source: str, poses: np.ndarray, objects: dict[str, Sequence[float]],
                  side: str) -> tuple[list[str], list[str]]:
    """(refusals, warnings) of the likely unit mistakes of one recording (module docstring).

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
    for name, (x, y, z, yaw) in objects.items():
        far = max(abs(x), abs(y), abs(z))
        if far > ROOM_SPAN:
            refusals.append(f"{side}: object {name!r} has a coordinate of {far:.6g} m, beyond "
                            f"{ROOM_SPAN:g} m: millimetres? positions are metres (divide by "
                            "1000)")
        if abs(yaw) > YAW_SPAN:
            refusals.append(f"{side}: object {name!r} has yaw {yaw:.6g}, beyond 2π: degrees? "
                            "yaw is in radians (multiply by π/180)")
    if looks_scalar_last(np.asarray(poses)[:, 3:]):
        warnings.append(f"{source}: the quaternions look scalar-last (x,y,z,w): the last column "
                        "keeps one sign in every sample while qw changes sign; the layout is "
                        "qw,qx,qy,qz (move the last column to the front)")
    return refusals, warnings


def error_warning(error: float, scores: Iterable[float]) -> str | None:
    """The warning of an ``E*/L`` far above the virtual people's, else None."""
    if not error > HIGH_ERROR:
        return None
    lowest = min(scores, default=error)
    return (f"E*/L = {error:.3g} (best demonstration {lowest:.3g}) is far above the "
            f"0.03-0.35 the virtual people give (warned above {HIGH_ERROR:g}): check the units "
            "(metres, radians), the quaternion order (qw first), --frame and --tool-offset, "
            "and that the demonstrations do the same task")
