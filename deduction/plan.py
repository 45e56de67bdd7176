"""The allowed order of ``V*``'s events with the shortest tool path in a new environment.

People chose the arbitrary order of Table 4.6 because it was shorter; here the allowed orders
(:class:`deduction.precedence.Precedence`) are generated in the new environment
(:func:`deduction.reorder.ordered_trajectory`) and the shortest path wins. Exact over every
allowed order while there are at most :data:`EXACT_ORDERS` of them (every order of 6 free
events); beyond, a documented heuristic: greedy (the nearest allowed next event), then
swaps of neighbouring events while one shortens the path, never worse than ``V*``'s order.
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from deduction.pieces import object_poses
from deduction.reorder import OrderedTrajectory, ordered_trajectory
from deduction.transform import transform_by_object

if TYPE_CHECKING:
    from deduction.intention import Deduction

EXACT_ORDERS = 720  # 6!: generating 720 trajectories takes well under a second here


@dataclass(frozen=True, eq=False)
class OrderPlan:
    """The planned order and what it saves.

    Attributes
    ----------
    order : tuple of int
        Event indices in the order to do them.
    trajectory : OrderedTrajectory
        The trajectory generated in that order.
    path_length, validating_path_length : float
        Tool path length of the planned order and of ``V*``'s order in this environment, m.
    exact : bool
        Whether every allowed order was tried.
    candidates : int
        Orders generated.
    """

    order: tuple[int, ...]
    trajectory: OrderedTrajectory
    path_length: float
    validating_path_length: float
    exact: bool
    candidates: int


def plan_order(
    result: Deduction,
    objects: Mapping[str, Sequence[float]],
    start: Sequence[float] | np.ndarray,
    end: Sequence[float] | np.ndarray,
    motions: str = "own",
) -> OrderPlan:
    """The allowed order with the shortest tool path (module docstring); ties keep the earlier
    order in lexicographic order, so ``V*``'s order wins a tie."""
    validating = ordered_trajectory(result, objects, start, end, None, True, motions)
    best, tried = validating, 1
    precedence = result.precedence
    orders = list(itertools.islice(precedence.allowed_orders(), EXACT_ORDERS + 1))
    exact = len(orders) <= EXACT_ORDERS
    if exact:
        for order in orders[1:]:
            candidate = ordered_trajectory(result, objects, start, end, order, True, motions)
            tried += 1
            if candidate.path_length < best.path_length:
                best = candidate
    else:
        best, tried = _heuristic(result, objects, start, end, motions, validating)
    return OrderPlan(best.order, best, best.path_length, validating.path_length, exact, tried)


def _heuristic(result, objects, start, end, motions, validating):
    """Greedy nearest allowed next event, then neighbour swaps while one shortens the path."""
    precedence = result.precedence
    count = len(result.events)
    needs = [{a for a, b in precedence.before if b == e} for e in range(count)]
    follower = dict(precedence.together)
    spans = _event_positions(result, objects)
    order, position, tried = [], np.asarray(validating.poses)[0, :3], 0
    while len(order) < count:
        if order and order[-1] in follower:
            chosen = follower[order[-1]]
        else:
            ready = [e for e in range(count) if e not in order and needs[e] <= set(order)]
            chosen = min(ready, key=lambda e: float(np.linalg.norm(spans[e][0] - position)))
        order.append(chosen)
        position = spans[chosen][1]
    best = ordered_trajectory(result, objects, start, end, order, True, motions)
    tried += 1
    if validating.path_length <= best.path_length:
        best = validating
    improved = True
    while improved:
        improved = False
        for k in range(count - 1):
            swapped = list(best.order)
            swapped[k], swapped[k + 1] = swapped[k + 1], swapped[k]
            if precedence.violation(swapped) is not None:
                continue
            candidate = ordered_trajectory(result, objects, start, end, swapped, True, motions)
            tried += 1
            if candidate.path_length < best.path_length:
                best, improved = candidate, True
    return best, tried


def _event_positions(result, objects) -> list[tuple[np.ndarray, np.ndarray]]:
    """Each event's first and last tool position once moved with its object into ``objects``
    (its first piece's first sample of ``V*``, its last piece's last), by event."""
    poses, validating = np.asarray(result.validating.poses), result.validating
    targets = object_poses(objects, result.object_names, {e.obj for e in result.events})
    spans = []
    for event, inside in zip(result.events, result.pieces_by_event, strict=True):
        ends = poses[[inside[0].start, inside[-1].end]]
        moved = transform_by_object(ends, np.asarray(validating.objects[event.obj], float),
                                    targets[event.obj])
        spans.append((moved[0, :3], moved[1, :3]))
    return spans
