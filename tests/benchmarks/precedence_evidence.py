"""How many training demonstrations reverse each pair of ``V*``'s events, against what the
people did (their labels): the evidence behind ``deduction.precedence.MIN_EVIDENCE``.

For each pouring setting and seed it deduces on robot-success's training set and counts, per
pair of events, the demonstrations whose matches reverse it (``Precedence.orders``). A pair is
*free* when the people themselves poured the two events' vessels both ways (labels), *fixed*
otherwise (one vessel's two pieces, or vessels every person did in one order); pairs with a
rest piece at the background are counted apart. A fixed pair reversed by a demonstration is a
mismatch of the similar function; a free pair reversed by none or one stays constrained under
``MIN_EVIDENCE`` (the safe side). Two pieces of one visit swapped in place are not counted by
the precedence (``pieces_swapped``); the counts here are the raw reversals.

    .venv/bin/python tests/benchmarks/precedence_evidence.py [--seeds 4] [--training 8]
"""

from __future__ import annotations

import argparse
from collections import Counter

from deduction import deduce
from deduction.demonstration import BACKGROUND
from deduction.precedence import pieces_swapped
from experiments.demos import setting_demos, setting_seed

SETTINGS = ("pour-2-same", "pour-3-same", "pour-4-same",
            "pour-2-arbitrary", "pour-3-arbitrary", "pour-4-arbitrary")


def people_orders(demonstrations) -> list[list[str]]:
    """Each demonstration's vessels in the order its labels pour into them."""
    return [list(dict.fromkeys(str(label).split(":", 1)[1] for label in demo.labels
                               if str(label).startswith("pour:")))
            for demo in demonstrations]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=4)
    parser.add_argument("--training", type=int, default=8)
    args = parser.parse_args()
    tally: Counter[tuple[str, str, int]] = Counter()
    for setting in SETTINGS:
        for seed in range(args.seeds):
            training = setting_demos(setting, args.training, setting_seed(seed, setting))
            result = deduce(list(training))
            events, orders = result.events, people_orders(training)
            reversals: Counter[tuple[int, int]] = Counter()
            swaps: Counter[tuple[int, int]] = Counter()  # of which: pieces swapped in place
            for order in result.precedence.orders:
                place = {event: k for k, event in enumerate(order)}
                reversals.update((a, b) for a in place for b in place
                                 if a < b and place[b] < place[a])
                swaps.update((a, b) for a in place for b in place
                             if a < b and pieces_swapped(events, place, a, b))
            for a in range(len(events)):
                for b in range(a + 1, len(events)):
                    first, second = events[a].obj, events[b].obj
                    if BACKGROUND in (first, second):
                        kind = "with a rest piece"
                    elif first != second and len({o.index(first) < o.index(second)
                                                  for o in orders}) == 2:
                        kind = "free"
                    else:
                        kind = "fixed"
                    count = reversals[(a, b)]
                    tally[(setting, kind, min(count, 2))] += 1
                    if kind == "fixed" and count:
                        print(f"{setting} seed {seed}: events {a} ({first}) and {b} ({second}) "
                              f"reversed by {count} demonstration(s) ({swaps[(a, b)]} of them "
                              "two pieces of one visit swapped in place), every person did "
                              "them in one order")
    print(f"\npairs by the demonstrations reversing them (0, 1, 2 or more), "
          f"{args.seeds} seeds, {args.training} demonstrations:")
    for setting in SETTINGS:
        for kind in ("fixed", "free", "with a rest piece"):
            counts = [tally[(setting, kind, n)] for n in range(3)]
            if sum(counts):
                print(f"  {setting:17s} {kind:18s} {counts[0]:3d} {counts[1]:3d} {counts[2]:3d}")


if __name__ == "__main__":
    main()
