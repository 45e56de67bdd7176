"""Generation of a trajectory for a new environment (eqs. 3.1-3.3, docs/method.md), in ``V*``'s
order of events or, beyond the dissertation, in another order the demonstrations allow
(:mod:`deduction.reorder`)."""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from deduction.intention import Deduction
from deduction.joins import DEFAULT_JOINS, JOINS
from deduction.pieces import check_arguments, checked_pose, end_velocity, join, object_poses
from deduction.reorder import ordered_trajectory
from deduction.transform import transform_by_object


def generate(
    result: Deduction,
    objects: Mapping[str, Sequence[float]],
    start: Sequence[float] | np.ndarray,
    end: Sequence[float] | np.ndarray,
    order: Sequence[int | str] | None = None,
    strict: bool = True,
    joins: str = DEFAULT_JOINS,
) -> np.ndarray:
    """A tool-pose trajectory doing the deduced intention in a new environment.

    Parameters
    ----------
    result : Deduction
        The output of :func:`deduction.deduce`.
    objects : Mapping[str, (x, y, z, yaw)]
        Object poses of the new environment (metres, radians); the background may be omitted.
    start, end : array_like, shape (7,)
        Tool pose at the first and the last sample, where it is at rest.
    order : sequence of int or str, optional
        ``V*``'s events (indices into ``result.events``, or object names one event acts on) in
        the order to do them; None is ``V*``'s order exactly. See :func:`ordered_trajectory`.
    strict : bool
        Refuse an order that breaks ``result.precedence``; False overrides it on purpose.
    joins : str
        How the pieces are joined (:mod:`deduction.joins`, docs/method.md): ``"own"``
        (default) timed moves between pieces on different objects, ``V*``'s own samples moved
        with the object between pieces on one object; ``"cubic"`` the same with the Hermite
        curve over ``V*``'s time between pieces on one object; ``"faithful"`` eq. 3.3, Hermite
        curves over ``V*``'s sample times everywhere (the chapter-4 reproductions' form).

    Returns
    -------
    ndarray, shape (L_V*, 7) (``"faithful"`` in ``V*``'s order), else (L', 7)
        Poses at the demonstrations' rate: each delicate motion of ``V*`` moved with its object,
        joined as ``joins`` says; quaternions renormalised.

    Raises
    ------
    TypeError
        ``result`` not a Deduction, ``objects`` not a mapping, a pose not real numbers.
    DemonstrationError
        A ``ValueError`` naming the pose (``start``, ``end``) or object that is wrong.
    ValueError
        An order that names an unknown event, drops or repeats one, or (``strict``) breaks
        the precedence, naming the event or the pair.
    """
    check_arguments(result, objects)
    if joins not in JOINS:
        raise ValueError(f"joins must be one of {JOINS}; got {joins!r}")
    if order is not None or joins != "faithful":
        return ordered_trajectory(result, objects, start, end, order, strict,
                                  joins=joins).poses
    start_pose, end_pose = checked_pose(start, "start"), checked_pose(end, "end")
    validating = result.validating
    poses = np.asarray(validating.poses)
    length = len(poses)
    segments = result.segments
    targets = object_poses(objects, result.object_names, {seg.obj for seg in segments})
    out = np.empty((length, 7))
    previous_end, previous_pose, previous_velocity = 0, start_pose, np.zeros(7)
    for segment in segments:
        piece = transform_by_object(
            poses[segment.start : segment.end + 1],
            np.asarray(validating.objects[segment.obj]),
            targets[segment.obj],
        )
        join(out, previous_end, segment.start, previous_pose, previous_velocity,
              piece[0], end_velocity(piece, 0))  # fmt: skip
        out[segment.start : segment.end + 1] = piece
        previous_end, previous_pose = segment.end, piece[-1]
        previous_velocity = end_velocity(piece, -1)
    join(out, previous_end, length - 1, previous_pose, previous_velocity, end_pose, np.zeros(7))
    out[:, 3:] /= np.linalg.norm(out[:, 3:], axis=1, keepdims=True)
    return out
