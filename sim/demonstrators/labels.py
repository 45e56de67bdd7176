"""Ground truth from per-sample labels: the ordered actions of a demonstration.

A label is ``"<action>:<object>"`` (``"pour:B"``, ``"scoop:C"``, ``"stir:B"``,
``"scoop:jar"``, ``"spread:toast"``) or ``""`` for none. The object of a label is the real
thing acted on; in coffee-making the jars C, D, E are not objects of the demonstrations but
the background (section 4.3), which :func:`deduction_object` maps them to.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from deduction import BACKGROUND, Demonstration, Segment
from sim.world.props import COFFEE_JARS

ACTIONS = ("pour", "scoop", "stir", "spread")


@dataclass(frozen=True)
class Action:
    """One labelled action: inclusive sample range, what was done and to which thing."""

    start: int
    end: int
    action: str
    target: str


def parse_label(label: str) -> tuple[str, str]:
    """``"pour:B"`` -> ``("pour", "B")``; refuses anything else but ``""``."""
    action, colon, target = label.partition(":")
    if not colon or action not in ACTIONS or not target:
        raise ValueError(f"label {label!r} is not '<action>:<object>' with an action of "
                         f"{', '.join(ACTIONS)}")
    return action, target


def label_runs(labels: np.ndarray) -> list[Action]:
    """Maximal runs of equal non-empty labels, in order.

    Parameters
    ----------
    labels : numpy.ndarray of str, shape (L,)
    """
    labels = np.asarray(labels, dtype=np.str_)
    runs: list[Action] = []
    start = 0
    for index in range(1, len(labels) + 1):
        if index == len(labels) or labels[index] != labels[start]:
            if labels[start]:
                runs.append(Action(start, index - 1, *parse_label(str(labels[start]))))
            start = index
    return runs


def actions(demonstration: Demonstration) -> list[tuple[str, str]]:
    """The ordered ground truth, e.g. ``[("pour", "C"), ("pour", "B")]``."""
    if demonstration.labels is None:
        raise ValueError("the demonstration has no labels (not from a virtual demonstrator?)")
    return [(run.action, run.target) for run in label_runs(demonstration.labels)]


def deduction_object(target: str, object_names: tuple[str, ...]) -> str:
    """The object a deduction should find for an action on ``target``.

    ``target`` itself when it is an object of the demonstration; the background for the
    fixed coffee jars C, D, E.
    """
    if target in object_names:
        return target
    if target in COFFEE_JARS:
        return BACKGROUND
    raise ValueError(f"label object {target!r} is neither an object of the demonstration "
                     f"({', '.join(object_names)}) nor a fixed coffee jar")


def ground_truth_segments(demonstration: Demonstration) -> list[Segment]:
    """Labelled actions as deduction segments, on the objects the deduction sees."""
    if demonstration.labels is None:
        raise ValueError("the demonstration has no labels (not from a virtual demonstrator?)")
    names = demonstration.object_names
    return [Segment(run.start, run.end, deduction_object(run.target, names))
            for run in label_runs(demonstration.labels)]
