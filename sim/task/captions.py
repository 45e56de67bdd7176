"""Caption lines of the videos: what the tool is doing at each moment of an execution.

Events come as inclusive sample ranges of the executed tool trajectory with a text
(``(start, end, "pour into C")``): from a demonstration's labels (:func:`label_events`) or,
for a generated trajectory, from the deduction's segments (:func:`segment_events`). The
execution plays the trajectory after :data:`sim.task.replay.SETTLE_BEFORE` seconds of holding
still and, slowed down for the joint speeds, ``time_scale`` times slower;
:func:`execution_captions` turns sample ranges into the captions of the frame clock.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from deduction import BACKGROUND
from sim.demonstrators.labels import label_runs
from sim.world.render import Caption

Event = tuple[int, int, str]  # inclusive sample range of the tool trajectory, caption text

_ACTION_TEXT = {"pour": "pour into {}", "scoop": "scoop from {}", "stir": "stir in {}",
                "spread": "spread jam on {}"}
# What a delicate motion on an object is in each task, when no labels say it (segments of a
# deduction: the object only). Coffee's B is where the spoon is emptied and then stirs.
_SEGMENT_TEXT = {
    "pouring": {name: f"pour into {name}" for name in ("B", "C", "D", "E")},
    "coffee": {"B": "empty the spoon into B, stir in B", BACKGROUND: "scoop from a jar"},
    "jam": {"jar": "scoop jam from the jar", "toast": "spread jam on the toast"},
}


def label_text(action: str, target: str, task: str | None = None) -> str:
    """``("pour", "C")`` -> ``"pour into C"``; ``("scoop", "jar")`` -> ``"scoop from the jar"``;
    in coffee (``task="coffee"``) ``pour`` is emptying the spoon into the cup."""
    if action not in _ACTION_TEXT:
        raise ValueError(f"unknown action {action!r}; the actions are {', '.join(_ACTION_TEXT)}")
    name = target if len(target) == 1 else f"the {target}"
    if task == "coffee" and action == "pour":
        return f"empty the spoon into {name}"
    return _ACTION_TEXT[action].format(name)


def label_events(labels: np.ndarray | Sequence[str], task: str | None = None) -> list[Event]:
    """The labelled actions of a demonstration, (start, end, text) per run of a label."""
    return [(run.start, run.end, label_text(run.action, run.target, task))
            for run in label_runs(np.asarray(labels, dtype=np.str_))]


def segment_events(task: str, segments: Sequence[tuple[int, int, str]]) -> list[Event]:
    """Events of a generated trajectory from the deduction's events ``(start, end, obj)``
    (pass the merged events, not the raw segments, or one pour shows as two). Objects that
    name no action of the task (the background of pouring and jam) get no caption."""
    if task not in _SEGMENT_TEXT:
        raise ValueError(f"unknown task {task!r}; the tasks are {', '.join(_SEGMENT_TEXT)}")
    texts = _SEGMENT_TEXT[task]
    return [(int(start), int(end), texts[obj]) for start, end, obj in segments if obj in texts]


def execution_captions(events: Sequence[Event], rate: float, *, time_scale: float = 1.0,
                       offset: float = 0.0) -> list[Caption]:
    """Captions on the execution clock: sample ``i`` of a trajectory at ``rate`` Hz plays at
    ``offset + i / rate * time_scale`` seconds; "move" fills the times between events and
    "hold still" the ``offset`` seconds before the trajectory starts."""
    if rate <= 0 or time_scale <= 0:
        raise ValueError(f"rate and time_scale must be positive; got {rate}, {time_scale}")
    captions, last = [Caption(0.0, offset, "hold still")] if offset > 0 else [], offset
    for start, end, text in sorted(events):
        begin, finish = offset + start / rate * time_scale, offset + end / rate * time_scale
        if begin > last:
            captions.append(Caption(last, begin, "move"))
        captions.append(Caption(begin, finish, text))
        last = finish
    captions.append(Caption(last, float("inf"), "move"))
    return captions
