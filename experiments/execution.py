"""Executing generated trajectories on the simulated RV-2A and saying why a run failed."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from deduction import Demonstration

if TYPE_CHECKING:
    from sim.demonstrators.profiles import Profile


def intended_targets(task: str, demo: Demonstration) -> list[str] | None:
    """What the scoring must see done, from the ground-truth labels of a demonstration:
    the vessels poured into (pouring), the jars scooped from (coffee), None for jam."""
    from sim.task.replay import intended_targets as from_labels

    return from_labels(task, {}, list(demo.labels) if demo.labels is not None else None)


def execute_generated(
    task: str,
    objects: Mapping[str, Sequence[float]],
    trajectory: np.ndarray,
    rate: float,
    targets: Sequence[str] | None,
    rng: np.random.Generator,
    video: Path | None = None,
    delicate: Sequence[tuple[int, int]] | None = None,
    on_background: Sequence[tuple[int, int]] = (),
    events: Sequence[tuple[int, int, str]] | None = None,
    profile: str | Profile | None = None,
    progress: bool = False,
    retiming: str = "toppra",
) -> dict[str, Any]:
    """Run ``trajectory`` on the robot with ``sim.task.replay.execute_and_score`` and score it.

    Returns the outcome as a flat JSON-able dict with ``success`` and ``reason`` (empty on
    success); a trajectory the robot cannot follow at all (out of reach, no IK solution) is a
    failure whose reason is the error's message, not an exception. ``delicate`` (the
    deduction's segments) lifts the move motions clear of the props (``sim.world.clearance``),
    and those of them in ``on_background`` too where they run the tool into a movable prop;
    ``events`` caption the video (``sim.task.captions``); ``retiming`` times the commands
    (``sim.task.replay.commanded_joints``: TOPP-RA, or the former uniform slow-down). A
    video that cannot be made costs only the video (a warning, ``sim.task.recording``),
    never the run.

    ``trajectory`` is commanded as it is: a generated trajectory (ours, a baseline's) or a
    person's recording is never corrected. ``objects`` are the recording's (the test
    demonstration's) as the people of ``profile`` were measured (None:
    ``experiments.demos.DEFAULT_PROFILE``): where their lab mapped its field, every recording
    was corrected before ``deduce`` (``experiments.demos``), so they are world poses; with an
    unmapped field (``stress``) they are the tracker's readings, and the robot's scene puts
    the vessels where they really stand (``sim.demonstrators.tracker.scene_objects``), so the
    field's error in what was learned shows on the robot. ``progress`` reports the execution
    (a bar on a terminal, a line now and then in a log).
    """
    from experiments.demos import DEFAULT_PROFILE
    from sim.demonstrators.profiles import profile_of
    from sim.demonstrators.tracker import scene_objects
    from sim.task.replay import execute_and_score

    objects = scene_objects(objects, profile_of(profile or DEFAULT_PROFILE))
    try:
        outcome = execute_and_score(task, objects, trajectory, rate, targets=targets, rng=rng,
                                    video=video, delicate=delicate,
                                    on_background=on_background, events=events,
                                    progress=progress, retiming=retiming)
    except (ValueError, RuntimeError) as error:
        return {"task": task, "success": False, "reason": f"not executable: {error}"}
    record = outcome.as_dict()
    record["reason"] = "" if outcome.success else failure_reason(record)
    return record


def failure_reason(record: Mapping[str, Any]) -> str:
    """A one-line account of a failed run from its scores and execution facts."""
    parts = []
    task = record.get("task")
    if task == "pouring":
        total = int(record.get("granules", 0)) or 1
        received = record.get("received", {})
        for target in record.get("targets", []):
            parts.append(f"{target} got {received.get(target, 0)}/{total}")
        strays = {n: c for n, c in received.items() if n not in record.get("targets", []) and c}
        if strays:
            parts.append("strays " + ", ".join(f"{n} {c}" for n, c in sorted(strays.items())))
        parts.append(f"spilled {record.get('spilled', 0)}")
    else:
        for key, value in record.items():
            if key not in ("task", "success", "execution", "reason"):
                parts.append(f"{key} {_compact(value)}")
    execution = record.get("execution", {})
    if execution:
        parts.append(f"tracking max {execution.get('tracking_max_deg', float('nan')):.1f} deg")
        violations = execution.get("speed_violations", [])
        if violations:
            parts.append(f"{len(violations)} joints over their speed limit")
    return "; ".join(parts)


def _compact(value: Any) -> str:
    """A score value in a few characters: floats to 3 digits, dicts as k=v lists."""
    if isinstance(value, bool):
        return str(value)
    if isinstance(value, float):
        return f"{value:.3g}"
    if isinstance(value, Mapping):
        return "{" + ", ".join(f"{k}={_compact(v)}" for k, v in value.items()) + "}"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_compact(v) for v in value) + "]"
    return str(value)
