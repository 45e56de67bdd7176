"""``python -m experiments quickstart``: the whole method once, end to end, in about a minute.

1. A virtual person demonstrates pouring into B then C a few times (30 Hz tracker).
2. The deduction finds the intention: which delicate motions act on which vessel.
3. A trajectory is generated for a new environment (vessels placed elsewhere).
4. The simulated RV-2A executes it in MuJoCo (its moves lifted over vessels in their way);
   the granules in the vessels decide success. The learned precedence of the events is
   printed, and the planned shortest allowed order runs too when it differs from V*'s.
5. Figures, the demonstrations, the outcome (JSON) and a video where GL works are written.

Without the ``video`` extra (or offscreen GL) it warns once and does everything but the video;
it lists only the files it wrote.
"""

from __future__ import annotations

import json
import logging
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from experiments.analysis import acting_events, expected_derived_order
from experiments.tasks import derived_seed
from sim import extras

log = logging.getLogger(__name__)

_TRAINING = 4  # demonstrations: enough for a clean 2-cup deduction in a few seconds
_CUPS, _ORDER = 2, "same"


@dataclass(frozen=True)
class QuickstartResult:
    """What the quickstart found and wrote."""

    intention_found: bool
    success: bool
    dtw_error_m: float
    folder: Path
    files: tuple[str, ...]


def _event_action(labels: np.ndarray, start: int, end: int) -> str:
    window = [label.partition(":")[0] for label in labels[start : end + 1] if label]
    return max(set(window), key=window.count) if window else "move"


def quickstart(out: Path, seed: int = 0, video: bool = True, profile: str = "lab"
               ) -> QuickstartResult:
    """Run the pipeline once with people of ``profile`` and print what happens at every step."""
    os.environ.setdefault("MUJOCO_GL", "egl")  # CPU offscreen rendering (measured here)
    from deduction import ordered_trajectory, save_demonstrations
    from deduction.events import merge_events
    from experiments import demos
    from experiments.execution import execute_generated, intended_targets
    from experiments.plots import generated_vs_human_figure, intentions_figure
    from experiments.protocol import evaluate_split
    from experiments.results import atomic_write_text, remove_stale_temporaries

    out.mkdir(parents=True, exist_ok=True)
    remove_stale_temporaries(out)  # of a quickstart killed mid-write
    if video and not extras.available("video"):
        extras.warn_missing("video", f"the quickstart writes no {out / 'quickstart.mp4'}")
        video = False
    log.info(f"1. Demonstrating: a virtual person ({profile} profile) pours from vessel A into B, "
          f"then C, {_TRAINING} times,")
    log.info("   each time with the vessels placed anew (FASTRAK-like tracker, 30 Hz).")
    training = demos.pouring(_CUPS, _ORDER, _TRAINING, derived_seed(seed, "quickstart demos"),
                             profile=profile)
    human = demos.pouring(_CUPS, _ORDER, 1, derived_seed(seed, "quickstart new place"),
                          profile=profile)[0]
    setting = list(training) + [human]
    log.info(f"   lengths {[d.length for d in training]} samples "
          f"({', '.join(f'{d.duration:.1f}' for d in training)} s)")

    log.info("2. Deducing the intention (exact search, docs/method.md) ...")
    split = evaluate_split(setting, tuple(range(_TRAINING)), (_TRAINING,), match_order=False,
                           keep_deduction=True)
    validating = setting[split.validating]
    log.info(f"   {split.deduce_seconds:.2f} s (numba's compilation excluded); the best "
             f"validating demonstration V* is demonstration {split.validating} (numbered from "
             f"0): E*/L, its least summed squared error per sample, is {split.score:.4f}")
    from deduction import Segment

    events = acting_events([Segment(*e) for e in split.events], validating.labels)
    for event in events:
        action = _event_action(validating.labels, event.start, event.end)
        log.info(f"   - {action} on {event.obj}: samples {event.start}..{event.end} "
              f"({event.start / validating.rate:.2f}-{event.end / validating.rate:.2f} s)")
    expected = expected_derived_order(validating.labels)
    log.info(f"   intention found: {' then '.join(split.order) or 'nothing'} "
          f"({'correct' if split.correct else 'WRONG: expected ' + ' then '.join(expected)})")

    log.info("3. Generating for a new environment:")
    for name, (x, y, _, _) in human.objects.items():
        log.info(f"   vessel {name} at x={x:+.3f} y={y:+.3f} m")
    trajectory = split.example
    log.info(f"   {len(trajectory)} samples ({(len(trajectory) - 1) / human.rate:.2f} s); DTW "
          f"position error against a person doing it there: {split.errors[0]:.3f} m")

    plan = _print_precedence(split.deduction, human)

    log.info("4. Executing on the simulated RV-2A (MuJoCo, 141 Hz commands, 150 granules) ...")
    targets = intended_targets("pouring", human)
    video_path = out / "quickstart.mp4" if video else None
    # The robot gets the generation with the robot's joins (timed moves, V*'s own samples
    # between pieces on one object: docs/method.md, deviation 11), not eq. 3.3's form above.
    robot = ordered_trajectory(split.deduction, dict(human.objects), human.poses[0],
                               human.poses[-1])
    log.info(f"   with the robot's joins: {len(robot.poses)} samples; the moves between the "
             "delicate motions lifted over vessels in their way")
    from sim.task.captions import segment_events

    events = merge_events(robot.segments, split.deduction.min_samples)
    record = execute_generated("pouring", dict(human.objects), robot.poses, human.rate, targets,
                               np.random.default_rng(derived_seed(seed, "quickstart granules")),
                               video=video_path,
                               delicate=robot.delicate, on_background=robot.on_background,
                               events=segment_events("pouring", [(e.start, e.end, e.obj)
                                                                 for e in events]),
                               profile=profile, progress=True)
    lifts = record.get("execution", {}).get("move_lifts_m", [])
    if any(lifts):
        log.info("   moves lifted by " + ", ".join(f"{lift * 100:.1f}" for lift in lifts) + " cm")
    if video_path is not None and record.get("execution", {}).get("video") is None:
        log.info("   (no video: see the warning above)")
        video_path = None
    received = record.get("received", {})
    log.info(f"   granules received: {json.dumps(received)}; spilled {record.get('spilled', '?')}")
    log.info(f"   TASK {'SUCCEEDED' if record['success'] else 'FAILED'}"
          + ("" if record["success"] else f": {record['reason']}"))
    if plan is not None:
        log.info(f"   the planned order {list(plan.order)} ...")
        planned = execute_generated("pouring", dict(human.objects), plan.trajectory.poses,
                                    human.rate, targets,
                                    np.random.default_rng(derived_seed(seed, "quickstart plan")),
                                    delicate=plan.trajectory.delicate,
                                    on_background=plan.trajectory.on_background,
                                    profile=profile, progress=True)
        log.info(f"   granules received: {json.dumps(planned.get('received', {}))}; TASK "
              f"{'SUCCEEDED' if planned['success'] else 'FAILED: ' + planned['reason']}")

    files = ["demonstrations.npz", "intentions.png", "generated-vs-human.png", "outcome.json"]
    save_demonstrations(out / "demonstrations.npz", setting,
                        metadata={"task": "pouring", "targets": list(targets or []),
                                  "profile": profile,
                                  "order": _ORDER, "seed": seed,
                                  "note": f"first {_TRAINING} training, last the new place"})
    figure = intentions_figure(training, split.intentions,
                               split.train.index(split.validating), "tilt",
                               "Quickstart: derived intentions (tilt of vessel A)")
    figure.savefig(out / "intentions.png", dpi=110)
    figure = generated_vs_human_figure(human, trajectory, split.segments,
                                       "Quickstart: generated (colour) against a person "
                                       "(black) in the new environment")
    figure.savefig(out / "generated-vs-human.png", dpi=110)
    summary = {"seed": seed, "intention": list(split.order), "intention_found": split.correct,
               "dtw_error_m": split.errors[0], "deduce_seconds": split.deduce_seconds,
               "robot": record}
    atomic_write_text(out / "outcome.json", json.dumps(summary, indent=2, default=str) + "\n")
    if video_path is not None:
        files.append(video_path.name)
    log.info(f"5. Wrote {', '.join(files)} to {out}")
    return QuickstartResult(split.correct, bool(record["success"]), split.errors[0], out,
                            tuple(files))


def _print_precedence(result, human):
    """Print the learned precedence and the planned order; the plan when it differs from V*'s."""
    from deduction import plan_order

    log.info("   learned precedence of V*'s events (deduction.precedence):")
    log.info("\n".join("     " + line for line in str(result.precedence).splitlines()))
    plan = plan_order(result, dict(human.objects), human.poses[0], human.poses[-1])
    log.info(f"   shortest allowed order {list(plan.order)}: tool path {plan.path_length:.3f} m "
          f"(V*'s order {plan.validating_path_length:.3f} m)")
    return plan if plan.order != tuple(range(len(result.events))) else None

