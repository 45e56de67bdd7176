"""Robustness (beyond the dissertation): where the method breaks as people vary more.

Three sweeps of the 2-vessel pouring task (B then C, imposed order), each point ``repetitions``
random splits of ``count`` lab demonstrations with ``train`` of them for training:

* the variability scale ``k`` (``sim.demonstrators.profiles.Profile.scaled``: 0 is people
  identical but for the tracker, 1 is ``lab``);
* the share of redundant demonstrations (also pouring into D, at any place of the sequence);
* the number of training demonstrations.

Each point reports the intention found as today (events covering V*'s actions name B then C)
and strictly (no event on a vessel V* does not pour into), and the DTW position error (m) of
the trajectories generated for the test demonstrations whose order matches.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from experiments.outcome import Outcome, Table
from experiments.plots import curves_figure
from experiments.protocol import evaluate_split, random_split
from experiments.registry import UNCHECKED, Experiment, register
from experiments.tasks import Task

NAME = "robustness"
_INTENDED = ("B", "C")


@dataclass(frozen=True)
class RobustnessConfig:
    """The three sweeps: every point of one sweep keeps the other two quantities at
    ``k = 1``, no redundant demonstrations and ``train`` training demonstrations."""

    seed: int = 0
    count: int = 18
    train: int = 8
    repetitions: int = 5
    scales: tuple[float, ...] = (0.0, 0.5, 1.0, 1.5, 2.0)
    redundant_shares: tuple[float, ...] = (0.0, 0.25, 0.5, 0.75)
    train_sizes: tuple[int, ...] = (2, 3, 4, 5, 6, 8)
    max_tests: int | None = None


def _points(config: RobustnessConfig) -> list[tuple[str, float, float, int]]:
    """(sweep, k, redundant share, training size) of every point."""
    return ([("k", k, 0.0, config.train) for k in config.scales]
            + [("redundant", 1.0, share, config.train) for share in config.redundant_shares]
            + [("training", 1.0, 0.0, size) for size in config.train_sizes])


def point_key(sweep: str, value: float, repetition: int) -> str:
    """The task key of one repetition of one point."""
    return f"{sweep}-{value:g}/rep-{repetition}"


def _value(sweep: str, k: float, share: float, size: int) -> float:
    return {"k": k, "redundant": share, "training": float(size)}[sweep]


def make_tasks(config: RobustnessConfig) -> list[Task]:
    """One task per point and repetition."""
    return [Task(NAME, point_key(sweep, _value(sweep, k, share, size), rep),
                 "experiments.robustness:robustness_split",
                 {"k": k, "share": share, "train": size, "count": config.count,
                  "max_tests": config.max_tests}, config.seed)
            for sweep, k, share, size in _points(config) for rep in range(config.repetitions)]


def _demonstrations(count: int, k: float, share: float, rng: np.random.Generator):
    """``count`` lab demonstrations of B then C at scale ``k``, ``share`` of them also pouring
    into D somewhere in the sequence (imported late: listing needs no simulator)."""
    from sim.demonstrators.pouring import (
        choose_order,
        pouring_demonstration,
        sample_pouring_environment,
    )
    from sim.demonstrators.profiles import LAB
    from sim.demonstrators.redundant import redundant_anywhere

    profile = LAB.scaled(k)
    redundant = int(round(share * count))
    plan = [(*_INTENDED, "D")] * redundant + [_INTENDED] * (count - redundant)
    demos = []
    for index in rng.permutation(count):
        env = sample_pouring_environment(rng)
        sequence = choose_order(env, plan[index], "same", rng)
        if len(sequence) > len(_INTENDED):
            sequence = redundant_anywhere(sequence, rng)
        demos.append(pouring_demonstration(env, sequence, rng, True, profile))
    return demos


def robustness_split(params: dict[str, Any], rng: np.random.Generator) -> dict[str, Any]:
    """Draw one point's demonstrations, deduce on a random training set, test the others."""
    demos = _demonstrations(params["count"], params["k"], params["share"], rng)
    train, rest = random_split(params["count"], params["train"], rng)
    split = evaluate_split(demos, train, rest, match_order=True, max_tests=params["max_tests"])
    return {"found": split.order == _INTENDED, "strict": split.strict and
            split.order == _INTENDED, "order": list(split.order),
            "errors": list(split.errors), "seconds": split.deduce_seconds}


def reduce(config: RobustnessConfig, results: Mapping[str, Any]) -> Outcome:
    """A table of every point and one figure per sweep."""
    records, figures = [], {}
    labels = {"k": "variability scale k (0: identical people, 1: lab)",
              "redundant": "share of redundant demonstrations (also pouring into D)",
              "training": "training demonstrations"}
    for sweep in ("k", "redundant", "training"):
        xs, found, strict, errors, spreads = [], [], [], [], []
        for _, k, share, size in (p for p in _points(config) if p[0] == sweep):
            value = _value(sweep, k, share, size)
            reps = [results[point_key(sweep, value, r)] for r in range(config.repetitions)]
            means = [float(np.mean(r["errors"])) for r in reps if r["errors"]]
            records.append({
                "sweep": sweep, "k": k, "redundant_share": share, "training": size,
                "repetitions": len(reps),
                "intention_found": sum(r["found"] for r in reps),
                "intention_found_strict": sum(r["strict"] for r in reps),
                "comparisons": sum(len(r["errors"]) for r in reps),
                "error_m": float(np.mean(means)) if means else None,
                "error_sd_m": float(np.std(means)) if means else None,
                "deduce_s": float(np.mean([r["seconds"] for r in reps])),
            })
            xs.append(value)
            found.append(records[-1]["intention_found"] / len(reps))
            strict.append(records[-1]["intention_found_strict"] / len(reps))
            errors.append(np.nan if not means else records[-1]["error_m"])
            spreads.append(np.nan if not means else records[-1]["error_sd_m"])
        figure = curves_figure(xs, {"DTW error (m)": (errors, spreads)}, labels[sweep],
                               "DTW position error (m)", f"Robustness: {labels[sweep]}")
        twin = figure.axes[0].twinx()
        twin.plot(xs, found, "s--", color="tab:green", label="intention found")
        twin.plot(xs, strict, "^:", color="tab:red", label="found, strict")
        twin.set_ylim(-0.05, 1.05)
        twin.set_ylabel("share of repetitions")
        twin.legend(loc="lower right", fontsize=8)
        figures[f"robustness-{sweep}"] = figure
    notes = (
        "Beyond the dissertation. 2-vessel pouring (B then C, imposed order) by lab people "
        "(sim.demonstrators.profiles.LAB scaled by k); per point, random splits with the "
        "given number of training demonstrations, test data the others whose order matches "
        "the derived one. intention_found: the events covering V*'s actions name B then C; "
        "intention_found_strict: in addition no event of V* on a vessel it does not pour "
        "into. Sweeps: k at no redundant demonstrations; redundant share at k = 1; training "
        "size at k = 1 without redundant demonstrations."
    )
    summary = {f"{r['sweep']} {_value(r['sweep'], r['k'], r['redundant_share'], r['training']):g}":
               f"found {r['intention_found']}/{r['repetitions']} (strict "
               f"{r['intention_found_strict']}), error "
               f"{'n/a' if r['error_m'] is None else format(r['error_m'], '.3f')} m"
               for r in records}
    return Outcome(Table.from_records(records), figures, notes, summary)


register(Experiment(
    name=NAME,
    summary="intention found and DTW error against variability k, redundant share, training",
    full=RobustnessConfig(),
    quick=RobustnessConfig(count=5, train=3, repetitions=1, scales=(0.0, 1.0, 2.0),
                           redundant_shares=(0.0, 0.5), train_sizes=(2, 3), max_tests=2),
    make_tasks=make_tasks,
    reduce=reduce,
    tags=frozenset({"pouring", "deduction", "beyond"}),
    tolerances={"deduce_s": UNCHECKED},
))
