"""How often the deduction leaves a pour's flow in a move between two objects.

A generated pour pours only where V*'s pour is inside its delicate motions, widened by the
tool's stay at their objects (``deduction.joins.stays``): what lies in a move between pieces on
two different objects is replaced by an upright move (docs/robot.md, sections 1-2), and between
two pieces on the same object by V*'s own samples (``joins="own"``).
For each pouring setting and each of ``--draws`` training draws (the experiments' protocol: 8
demonstrations of the setting's people, ``experiments.demos.setting_demos`` with
``setting_seed(draw, setting)``, draw 0 being robot-success's) this deduces once and prints the
draws in which V*'s flow (samples tipped past ``--flow-tilt`` degrees in a labelled pour) lies
mostly (more than half) neither in a delicate motion on that pour's vessel nor between two
pieces on it: that vessel's share is then lost on the robot (robot-success, lab people, 3-cup
arbitrary order at 08a3c70, before the widening: C's pour cut before its flow, C got 0-1 of
150 in 20 of 20 new environments). ``--unwidened`` counts as before the widening::

    PYTHONPATH=$PWD .venv/bin/python tests/benchmarks/lost_pours.py --draws 10
"""

from __future__ import annotations

import argparse

import numpy as np

from deduction import Deduction, Segment, deduce
from deduction.joins import stays
from experiments.demos import setting_demos, setting_seed
from experiments.paper import POURING_SETTINGS, setting_name
from sim.demonstrators.labels import label_runs
from sim.poses import tilt_angle


def kept_on_robot(pieces: list[Segment], sample: int, target: str) -> bool:
    """Whether V*'s ``sample`` of a pour into ``target`` reaches the generated trajectory: in a
    delicate motion on ``target`` or between two consecutive pieces on it (``pieces``: the
    deduction's segments in time order)."""
    if any(s.obj == target and s.start <= sample <= s.end for s in pieces):
        return True
    before = [s for s in pieces if s.end < sample]
    after = [s for s in pieces if s.start > sample]
    return bool(before and after and before[-1].obj == target and after[0].obj == target)


def lost_pours(result: Deduction, poses: np.ndarray, labels: np.ndarray,
               flow_tilt: float, widened: bool = True) -> list[tuple[str, int, int]]:
    """(vessel, flow samples kept, flow samples) of every pour of V* (``poses``, ``labels``)
    whose flow (tilt past ``flow_tilt`` degrees) is mostly lost; ``widened``: the pieces
    widened by their stays, as the generation uses them."""
    tilt = np.degrees(tilt_angle(np.asarray(poses)[:, 3:]))
    pieces = sorted(result.segments, key=lambda s: s.start)
    if widened:
        pieces = [Segment(first, last, seg.obj)
                  for seg, (first, last) in zip(result.segments, stays(result), strict=True)]
    lost = []
    for run in label_runs(labels):
        if run.action != "pour":
            continue
        flow = [k for k in range(run.start, run.end + 1) if tilt[k] >= flow_tilt]
        kept = sum(kept_on_robot(pieces, k, run.target) for k in flow)
        if flow and kept < 0.5 * len(flow):
            lost.append((run.target, kept, len(flow)))
    return lost


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--draws", type=int, default=10, help="training draws per setting")
    parser.add_argument("--first", type=int, default=0, help="first draw (seed)")
    parser.add_argument("--flow-tilt", type=float, default=97.0,
                        help="tilt (deg) past which granules run out of A (sim.robot.retiming)")
    parser.add_argument("--profile", default="lab")
    parser.add_argument("--unwidened", action="store_true",
                        help="the deduction's pieces as they are (the generation before 17adf45)")
    args = parser.parse_args()
    total = 0
    for cups, order in POURING_SETTINGS:
        setting = setting_name(cups, order)
        found = []
        for draw in range(args.first, args.first + args.draws):
            train = setting_demos(setting, 8, setting_seed(draw, setting), args.profile)
            result = deduce(list(train))
            star = train[result.validating_index]
            lost = lost_pours(result, star.poses, star.labels, args.flow_tilt,
                              not args.unwidened)
            if lost:
                found.append((draw, lost))
        total += len(found)
        print(f"{setting}: {len(found)} of {args.draws} draws lose a pour's flow "
              f"(draw, [(vessel, flow samples kept, flow samples)]): {found}", flush=True)
    print(f"all: {total} of {args.draws * len(POURING_SETTINGS)}")


if __name__ == "__main__":
    main()
