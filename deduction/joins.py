"""Joins between the moved pieces of a generated trajectory, beyond eq. 3.3 (docs/method.md,
"Generation for a new environment" and deviation 11).

``joins="faithful"`` is eq. 3.3: every gap between two pieces is a cubic Hermite curve over
``V*``'s own samples there, so where two adjacent pieces act on objects that moved differently
the tool jumps in one sample. The other two forms assemble the pieces in sequence
(:func:`assemble`), with another number of samples:

- between two pieces on different objects (the background included), and from the start pose
  and to the end pose, a **timed move**: the Hermite curve of eq. 3.3 with the pieces' end
  velocities, over at least ``V*``'s own time there (or the re-planned time of another order)
  and at least the time its speed and acceleration need to stay within :data:`MOVE_SPEED`,
  :data:`MOVE_ACCELERATION`, :data:`TURN_SPEED` and :data:`TURN_ACCELERATION`
  (:func:`bounded_move_samples`); its tilt never exceeds the largest tilt of ``V*``'s own
  moves (:func:`carry_tilt_limit`, :func:`cap_tilt`), so a tool that carries contents keeps
  them in transit;
- between two pieces on one object that follow each other in ``V*``: ``"own"`` puts ``V*``'s
  own samples of the gap there, moved with that object (the gap of a pour that the deduction
  cut in two keeps the pour's peak), ``"cubic"`` the faithful Hermite curve over ``V*``'s time.

Either way a timed move begins where ``V*``'s tool left the object, not where the deduction's
piece ends: each piece is first widened by ``V*``'s samples next to it during which the tool
stays within :data:`STAY_RADIUS` (horizontally) of where the piece ends or begins
(:func:`stays`), moved with the piece's object. A pour that the deduction closes before the
granules flow, or opens after the vessel began to tip, keeps what ``V*`` did over the vessel.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from deduction.demonstration import BACKGROUND, Segment
from deduction.intention import Deduction
from deduction.moves import hermite_curve
from deduction.pieces import end_velocity
from deduction.transform import transform_by_object

JOINS = ("own", "cubic", "faithful")
DEFAULT_JOINS = "own"  # measured on the robot: docs/method.md, deviation 11
# Bounds of a timed move: about the 99th percentiles of the tidy virtual people (pour-2-same,
# coffee-1, jam at 30 Hz: 1.1-1.8 m/s, 10-22 m/s^2, 2.7-13 rad/s, 30-160 rad/s^2), a move at
# a person's pace; the robot's retiming (sim.robot.retiming) slows it where its joints need.
MOVE_SPEED = 1.5  # m/s, largest tool speed of a timed move (beyond its end velocities)
MOVE_ACCELERATION = 15.0  # m/s^2, largest tool acceleration of a timed move
TURN_SPEED = 10.0  # rad/s, largest turning speed of a timed move (beyond its end velocities)
TURN_ACCELERATION = 100.0  # rad/s^2, largest turning acceleration of a timed move
MAX_MOVE_TIME = 20.0  # s, longest timed move (a bound for the search, never reached in practice)
STAY_RADIUS = 0.02  # m: the lab people's vessel drifts up to 1.4 cm while it tips back over a
# vessel, and their tool travels 1-2 cm per sample (30 Hz) once it leaves (pour-3-arbitrary's V*)
UP_AXIS = 2  # the tool frame's +z points up when the tool is upright (vessel A's axis)
_CHECKS_PER_SAMPLE = 4  # a move's speed and acceleration are checked this often per sample


@dataclass(frozen=True)
class Placement:
    """One delicate motion of ``V*`` placed in the generated trajectory.

    Attributes
    ----------
    segment : int
        Index into ``Deduction.segments`` (whose samples of ``V*`` are moved).
    source, target : ndarray, shape (4,)
        The pose ``(x, y, z, yaw)`` it is moved from (in ``V*``'s environment) and to.
    obj : str
        The object it acts on in the new trajectory.
    """

    segment: int
    source: np.ndarray
    target: np.ndarray
    obj: str

    def follows_on_one_object(self, previous: Placement | None) -> bool:
        """Whether this comes right after ``previous`` in ``V*``, moved the same way."""
        return (previous is not None and self.segment == previous.segment + 1
                and self.obj == previous.obj and np.array_equal(self.source, previous.source)
                and np.array_equal(self.target, previous.target))


def tilts(quaternions: np.ndarray) -> np.ndarray:
    """Angle between the tool's +z axis and world +z, rad; shape (..., 4) -> (...)."""
    x, y = quaternions[..., 1], quaternions[..., 2]
    norm = np.sum(quaternions * quaternions, axis=-1)
    return np.arccos(np.clip(1.0 - 2.0 * (x * x + y * y) / norm, -1.0, 1.0))


def cap_tilt(quaternions: np.ndarray, limits: np.ndarray) -> np.ndarray:
    """Quaternions turned towards upright, about a horizontal axis, until their tilt is at most
    ``limits`` (rad, one per quaternion); those within it unchanged. Shapes (n, 4), (n,)."""
    q = np.array(quaternions, dtype=np.float64)
    q /= np.linalg.norm(q, axis=1, keepdims=True)
    excess = tilts(q) - limits
    for index in np.flatnonzero(excess > 1e-12):
        w, x, y, z = q[index]
        axis_z = np.array([2 * (x * z + w * y), 2 * (y * z - w * x), 1 - 2 * (x * x + y * y)])
        turn = np.cross(axis_z, [0.0, 0.0, 1.0])  # tool axis x world up: turns it up
        size = np.linalg.norm(turn)
        turn = turn / size if size > 1e-9 else np.array([1.0, 0.0, 0.0])
        half = 0.5 * excess[index]
        r = np.concatenate([[np.cos(half)], np.sin(half) * turn])  # r ⊗ q, world frame
        q[index] = [r[0] * w - r[1] * x - r[2] * y - r[3] * z,
                    r[0] * x + r[1] * w + r[2] * z - r[3] * y,
                    r[0] * y - r[1] * z + r[2] * w + r[3] * x,
                    r[0] * z + r[1] * y - r[2] * x + r[3] * w]
    return q


def stays(result: Deduction) -> tuple[tuple[int, int], ...]:
    """Each delicate motion of ``V*`` widened by the tool's stay at its object: the samples
    ``(first, last)`` of ``V*``, one per ``result.segments``.

    Before a piece, the run of ``V*``'s samples next to it whose horizontal tool position lies
    within :data:`STAY_RADIUS` of the piece's first sample; after it, likewise of its last.
    A widening never enters another piece, nor the stay after the piece before it. A piece on
    the background (``V*``'s lift-off from its own rest place) is not widened: there is no object
    to stay at, and a widening onto the table would carry the tool along it.
    """
    poses = np.asarray(result.validating.poses)
    segments = result.segments

    def near(k: int, boundary: int) -> bool:
        return float(np.linalg.norm(poses[k, :2] - poses[boundary, :2])) <= STAY_RADIUS

    out: list[tuple[int, int]] = []
    for index, seg in enumerate(segments):
        first, last = seg.start, seg.end
        if seg.obj == BACKGROUND:  # no object to stay at (V*'s lift-off from its own rest)
            out.append((first, last))
            continue
        floor = out[-1][1] + 1 if out else 0
        ceiling = segments[index + 1].start - 1 if index + 1 < len(segments) else len(poses) - 1
        while first > floor and near(first - 1, seg.start):
            first -= 1
        while last < ceiling and near(last + 1, seg.end):
            last += 1
        out.append((first, last))
    return tuple(out)


def carry_tilt_limit(result: Deduction) -> float:
    """The largest tilt (rad) of ``V*``'s own moves: its samples outside every delicate motion
    widened by its stays (:func:`stays`) and outside the gaps between two delicate motions on
    one object (the stretches a timed move replaces); the tilt at ``V*``'s first and last
    sample when there are none."""
    poses = np.asarray(result.validating.poses)
    inside = np.zeros(len(poses), dtype=bool)
    segments = result.segments
    for index, (seg, (first, last)) in enumerate(zip(segments, stays(result), strict=True)):
        inside[first : last + 1] = True
        if index + 1 < len(segments) and segments[index + 1].obj == seg.obj:
            inside[seg.end : segments[index + 1].start + 1] = True
    outside = poses[~inside, 3:] if (~inside).any() else poses[[0, -1], 3:]
    return float(tilts(outside).max())


def bounded_move_samples(p0: np.ndarray, v0: np.ndarray, p1: np.ndarray, v1: np.ndarray,
                         rate: float, minimum: int = 1) -> int:
    """The fewest samples ``h >= minimum`` of a Hermite move from ``(p0, v0)`` to ``(p1, v1)``
    (poses (7,), velocities per sample) whose speeds stay within the move bounds (or the
    end speeds, if higher) and whose accelerations within theirs, at ``rate`` Hz.

    Turning speed is ``2 |dq/dt|`` of the quaternion components (exact for unit quaternions).
    """
    coefficients = np.stack([p0, v0, p1, v1])

    def fits(h: int) -> bool:
        tau = np.linspace(0.0, 1.0, _CHECKS_PER_SAMPLE * h + 1)[:, None]
        t2 = tau * tau
        velocity = np.hstack([(6 * t2 - 6 * tau) / h, 3 * t2 - 4 * tau + 1, (6 * tau - 6 * t2) / h,
                              3 * t2 - 2 * tau]) @ coefficients * rate
        acceleration = np.hstack([(12 * tau - 6) / h**2, (6 * tau - 4) / h, (6 - 12 * tau) / h**2,
                                  (6 * tau - 2) / h]) @ coefficients * rate**2
        ends = np.abs(np.stack([v0, v1])) * rate
        speed_limit = max(MOVE_SPEED, float(np.linalg.norm(ends[:, :3], axis=1).max()))
        turn_limit = max(TURN_SPEED, 2.0 * float(np.linalg.norm(ends[:, 3:], axis=1).max()))
        return bool(np.linalg.norm(velocity[:, :3], axis=1).max() <= speed_limit * 1.001
                    and 2 * np.linalg.norm(velocity[:, 3:], axis=1).max() <= turn_limit * 1.001
                    and np.linalg.norm(acceleration[:, :3], axis=1).max() <= MOVE_ACCELERATION
                    and 2 * np.linalg.norm(acceleration[:, 3:], axis=1).max()
                    <= TURN_ACCELERATION)

    low, ceiling = max(int(minimum), 1), max(int(minimum), int(MAX_MOVE_TIME * rate))
    if fits(low):
        return low
    high = low
    while high < ceiling and not fits(high):  # grow until it fits, then halve the interval
        low, high = high, min(2 * high, ceiling)
    while high - low > 1:
        middle = (low + high) // 2
        low, high = (low, middle) if fits(middle) else (middle, high)
    return high


def timed_move(p0: np.ndarray, v0: np.ndarray, p1: np.ndarray, v1: np.ndarray, rate: float,
               minimum: int, tilt_limit: float) -> np.ndarray:
    """The samples strictly between ``p0`` and ``p1`` of a timed move (module docstring),
    shape (h - 1, 7), tilt capped at ``max(tilt_limit, the ends' tilts blended along)``."""
    h = bounded_move_samples(p0, v0, p1, v1, rate, minimum)
    inner = hermite_curve(p0, v0, p1, v1, 0, h)[1:-1]
    if len(inner):
        tau = np.arange(1, h) / h
        ends = tilts(np.stack([p0[3:], p1[3:]]))
        limits = np.maximum(tilt_limit, (1.0 - tau) * ends[0] + tau * ends[1])
        inner[:, 3:] = cap_tilt(inner[:, 3:], limits)
    return inner


def _same_hemisphere(pose: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """``pose`` with its quaternion negated if it points away from ``reference``'s."""
    if float(np.dot(pose[3:], reference[3:])) < 0.0:
        return np.concatenate([pose[:3], -pose[3:]])
    return pose


def _replanned(p0: np.ndarray, p1: np.ndarray, speed: float | None, rate: float) -> int:
    """Samples a move ``V*`` did not make takes at least: its straight length at ``speed``."""
    if speed is None:
        return 1
    return max(1, int(np.ceil(float(np.linalg.norm(p1[:3] - p0[:3])) / speed * rate)))


def assemble(result: Deduction, placements: Sequence[Placement], start: np.ndarray,
             end: np.ndarray, joins: str, speed: float | None = None
             ) -> tuple[np.ndarray, tuple[Segment, ...]]:
    """The trajectory of ``placements`` in sequence with the joins ``"own"`` or ``"cubic"``.

    Parameters
    ----------
    result : Deduction
    placements : sequence of Placement
        The delicate motions in the order done.
    start, end : ndarray, shape (7,)
        Checked tool poses at rest at the first and the last sample.
    joins : str
        ``"own"`` or ``"cubic"`` (module docstring).
    speed : float, optional
        Where ``V*`` made no such move (another order), a move takes at least the time its
        straight length needs at this tool speed (m/s, ``deduction.reorder.move_speed``), then
        what the bounds need; None: the bounds alone.

    Returns
    -------
    poses : ndarray, shape (L', 7)
        At the demonstrations' rate, quaternions renormalised.
    segments : tuple of Segment
        The delicate motions at their samples in ``poses``, widened by their stays where a
        timed move meets them (with ``"own"`` one per run of pieces on one object joined by
        ``V*``'s own samples).
    """
    if joins not in ("own", "cubic"):
        raise ValueError(f"assemble joins pieces 'own' or 'cubic'; got {joins!r}")
    poses, segments = np.asarray(result.validating.poses), result.segments
    rate, limit, widened = float(result.rate), carry_tilt_limit(result), stays(result)
    chunks: list[np.ndarray] = []
    placed: list[Segment] = []
    count, previous = 1, None

    def span(index: int) -> tuple[int, int]:
        """``V*``'s samples of placement ``index``: its piece, widened by its stays where a
        timed move meets it."""
        placement, seg = placements[index], segments[placements[index].segment]
        first, last = widened[placement.segment]
        if index > 0 and placement.follows_on_one_object(placements[index - 1]):
            first = seg.start
        if index + 1 < len(placements) and placements[index + 1].follows_on_one_object(
                placement):
            last = seg.end
        return first, last

    spans = [span(index) for index in range(len(placements))]
    anchor = start if not placements else _same_hemisphere(
        start, transform_by_object(poses[spans[0][0]][None], placements[0].source,
                                   placements[0].target)[0])
    chunks.append(anchor[None])
    velocity = np.zeros(7)
    for index, (placement, (first, last)) in enumerate(zip(placements, spans, strict=True)):
        previous_last = spans[index - 1][1] if index else 0
        piece = transform_by_object(poses[first : last + 1], placement.source,
                                    placement.target)
        if placement.follows_on_one_object(previous):
            if joins == "own":
                inner = transform_by_object(poses[previous_last + 1 : first], placement.source,
                                            placement.target)
            else:
                inner = hermite_curve(anchor, velocity, piece[0], end_velocity(piece, 0), 0,
                                      first - previous_last)[1:-1]
        else:
            if previous is None and placement.segment == 0:
                natural = first
            elif previous is not None and placement.segment == previous.segment + 1:
                natural = first - previous_last
            else:
                natural = _replanned(anchor, piece[0], speed, rate)
            inner = timed_move(anchor, velocity, piece[0], end_velocity(piece, 0), rate,
                               natural, limit)
        chunks += [inner, piece]
        start_sample = count + len(inner)
        if joins == "own" and placement.follows_on_one_object(previous):
            start_sample = placed.pop().start  # one delicate run with V*'s own samples between
        count += len(inner) + len(piece)
        placed.append(Segment(start_sample, count - 1, placement.obj))
        anchor, velocity, previous = piece[-1], end_velocity(piece, -1), placement
    if previous is not None and previous.segment == len(segments) - 1:
        natural = len(poses) - 1 - spans[-1][1]
    else:
        natural = _replanned(anchor, end, speed, rate)
    end = _same_hemisphere(end, anchor)
    chunks += [timed_move(anchor, velocity, end, np.zeros(7), rate, natural, limit), end[None]]
    out = np.vstack(chunks)
    out[:, 3:] /= np.linalg.norm(out[:, 3:], axis=1, keepdims=True)
    return out, tuple(placed)
