"""What the precedence rule for repeated actions changes, on robot-success's training sets.

``deduction.precedence`` frees a pair of ``V*``'s events when ``MIN_EVIDENCE`` training
demonstrations reverse it. Where one object takes several like actions (coffee's empties into
cup B), the similar function can match the second at the first one's place, and two such
demonstrations would free a pair no person ever reversed (tidy coffee-1 at robot-success's
seed: the scoop from D and the second empty into B). The rule
(``deduction.precedence.same_object_reversed``): a demonstration that places two events of one
object (not the background, not neighbouring pieces of one visit) in reversed order says
nothing about either of them, as a tie does. This prints, for robot-success's training sets of
every setting and both profiles, the learned relations and allowed orders without the rule and
with it (the deduction's)::

    .venv/bin/python tests/benchmarks/precedence_repeated_actions.py [--seed 0]
"""

from __future__ import annotations

import argparse

import deduction.precedence as precedence
from experiments.demos import setting_demos, setting_seed
from experiments.robot_success import timed_deduce

SETTINGS = ("pour-2-same", "pour-2-arbitrary", "pour-3-same", "pour-3-arbitrary", "pour-4-same",
            "pour-4-arbitrary", "coffee-1", "coffee-2", "jam")
TRAINING = {"jam": 10}  # robot-success's training sizes (8 elsewhere)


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
            with_rule = result.precedence
            rule = precedence.same_object_reversed
            precedence.same_object_reversed = lambda *_: set()
            try:
                without = precedence.learn_precedence(result.events, result.segments,
                                                      result.matches, result.min_samples)
            finally:
                precedence.same_object_reversed = rule
            orders = (sum(1 for _ in without.allowed_orders()),
                      sum(1 for _ in with_rule.allowed_orders()))
            differs = ((with_rule.relations, with_rule.together)
                       != (without.relations, without.together))
            changed += differs
            print(f"{profile:4s} {setting:17s} allowed orders {orders[0]} -> {orders[1]}"
                  + (f"; relations {without.relations} -> {with_rule.relations}" if differs
                     else ""), flush=True)
    print(f"{changed} of {2 * len(SETTINGS)} training sets change their precedence")


if __name__ == "__main__":
    main()
