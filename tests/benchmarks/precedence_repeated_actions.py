"""A candidate precedence rule for repeated actions, measured against today's (not adopted yet).

``deduction.precedence`` frees a pair of ``V*``'s events when ``MIN_EVIDENCE`` training
demonstrations reverse it. Where one object takes several like actions (coffee's empties into
cup B), the similar function can match the second at the first one's place, and two such
demonstrations free a pair no person ever reversed (tidy coffee-1 at robot-success's seed: the
scoop from D and the second empty into B). The candidate: a demonstration that places two
events of one object (not the background, not neighbouring pieces of one visit) in reversed
order says nothing about either of them, as a tie does. This prints, for robot-success's
training sets of every setting and both profiles, the learned relations and allowed orders
today and under the candidate::

    .venv/bin/python tests/benchmarks/precedence_repeated_actions.py [--seed 0]
"""

from __future__ import annotations

import argparse
from collections.abc import Sequence

import deduction.precedence as precedence
from deduction.demonstration import BACKGROUND, Segment
from experiments.demos import setting_demos, setting_seed
from experiments.robot_success import timed_deduce

SETTINGS = ("pour-2-same", "pour-2-arbitrary", "pour-3-same", "pour-3-arbitrary", "pour-4-same",
            "pour-4-arbitrary", "coffee-1", "coffee-2", "jam")
TRAINING = {"jam": 10}  # robot-success's training sizes (8 elsewhere)


def candidate_unambiguous(events: Sequence[Segment]):
    """``precedence._unambiguous`` that also leaves out the events of one object placed in
    reversed order (the candidate rule of the module docstring)."""
    today = precedence._unambiguous

    def unambiguous(spans: dict[int, tuple[float, float]], min_samples: int) -> list[int]:
        kept = today(spans, min_samples)
        centre = {e: 0.5 * (spans[e][0] + spans[e][1]) for e in kept}
        place = {e: k for k, e in enumerate(sorted(kept, key=lambda e: (centre[e], e)))}
        dropped = {e for a in kept for b in kept if a < b for e in (a, b)
                   if events[a].obj == events[b].obj != BACKGROUND and centre[b] < centre[a]
                   and not precedence.pieces_swapped(events, place, a, b)}
        return [e for e in kept if e not in dropped]

    return unambiguous


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    changed = 0
    for profile in ("lab", "tidy"):
        for setting in SETTINGS:
            train = setting_demos(setting, TRAINING.get(setting, 8),
                                  setting_seed(args.seed, setting), profile=profile)
            result, _ = timed_deduce(train)
            today = result.precedence
            original = precedence._unambiguous
            precedence._unambiguous = candidate_unambiguous(result.events)
            try:
                candidate = precedence.learn_precedence(result.events, result.segments,
                                                        result.matches, result.min_samples)
            finally:
                precedence._unambiguous = original
            orders = (sum(1 for _ in today.allowed_orders()),
                      sum(1 for _ in candidate.allowed_orders()))
            differs = today.relations != candidate.relations
            changed += differs
            print(f"{profile:4s} {setting:17s} allowed orders {orders[0]} -> {orders[1]}"
                  + (f"; relations {today.relations} -> {candidate.relations}" if differs
                     else ""), flush=True)
    print(f"{changed} of {2 * len(SETTINGS)} training sets change their precedence")


if __name__ == "__main__":
    main()
