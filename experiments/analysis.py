"""Measurements on trajectories and labels that the experiments report (numpy only).

Nothing here imports the simulator: tool-pose arrays and ground-truth label arrays in,
numbers out.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from deduction import BACKGROUND, Segment

Action = tuple[str, str]  # (action, object), e.g. ("pour", "B")


def tilt_angle(poses: np.ndarray) -> np.ndarray:
    """Angle between the tool's +z axis and world +z, in degrees.

    Parameters
    ----------
    poses : ndarray, shape (L, 7)
        Tool poses ``x, y, z, qw, qx, qy, qz`` (unit quaternions).

    Returns
    -------
    ndarray, shape (L,)
        0 for an upright tool, 90 for a tool lying on its side, 180 upside down.
    """
    q = np.asarray(poses, dtype=np.float64)[:, 3:7]
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    zz = 1.0 - 2.0 * (q[:, 1] ** 2 + q[:, 2] ** 2)  # R[2, 2] of the rotation
    return np.degrees(np.arccos(np.clip(zz, -1.0, 1.0)))


def path_length(poses: np.ndarray) -> float:
    """Length of the tool's path in metres: the sum of the distances between samples."""
    positions = np.asarray(poses, dtype=np.float64)[:, :3]
    return float(np.linalg.norm(np.diff(positions, axis=0), axis=1).sum())


def label_runs(labels: Sequence[str] | np.ndarray) -> list[tuple[int, int, str]]:
    """Maximal runs of equal non-empty labels as inclusive ``(start, end, label)``."""
    labels = np.asarray(labels, dtype=np.str_)
    runs: list[tuple[int, int, str]] = []
    start = 0
    for index in range(1, len(labels) + 1):
        if index == len(labels) or labels[index] != labels[start]:
            if labels[start]:
                runs.append((start, index - 1, str(labels[start])))
            start = index
    return runs


def _split(label: str) -> Action:
    action, _, obj = label.partition(":")
    if not obj:
        raise ValueError(f"label {label!r} is not '<action>:<object>'")
    return action, obj


def action_sequence(labels: Sequence[str] | np.ndarray) -> tuple[Action, ...]:
    """The ordered ground-truth actions of a demonstration, e.g. (("pour","C"), ("pour","B")).

    Consecutive runs of the same label (a pause inside one pour) count once.
    """
    actions: list[Action] = []
    for _, _, label in label_runs(labels):
        action = _split(label)
        if not actions or actions[-1] != action:
            actions.append(action)
    return tuple(actions)


def object_order(labels: Sequence[str] | np.ndarray) -> tuple[str, ...]:
    """The objects acted on, in order (a repeated action on one object counts each time)."""
    return tuple(obj for _, obj in action_sequence(labels))


def acting_events(events: Sequence[Segment], labels: Sequence[str] | np.ndarray,
                  min_share: float = 0.5) -> tuple[Segment, ...]:
    """The derived events that cover an action of the validating demonstration.

    An event counts when at least ``min_share`` of its samples carry a non-empty ground-truth
    label in the validating demonstration ``V*``; this drops the short pieces that untouched
    objects pick up where the tool rests at the start and end (measured here). The event's
    object is the one the deduction chose, right or wrong.
    """
    labels = np.asarray(labels, dtype=np.str_)
    kept = []
    for event in events:
        window = labels[event.start : event.end + 1]
        if window.size and np.mean(window != "") >= min_share:
            kept.append(event)
    return tuple(kept)


def derived_order(events: Sequence[Segment], labels: Sequence[str] | np.ndarray) -> tuple[str, ...]:
    """Objects of the acting events in order, consecutive repeats merged, background kept."""
    order: list[str] = []
    for event in acting_events(events, labels):
        if not order or order[-1] != event.obj:
            order.append(event.obj)
    return tuple(order)


def merged_order(order: Sequence[str]) -> tuple[str, ...]:
    """``order`` with consecutive repeats merged (to compare with ``derived_order``)."""
    merged: list[str] = []
    for obj in order:
        if not merged or merged[-1] != obj:
            merged.append(obj)
    return tuple(merged)


def expected_derived_order(labels: Sequence[str] | np.ndarray,
                           background_objects: Sequence[str] = ()) -> tuple[str, ...]:
    """What ``derived_order`` should be for a correct deduction of ``labels``' task.

    Objects in ``background_objects`` (the fixed coffee jars C, D, E) are reported by the
    deduction as the background object, so they are renamed ``background`` here.
    """
    renamed = [BACKGROUND if obj in background_objects else obj for obj in object_order(labels)]
    return merged_order(renamed)


def strictly_found(events: Sequence[Segment], labels: Sequence[str] | np.ndarray,
                   expected: Sequence[str], background_objects: Sequence[str] = ()) -> bool:
    """The intention found strictly: ``derived_order`` is ``expected`` and, in addition, no
    derived event of the validating demonstration names an object it does not act on (a
    wrong vessel, jar or toast). Background pieces (where the tool rests) are allowed.

    Parameters
    ----------
    events : sequence of Segment
        The deduction's merged events of V*.
    labels : array of str, shape (L,)
        V*'s ground-truth labels.
    expected : sequence of str
        The derived order a correct deduction gives (``expected_derived_order``).
    background_objects : sequence of str
        Objects the deduction sees as the background (coffee jars).
    """
    if derived_order(events, labels) != tuple(expected):
        return False
    acted = set(expected_derived_order(labels, background_objects))
    return all(event.obj == BACKGROUND or event.obj in acted for event in events)
