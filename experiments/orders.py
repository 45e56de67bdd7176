"""Other orders of the deduced events on the robot, verified from the physics (issue 12).

A setting's allowed orders come from the learned precedence (``deduction.precedence``); the
experiments run a random allowed order other than ``V*``'s (where one exists) and the planned
shortest one (``deduction.plan_order``). Whether the robot did them in that order is read from
the physics, not from the commanded path: in pouring, the simulated time the first granule
reached each target (``PouringMonitor.first_arrival_s``) must follow the order's targets; in
coffee the spoonfuls must arrive in B in the planned kinds' order (``CoffeeMonitor``); jam
has one order (dip, then spread) and the monitor checks the dip came first.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from deduction import Deduction, Segment
from sim.envs.evaluate import wilson_interval


def rate_cell(successes: int, trials: int) -> str:
    """``"9/10 (0.60-0.98)"``: a success count with its Wilson interval; "n/a" for none."""
    if trials == 0:
        return "n/a"
    low, high = wilson_interval(successes, trials)
    return f"{successes}/{trials} ({low:.2f}-{high:.2f})"


def random_other_order(result: Deduction, rng: np.random.Generator) -> tuple[int, ...] | None:
    """A random allowed order of ``result``'s events other than ``V*``'s, None when the
    precedence allows only ``V*``'s (same-order pouring, coffee, jam)."""
    orders = list(result.precedence.allowed_orders())[1:]  # the first is V*'s
    if not orders:
        return None
    return tuple(orders[int(rng.integers(len(orders)))])


def expected_targets(segments: Sequence[Segment], targets: Sequence[str]) -> list[str]:
    """The targets in the order a trajectory's delicate motions first act on them."""
    wanted = set(targets)
    return list(dict.fromkeys(s.obj for s in segments if s.obj in wanted))


def arrival_order(task: str, record: Mapping[str, Any], targets: Sequence[str] | None
                  ) -> list[str]:
    """What the physics says was done in which order: targets by the time their first granule
    arrived (pouring), kinds of the spoonfuls by their arrival in B (coffee), the jam task's
    dip and spread (jam)."""
    if task == "pouring":
        arrivals = record.get("first_arrival_s") or {}
        reached = [(at, name) for name, at in arrivals.items()
                   if at is not None and name in (targets or ())]
        return [name for _, name in sorted(reached)]
    if task == "coffee":
        return list(record.get("arrivals") or [])
    if record.get("dipped") and not record.get("touched_toast_before_dip"):
        return ["jar", "toast"]
    return ["jar"] if record.get("dipped") else []


def order_verified(task: str, record: Mapping[str, Any], expected: Sequence[str],
                   targets: Sequence[str] | None) -> bool:
    """Whether the physics shows ``expected`` (targets, or coffee's planned scoops) in order."""
    return arrival_order(task, record, targets) == list(expected)


def amounts(task: str, record: Mapping[str, Any]) -> dict[str, float]:
    """The amounts a run left, by vessel: granules per vessel and spilled (pouring), grains
    of each kind in B (coffee), toast coverage (jam)."""
    if task == "pouring":
        out = {f"in_{name}": float(count) for name, count in record.get("received", {}).items()}
        out["spilled"] = float(record.get("spilled", 0))
        return out
    if task == "coffee":
        return {f"{kind}_in_B": float(count)
                for kind, count in record.get("carried_into_B", {}).items()}
    return {"coverage": float(record.get("coverage", 0.0))}


def relative_amounts(task: str, record: Mapping[str, Any], person: Mapping[str, Any],
                     targets: Sequence[str] | None) -> float | None:
    """The least over the targets of what ``record`` put into a target over what the person's
    own trajectory put there in the same environment (jam: coverage over the person's); None
    when the person's put nothing there."""
    if task == "pouring":
        ratios = [record["received"][t] / person["received"][t] for t in targets or ()
                  if "received" in record and person.get("received", {}).get(t)]
    elif task == "coffee":
        ratios = [record["carried_into_B"][k] / person["carried_into_B"][k]
                  for k in dict.fromkeys(targets or ())
                  if "carried_into_B" in record and person.get("carried_into_B", {}).get(k)]
    else:
        ratios = ([record["coverage"] / person["coverage"]]
                  if "coverage" in record and person.get("coverage") else [])
    return float(min(ratios)) if ratios else None
