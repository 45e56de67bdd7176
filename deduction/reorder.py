"""Generation in another order of ``V*``'s events than its own, as the demonstrations allow
(beyond the dissertation).

In another order, the delicate motions stay exactly as they move with their objects and the
rate stays; only the moves between them are re-planned. A move that joins what ``V*`` joined
(the start to ``V*``'s first event, an event to ``V*``'s next one, ``V*``'s last event to the
end) keeps ``V*``'s time; any other move takes the time its straight length needs at the mean
tool speed of ``V*``'s own moves (:func:`move_speed`), at least :data:`MIN_MOVE_SAMPLES`, so
the trajectory's length changes with the order.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from deduction.demonstration import BACKGROUND, Segment
from deduction.intention import Deduction
from deduction.joins import DEFAULT_JOINS, JOINS, Placement, assemble
from deduction.pieces import check_arguments, checked_pose, end_velocity, join, object_poses
from deduction.precedence import event_indices
from deduction.transform import transform_by_object

MIN_MOVE_SAMPLES = 2  # a re-planned move spans at least this many samples (one in between)
MOTIONS = ("own", "by-position")


@dataclass(frozen=True, eq=False)
class OrderedTrajectory:
    """A generated trajectory with where its delicate motions lie.

    Attributes
    ----------
    poses : ndarray, shape (L', 7)
        At the demonstrations' rate.
    segments : tuple of Segment
        The delicate motions at their samples in ``poses``, on the objects they act on.
    order : tuple of int
        ``V*``'s events in the order done (indices into ``Deduction.events``).
    """

    poses: np.ndarray
    segments: tuple[Segment, ...]
    order: tuple[int, ...]

    @property
    def path_length(self) -> float:
        """Length of the tool's path, metres (sum of the position steps)."""
        return path_length(self.poses)

    @property
    def delicate(self) -> tuple[tuple[int, int], ...]:
        """``(start, end)`` samples of every delicate motion (``segments``), in order."""
        return tuple((seg.start, seg.end) for seg in self.segments)

    @property
    def on_background(self) -> tuple[tuple[int, int], ...]:
        """Those of :attr:`delicate` that act on the background: they stay where ``V*``'s
        tool was in the world, where a new environment may have put a prop (a robot's
        clearance lifts them over it, ``sim.world.clearance.lift_moves``)."""
        return tuple((seg.start, seg.end) for seg in self.segments if seg.obj == BACKGROUND)


def path_length(poses: np.ndarray) -> float:
    """Length of the path of the positions ``poses[:, :3]`` (metres for metres)."""
    return float(np.linalg.norm(np.diff(np.asarray(poses)[:, :3], axis=0), axis=1).sum())


def move_speed(result: Deduction) -> float:
    """Mean tool speed of ``V*``'s own moves (m/s): their path length over their time, the
    moves being every stretch outside the delicate motions from the first to the last sample."""
    poses = np.asarray(result.validating.poses)
    anchors = [0] + [t for seg in result.segments for t in (seg.start, seg.end)] + [len(poses) - 1]
    length = samples = 0.0
    for t0, t1 in zip(anchors[::2], anchors[1::2], strict=True):
        if t1 > t0:
            length += path_length(poses[t0 : t1 + 1])
            samples += t1 - t0
    if samples == 0 or length == 0.0:
        raise ValueError("V* has no moves between its delicate motions: no speed to re-plan at")
    return length / samples * result.rate


def ordered_trajectory(
    result: Deduction,
    objects: Mapping[str, Sequence[float]],
    start: Sequence[float] | np.ndarray,
    end: Sequence[float] | np.ndarray,
    order: Sequence[int | str] | None = None,
    strict: bool = True,
    motions: str = "own",
    joins: str = DEFAULT_JOINS,
) -> OrderedTrajectory:
    """:func:`generate` in ``order``, with where its delicate motions lie (module docstring).

    ``motions="own"``: each event does ``V*``'s own delicate motions on its object.
    ``"by-position"``: the k-th action done (an event, or events ``Precedence.together``
    keeps together) does ``V*``'s k-th action's motions, moved from that action's object to
    this one's: what carries the state of the task (pour k of n tilts further, as the people
    did) stays in its place in the sequence, for actions of one kind on like objects (the
    vessels of pouring); an action that begins on the background keeps its own motions (no
    object carries them elsewhere) and is not counted among them. ``V*``'s order gives the
    same trajectory either way.

    ``joins`` (:mod:`deduction.joins`): ``"own"`` (default) and ``"cubic"`` join pieces on
    different objects by timed moves and fill a gap between pieces on one object with ``V*``'s
    own samples or the Hermite curve; ``"faithful"`` is eq. 3.3 as above, in ``V*``'s order
    exactly :func:`generate`'s ``joins="faithful"`` trajectory.
    """
    if motions not in MOTIONS:
        raise ValueError(f"motions must be one of {MOTIONS}; got {motions!r}")
    if joins not in JOINS:
        raise ValueError(f"joins must be one of {JOINS}; got {joins!r}")
    check_arguments(result, objects)
    start_pose, end_pose = checked_pose(start, "start"), checked_pose(end, "end")
    events = result.events
    order = tuple(range(len(events))) if order is None else event_indices(events, order)
    precedence = result.precedence
    if strict:
        why = precedence.violation(order)
        if why is not None:
            raise ValueError(f"order {list(order)} breaks the learned precedence: {why} "
                             "(strict=False overrides it)")
    members = result.pieces_by_event
    slots = _slots(order, precedence.together, motions,
                   {k for k, e in enumerate(events) if e.obj == BACKGROUND})
    identity = [((k,), (k,)) for k in range(len(events))]
    validating, poses = result.validating, np.asarray(result.validating.poses)
    targets = object_poses(objects, result.object_names, {e.obj for e in events})
    speed = move_speed(result) if slots != identity else 1.0
    if joins != "faithful":
        index = {(seg.start, seg.end): k for k, seg in enumerate(result.segments)}
        placements = [Placement(index[(seg.start, seg.end)],
                                np.asarray(validating.objects[events[motion[0]].obj], float),
                                targets[events[owner[0]].obj], events[owner[0]].obj)
                      for motion, owner in slots for e in motion for seg in members[e]]
        out, segments = assemble(result, placements, start_pose, end_pose, joins,
                                 None if slots == identity else speed)
        return OrderedTrajectory(out, segments, order)
    placed: list[tuple[int, np.ndarray, Segment]] = []  # (new start, piece, its segment)
    cursor, previous = 0, None  # previous slot; None: the start pose
    anchor_pose = start_pose
    for slot in slots:
        motion, owner = slot
        source = np.asarray(validating.objects[events[motion[0]].obj])
        obj = events[owner[0]].obj
        segments = [seg for e in motion for seg in members[e]]
        pieces = [transform_by_object(poses[seg.start : seg.end + 1], source, targets[obj])
                  for seg in segments]
        if _as_validating(previous, slot, len(events)):
            gap = segments[0].start - (0 if previous is None else events[previous[0][-1]].end)
        else:
            gap = _move_samples(anchor_pose, pieces[0][0], speed, result.rate)
        offset = cursor + gap - segments[0].start
        for seg, piece in zip(segments, pieces, strict=True):
            placed.append((seg.start + offset, piece, Segment(seg.start + offset,
                                                              seg.end + offset, obj)))
        cursor, anchor_pose, previous = events[motion[-1]].end + offset, pieces[-1][-1], slot
    if _as_validating(previous, None, len(events)):
        gap = len(poses) - 1 - events[previous[0][-1]].end
    else:
        gap = _move_samples(anchor_pose, end_pose, speed, result.rate)
    out = _assemble(cursor + gap + 1, placed, start_pose, end_pose)
    return OrderedTrajectory(out, tuple(p[2] for p in placed), order)


Slot = tuple[tuple[int, ...], tuple[int, ...]]  # (events whose motions, events whose object)


def _slots(order: tuple[int, ...], together: Sequence[tuple[int, int]], motions: str,
           fixed: set[int] = frozenset()) -> list[Slot]:
    """The places of the trajectory: ``"own"`` one per event, ``"by-position"`` one per
    action (events kept together), the k-th action on a movable object doing ``V*``'s k-th
    such action's motions; an action that begins on the background (``fixed`` events: what
    never moves, e.g. a lift off the table) keeps its own motions, as no object carries them
    to another place."""
    if motions == "own":
        return [((e,), (e,)) for e in order]
    follower = dict(together)

    def actions(sequence: Sequence[int]) -> list[tuple[int, ...]]:
        groups: list[list[int]] = []
        for e in sequence:
            if groups and follower.get(groups[-1][-1]) == e:
                groups[-1].append(e)
            else:
                groups.append([e])
        return [tuple(g) for g in groups]

    done, own = actions(order), actions(sorted(order))
    if sorted(done) != sorted(own):
        raise ValueError(f"order {list(order)} splits an action of V* (events kept together: "
                         f"{list(together)}); by-position motions need whole actions")
    movable = iter([a for a in own if a[0] not in fixed])
    return [(a, a) if a[0] in fixed else (next(movable), a) for a in done]


def _as_validating(previous: Slot | None, following: Slot | None, count: int) -> bool:
    """Whether the move from ``previous`` to ``following`` slot (None: the start or the end)
    is one ``V*`` made: the same motions on their own objects, consecutive in ``V*``."""
    if previous is not None and previous[0] != previous[1]:
        return False
    if following is not None and following[0] != following[1]:
        return False
    before = -1 if previous is None else previous[0][-1]
    after = count if following is None else following[0][0]
    return after == before + 1


def _move_samples(p0: np.ndarray, p1: np.ndarray, speed: float, rate: float) -> int:
    """Samples a re-planned move from ``p0`` to ``p1`` spans: its straight length at ``speed``."""
    distance = float(np.linalg.norm(np.asarray(p1)[:3] - np.asarray(p0)[:3]))
    return max(MIN_MOVE_SAMPLES, int(np.ceil(distance / speed * rate)))


def _assemble(length: int, placed: Sequence[tuple[int, np.ndarray, Segment]],
              start_pose: np.ndarray, end_pose: np.ndarray) -> np.ndarray:
    """Pieces at their samples, joined by Hermite moves; quaternions renormalised."""
    out = np.empty((length, 7))
    previous_end, previous_pose, previous_velocity = 0, start_pose, np.zeros(7)
    for first, piece, _ in placed:
        join(out, previous_end, first, previous_pose, previous_velocity,
              piece[0], end_velocity(piece, 0))  # fmt: skip
        out[first : first + len(piece)] = piece
        previous_end, previous_pose = first + len(piece) - 1, piece[-1]
        previous_velocity = end_velocity(piece, -1)
    join(out, previous_end, length - 1, previous_pose, previous_velocity, end_pose, np.zeros(7))
    out[:, 3:] /= np.linalg.norm(out[:, 3:], axis=1, keepdims=True)
    return out
