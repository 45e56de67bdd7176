"""Table 4.5: deduction in the presence of redundant operations (section 4.2).

Among ``total`` two-vessel pouring demonstrations (B then C), some are replaced by
demonstrations that also pour into D (three vessels) or into D and E (four vessels), drawn
by ``sim.demonstrators.redundant``. A test
succeeds when the derived intention is still the two-vessel task: the events that cover an
action of the validating demonstration name exactly B then C. 10 tests per mix.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from experiments.analysis import derived_order, strictly_found
from experiments.demos import redundant
from experiments.outcome import Outcome, Table
from experiments.paper import TABLE_4_5_SUCCESSES
from experiments.protocol import timed_deduce
from experiments.registry import UNCHECKED, Experiment, register
from experiments.tasks import Task

NAME = "table-4.5"
_INTENDED = ("B", "C")


@dataclass(frozen=True)
class RedundantConfig:
    """``tests`` deductions per mix of (3-vessel, 4-vessel) demonstrations among ``total``."""

    seed: int = 0
    total: int = 8
    tests: int = 10
    mixes: tuple[tuple[int, int], ...] = ((1, 0), (1, 1), (2, 1), (2, 2))
    order: str = "same"


def mix_key(mix: tuple[int, int], test: int) -> str:
    """Task key of one test."""
    return f"three-{mix[0]}-four-{mix[1]}/test-{test}"


def make_tasks(config: RedundantConfig) -> list[Task]:
    """One task per mix and test."""
    return [Task(NAME, mix_key(mix, test), "experiments.redundant:redundant_test",
                 {"total": config.total, "three": mix[0], "four": mix[1],
                  "order": config.order}, config.seed)
            for mix in config.mixes for test in range(config.tests)]


def redundant_test(params: dict[str, Any], rng: np.random.Generator) -> dict[str, Any]:
    """Draw a mixed set of demonstrations, deduce, and say whether B, C was found."""
    three, four, total = params["three"], params["four"], params["total"]
    shuffled = redundant(three, four, total, params["order"], rng)
    result, seconds = timed_deduce(shuffled)
    validating = shuffled[result.validating_index]
    order = derived_order(result.events, validating.labels)
    return {"order": list(order), "success": order == _INTENDED,
            "strict": strictly_found(result.events, validating.labels, _INTENDED),
            "validating_vessels": len({lab for lab in validating.labels if lab}),
            "seconds": seconds}


def reduce(config: RedundantConfig, results: Mapping[str, Any]) -> Outcome:
    """Successes per mix beside the dissertation's."""
    records = []
    for mix in config.mixes:
        tests = [results[mix_key(mix, t)] for t in range(config.tests)]
        wrong = sorted({"".join(t["order"]) or "-" for t in tests if not t["success"]})
        records.append({
            "three_vessel_demos": mix[0], "four_vessel_demos": mix[1],
            "two_vessel_demos": config.total - mix[0] - mix[1],
            "successes": sum(t["success"] for t in tests),
            "successes_strict": sum(t["strict"] for t in tests), "tests": config.tests,
            "dissertation_successes": TABLE_4_5_SUCCESSES.get(mix),
            "validating_was_redundant": sum(t["validating_vessels"] > 2 for t in tests),
            "wrong_orders": " ".join(wrong),
            "deduce_s": float(np.mean([t["seconds"] for t in tests])),
        })
    notes = ("A test succeeds when the derived events covering actions of V* are exactly "
             "B then C. successes_strict: in addition, no derived event of V* names a vessel "
             "V* does not pour into (experiments.analysis.strictly_found). "
             "validating_was_redundant: tests whose V* itself poured into more than "
             "two vessels. wrong_orders: derived orders of the failed tests. Dissertation: "
             "Table 4.5 (successes out of 10, total 8 demonstrations).")
    summary = {f"{r['three_vessel_demos']}+{r['four_vessel_demos']} redundant":
               f"{r['successes']}/{r['tests']} (strict {r['successes_strict']}, dissertation "
               f"{r['dissertation_successes']}/10)" for r in records}
    return Outcome(Table.from_records(records), {}, notes, summary)


register(Experiment(
    name=NAME,
    summary="successes out of 10 tests with redundant 3- and 4-vessel demonstrations",
    full=RedundantConfig(),
    quick=RedundantConfig(total=3, tests=1, mixes=((1, 0),)),
    make_tasks=make_tasks,
    reduce=reduce,
    tags=frozenset({"pouring", "deduction", "table"}),
    tolerances={"deduce_s": UNCHECKED},
))
