"""Redundant operations (dissertation section 4.2.1, Table 4.5).

The deduction is given 2-vessel pouring demonstrations (B, C) among which some also pour
into a third vessel (B, C, D) or a fourth (B, C, D, E): pours nobody asked for. Table 4.5
adds, out of eight demonstrations, 1 three-vessel and 0 four-vessel ones, then 1 and 1,
2 and 1, 2 and 2. The mixes are named ``"<three>+<four>"``. Tidy people pour the redundant
vessels after B and C; lab people pour them at any place of the sequence (B, D, C; D, B, C;
...), B before C as asked.
"""

from __future__ import annotations

import numpy as np

from deduction import Demonstration
from deduction.console import with_progress
from sim.demonstrators.pouring import (
    ORDERS,
    choose_order,
    pouring_demonstration,
    sample_pouring_environment,
)
from sim.demonstrators.profiles import DEFAULT_PROFILE, Profile, profile_of

INTENDED = ("B", "C")  # section 4.2.1: the analysis is based on the 2-vessel task
# Table 4.5 rows: (number of 3-vessel, number of 4-vessel demonstrations) out of 8.
REDUNDANT_MIXES: dict[str, tuple[int, int]] = {
    "1+0": (1, 0),
    "1+1": (1, 1),
    "2+1": (2, 1),
    "2+2": (2, 2),
}
TABLE_4_5_COUNT = 8  # demonstrations per test in Table 4.5


def redundant_plan(mix: str, count: int, rng: np.random.Generator) -> list[tuple[str, ...]]:
    """Targets of each of ``count`` demonstrations of ``mix``, in a random order of them."""
    if mix not in REDUNDANT_MIXES:
        raise ValueError(f"unknown redundant mix {mix!r}; the mixes of Table 4.5 are "
                         f"{', '.join(REDUNDANT_MIXES)}")
    three, four = REDUNDANT_MIXES[mix]
    if count < three + four + 2:
        raise ValueError(f"mix {mix} needs at least {three + four + 2} demonstrations (two of "
                         f"them of the intended task); got {count}")
    plan = ([INTENDED] * (count - three - four) + [(*INTENDED, "D")] * three
            + [(*INTENDED, "D", "E")] * four)
    return [plan[index] for index in rng.permutation(count)]


def redundant_anywhere(targets: tuple[str, ...], rng: np.random.Generator) -> tuple[str, ...]:
    """``targets`` (the intended B, C first, then redundant vessels) with each redundant
    vessel moved to a random place of the sequence; B stays before C."""
    sequence = list(INTENDED)
    for extra in targets[len(INTENDED):]:
        sequence.insert(int(rng.integers(0, len(sequence) + 1)), extra)
    return tuple(sequence)


def redundant(mix: str = "1+0", count: int = TABLE_4_5_COUNT,
              rng: np.random.Generator | None = None, order: str = "same",
              progress: bool = False, profile: str | Profile = DEFAULT_PROFILE
              ) -> list[Demonstration]:
    """Demonstrations of the 2-vessel task with the redundant ones of ``mix`` among them.

    Parameters
    ----------
    mix : {"1+0", "1+1", "2+1", "2+2"}
        How many demonstrations also pour into D, and how many into D and E (Table 4.5).
    count : int
        Demonstrations in all (8 in Table 4.5).
    rng : numpy.random.Generator
        The only source of randomness (required).
    order : {"same", "arbitrary"}
        Pouring order, as in :func:`sim.demonstrators.pouring.pouring`.
    progress : bool
        Show a progress bar.
    profile : {"tidy", "lab"} or Profile
        How varied the people are (``sim.demonstrators.profiles``); lab people pour the
        redundant vessels anywhere in the sequence.
    """
    profile = profile_of(profile)
    if rng is None:
        raise ValueError("redundant needs an explicit numpy.random.Generator (rng=...)")
    if order not in ORDERS:
        raise ValueError(f"order must be one of {ORDERS}; got {order!r}")
    demonstrations = []
    plan = redundant_plan(mix, count, rng)
    for targets in with_progress(plan, desc=f"redundant {mix}", enabled=progress):
        env = sample_pouring_environment(rng)
        sequence = choose_order(env, targets, order, rng)
        if profile.redundant_anywhere and order == "same" and len(targets) > len(INTENDED):
            sequence = redundant_anywhere(sequence, rng)
        demonstrations.append(pouring_demonstration(env, sequence, rng, order == "same",
                                                    profile))
    return demonstrations
