"""The person-against-person floor of Table 4.4: how far two people are from each other.

Table 4.4 measures the DTW position error between a generated trajectory and a person
pouring in the same environment. Two people pouring in one environment, in the same order,
also differ: that error is the floor no method can go below on these people (issue 10). For
each pouring setting, ``pairs`` environments are drawn as the demonstrators draw them; in
each, two people of one profile pour in one order (the order a person chooses there, kept for
the second), and their recordings are compared with ``deduction.dtw_position_error``.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

FLOOR_PAIRS = 10  # environments per setting and profile (two people in each)
FLOOR_PROFILES = ("lab", "tidy")


def floor_errors(cups: int, order: str, pairs: int, profile: str, rng: np.random.Generator
                 ) -> list[float]:
    """DTW position errors (m) of ``pairs`` pairs of people pouring in one environment each.

    Parameters
    ----------
    cups : int
        Vessels poured into (2, 3 or 4: B, C, D, E in order).
    order : {"same", "arbitrary"}
        The setting's order rule; the second person keeps the first one's order.
    pairs : int
        Environments, one pair of people in each.
    profile : {"lab", "tidy"}
        The people (``sim.demonstrators.profiles``).
    rng : numpy.random.Generator
        The only source of randomness.

    Returns
    -------
    list of float, length ``pairs``
        Metres.
    """
    from deduction import dtw_position_error
    from sim.demonstrators.pouring import (
        choose_order,
        pouring_demonstration,
        sample_pouring_environment,
    )
    from sim.world.props import TASK_OBJECTS

    targets: Sequence[str] = TASK_OBJECTS["pouring"][:cups]
    errors = []
    for _ in range(pairs):
        env = sample_pouring_environment(rng)
        sequence = choose_order(env, targets, order, rng)
        first, second = (pouring_demonstration(env, sequence, rng, order == "same", profile)
                         for _ in range(2))
        errors.append(float(dtw_position_error(first.poses[:, :3], second.poses[:, :3])))
    return errors


def floor_task(params: dict[str, Any], rng: np.random.Generator) -> dict[str, float]:
    """One setting's floor for every profile of ``params["profiles"]``: the mean error (m)."""
    return {profile: float(np.mean(floor_errors(params["cups"], params["order"],
                                                params["pairs"], profile, rng)))
            for profile in params["profiles"]}
