"""The pouring experiments of section 4.2: Table 4.4 (with Figs. 4.6 and 4.7), Fig. 4.8 and
Fig. 4.9.

Protocol (4.2): per setting 18 demonstrations; 8 drawn at random for training, the others
whose operating order equals the generated trajectory's as test data; 5 repetitions; the DTW
position error (m) between the trajectory generated for each test demonstration's
environment (from its start to its end pose) and the demonstration itself.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from experiments import demos
from experiments.demos import pouring_seed
from experiments.outcome import Outcome, Table
from experiments.paper import POURING_SETTINGS, TABLE_4_4_ERROR_M, setting_name
from experiments.plots import curves_figure, generated_vs_human_figure, intentions_figure
from experiments.protocol import (
    STRICT_NOTE,
    SplitResult,
    evaluate_split,
    random_split,
    setting_stats,
)
from experiments.registry import UNCHECKED, Experiment, Tolerance, register
from experiments.tasks import Task, derived_seed

_ERROR_TOLERANCE = Tolerance(rtol=1e-6, atol=1e-9)


@dataclass(frozen=True)
class PouringConfig:
    """A pouring protocol: ``repetitions`` random splits of ``count`` demonstrations per
    setting, with ``train_sizes`` training demonstrations each (Table 4.4: (8,))."""

    seed: int = 0
    count: int = 18
    train_sizes: tuple[int, ...] = (8,)
    repetitions: int = 5
    settings: tuple[tuple[int, str], ...] = POURING_SETTINGS
    max_tests: int | None = None  # None: every matching test demonstration
    more_repetitions: int = 0  # Table 4.4: further splits for settings short of comparisons
    floor_pairs: int = 0  # Table 4.4: pairs of people in one environment per setting (floor)


def split_key(cups: int, order: str, train_size: int, repetition: int) -> str:
    """The task key of one split."""
    return f"{setting_name(cups, order)}/train-{train_size}/rep-{repetition}"


def demo_seed(config: PouringConfig, cups: int, order: str, repetition: int) -> int:
    """The seed of a repetition's demonstrations: the setting's 18 (``pouring_seed``) for the
    protocol's repetitions, a fresh set of people for each further one (``more_repetitions``:
    the protocol's 18 hold too few test demonstrations of V*'s order to add comparisons)."""
    if repetition < config.repetitions:
        return pouring_seed(config.seed, cups, order)
    return derived_seed(config.seed, "pouring, further people", cups, order, repetition)


def make_split_tasks(name: str, config: PouringConfig) -> list[Task]:
    """One task per setting, training size and repetition."""
    return [
        Task(name, split_key(cups, order, size, rep), "experiments.pouring:pouring_split",
             {"cups": cups, "order": order, "count": config.count, "train_size": size,
              "demo_seed": demo_seed(config, cups, order, rep),
              "max_tests": config.max_tests, "keep_demos": rep == 0}, config.seed)
        for cups, order in config.settings for size in config.train_sizes
        for rep in range(config.repetitions + config.more_repetitions)
    ]


def floor_key(cups: int, order: str) -> str:
    """The task key of one setting's person-against-person floor."""
    return f"{setting_name(cups, order)}/floor"


def make_table_4_4_tasks(name: str, config: PouringConfig) -> list[Task]:
    """The splits, and with ``floor_pairs`` one floor task per setting
    (``experiments.floor``, both profiles)."""
    from experiments.floor import FLOOR_PROFILES

    tasks = make_split_tasks(name, config)
    if config.floor_pairs:
        tasks += [Task(name, floor_key(cups, order), "experiments.floor:floor_task",
                       {"cups": cups, "order": order, "pairs": config.floor_pairs,
                        "profiles": list(FLOOR_PROFILES)}, config.seed)
                  for cups, order in config.settings]
    return tasks


def pouring_split(params: dict[str, Any], rng: np.random.Generator) -> SplitResult:
    """Deduce on a random training set of one setting and test on the matching others."""
    setting = demos.pouring(params["cups"], params["order"], params["count"],
                            params["demo_seed"])
    train, rest = random_split(params["count"], params["train_size"], rng)
    return evaluate_split(setting, train, rest, match_order=True,
                          max_tests=params["max_tests"], keep_demos=params["keep_demos"])


def _splits(config: PouringConfig, results: Mapping[str, Any], cups: int, order: str,
            size: int) -> list[SplitResult]:
    return [results[split_key(cups, order, size, r)] for r in range(config.repetitions)]


MIN_COMPARISONS = 10  # issue 10: a setting's calibration figure needs 10 comparisons
CALIBRATION_BAND = 0.2  # issue 10: the lab error within +-20 % of the dissertation's


def _extended(config: PouringConfig, results: Mapping[str, Any], cups: int, order: str,
              size: int) -> dict[str, Any]:
    """The setting over the fewest leading repetitions (of ``repetitions +
    more_repetitions``) that give MIN_COMPARISONS comparisons, or over all of them."""
    total = config.repetitions + config.more_repetitions
    splits = [results[split_key(cups, order, size, r)] for r in range(total)]
    for count in range(config.repetitions, total + 1):
        if sum(len(s.errors) for s in splits[:count]) >= MIN_COMPARISONS:
            break
    stats = setting_stats(splits[:count])
    return {"extended_repetitions": stats["repetitions"],
            "extended_comparisons": stats["comparisons"],
            "extended_error_m": stats["error_m"],
            "extended_error_rms_path_m": stats["error_rms_path_m"],
            "extended_error_rms_test_m": stats["error_rms_test_m"],
            "extended_intention_found": stats["intention_found"],
            "extended_intention_found_strict": stats["intention_found_strict"]}


def _in_band(error: float | None, dissertation: float) -> bool | None:
    return None if error is None else abs(error / dissertation - 1.0) <= CALIBRATION_BAND


def table_4_4_records(config: PouringConfig, results: Mapping[str, Any]
                      ) -> list[dict[str, Any]]:
    """Table 4.4's rows beside the dissertation's; settings with fewer than MIN_COMPARISONS
    comparisons are reported again over more repetitions (``more_repetitions``)."""
    size = config.train_sizes[0]
    records = []
    for cups, order in config.settings:
        stats = setting_stats(_splits(config, results, cups, order, size))
        dissertation = TABLE_4_4_ERROR_M[(cups, order)]
        record = {"cups": cups, "order": order, "training": size, **stats,
                  "dissertation_error_m": dissertation,
                  "within_20_percent": _in_band(stats["error_m"], dissertation)}
        if config.floor_pairs:
            floor = results[floor_key(cups, order)]
            record.update({f"floor_{profile}_m": value for profile, value in floor.items()})
        if config.more_repetitions:
            extended = (_extended(config, results, cups, order, size)
                        if stats["comparisons"] < MIN_COMPARISONS else
                        {"extended_repetitions": None, "extended_comparisons": None,
                         "extended_error_m": None, "extended_error_rms_path_m": None,
                         "extended_error_rms_test_m": None, "extended_intention_found": None,
                         "extended_intention_found_strict": None})
            calibrated = (extended["extended_error_m"] if extended["extended_repetitions"]
                          else stats["error_m"])
            record.update(extended, calibration_within_20_percent=_in_band(calibrated,
                                                                           dissertation))
        records.append(record)
    return records


def reduce_table_4_4(config: PouringConfig, results: Mapping[str, Any]) -> Outcome:
    """Table 4.4 beside the dissertation's (:func:`table_4_4_records`), Figs. 4.6 and 4.7."""
    size = config.train_sizes[0]
    records = table_4_4_records(config, results)
    shown = (4, "same") if (4, "same") in config.settings else config.settings[-1]
    figures = _figures(config, results[split_key(*shown, size, 0)], shown)
    notes = (
        "error_m: mean over repetitions of the mean DTW position error (m) between the "
        "trajectory generated for a test demonstration's environment and that demonstration; "
        "test data are the non-training demonstrations whose ground-truth operating order "
        "equals the generated trajectory's. intention_found: repetitions whose derived "
        "events (those covering an action of V*) name the right vessels in the right order. "
        f"{STRICT_NOTE} "
        "deduce_s: wall time of one deduction here (2 workers on ~1 core of throughput). "
        "Dissertation: Table 4.4. within_20_percent: error_m within +-20 % of the "
        "dissertation's. DTW reading: the project's error_m is the mean Euclidean distance "
        "along the warping path (deduction.dtw_position_error); the dissertation does not "
        "say which reading it reports, so the two others of the same alignment stand beside "
        "it (experiments.dtw_readings): error_rms_path_m, the RMS along the path, and "
        "error_rms_test_m, the RMS over the test demonstration's samples. The calibration "
        "uses error_m (docs/calibration.md)."
    )
    if config.more_repetitions:
        notes += (
            f" extended_*: a setting with fewer than {MIN_COMPARISONS} comparisons in the "
            f"protocol's {config.repetitions} repetitions, again over the fewest further "
            f"repetitions (up to {config.repetitions + config.more_repetitions}, the same "
            "protocol, each on a fresh set of 18 people: the setting's own 18 hold too few "
            "test demonstrations of V*'s order) that give "
            f"{MIN_COMPARISONS} comparisons (or over all of them when none do). "
            "calibration_within_20_percent: the calibration verdict, from extended_error_m "
            "where the protocol's repetitions had too few comparisons.")
    if config.floor_pairs:
        notes += (
            f" floor_<profile>_m: the person-against-person floor, the mean DTW position error "
            f"between two people of that profile pouring in one environment in one order, "
            f"over {config.floor_pairs} environments per setting (experiments.floor): no "
            "generated trajectory can be expected closer to a person than another person is.")
    summary = {f"{r['cups']} cups {r['order']}": (
        f"error {_m(r['error_m'])} (dissertation {r['dissertation_error_m']} m), intention "
        f"found {r['intention_found']}/{r['repetitions']} (strict "
        f"{r['intention_found_strict']})") for r in records}
    return Outcome(Table.from_records(records), figures, notes, summary)


def _m(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.3f} m"


def _figures(config: PouringConfig, split: SplitResult, setting: tuple[int, str]):
    cups, order = setting
    training = [d.demonstration() for d in split.kept_train]
    figures = {"fig-4.6": intentions_figure(
        training, split.intentions, split.train.index(split.validating), "tilt",
        f"Fig. 4.6: derived intentions, pouring {cups} cups ({order} order), repetition 1")}
    if split.example is not None and split.kept_test:
        human = split.kept_test[0].demonstration()
        figures["fig-4.7"] = generated_vs_human_figure(
            human, split.example, split.segments,
            f"Fig. 4.7: pouring {cups} cups ({order}) in a new environment: human (black) "
            f"against generated (DTW error {split.errors[0]:.3f} m)")
    return figures


def reduce_errors_by_size(config: PouringConfig, results: Mapping[str, Any]) -> Outcome:
    """Fig. 4.8: error against the number of training demonstrations."""
    records, curves = [], {}
    for cups, order in config.settings:
        means, spreads = [], []
        for size in config.train_sizes:
            stats = setting_stats(_splits(config, results, cups, order, size))
            records.append({"cups": cups, "order": order, "training": size, **stats})
            means.append(np.nan if stats["error_m"] is None else stats["error_m"])
            spreads.append(np.nan if stats["error_sd_m"] is None else stats["error_sd_m"])
        curves[f"{cups} cups, {order}"] = (means, spreads)
    figure = curves_figure(config.train_sizes, curves, "training demonstrations",
                           "DTW position error (m)",
                           "Fig. 4.8: error against the number of training demonstrations")
    notes = ("Mean over repetitions (sd as error bars) of the DTW position error, protocol of "
             "Table 4.4 with 2 to 8 training demonstrations. intention_found: repetitions "
             "whose derived events name the right vessels in the right order. "
             f"{STRICT_NOTE} The dissertation gives this figure as a plot only (no numbers "
             "to quote).")
    return Outcome(Table.from_records(records), {"fig-4.8": figure}, notes)


def reduce_times_by_size(config: PouringConfig, results: Mapping[str, Any]) -> Outcome:
    """Fig. 4.9: computation time against the number of demonstrations, with the fitted
    exponent of time ~ R^k (the dissertation expects about 2)."""
    records, curves = [], {}
    for cups, order in config.settings:
        times = []
        for size in config.train_sizes:
            splits = _splits(config, results, cups, order, size)
            seconds = [s.deduce_seconds for s in splits]
            times.append(float(np.mean(seconds)))
            records.append({"cups": cups, "order": order, "demonstrations": size,
                            "deduce_s": times[-1], "deduce_sd_s": float(np.std(seconds)),
                            "samples": int(np.mean([s.train_samples for s in splits]))})
        slope = float(np.polyfit(np.log(config.train_sizes), np.log(times), 1)[0]) \
            if len(config.train_sizes) > 1 else float("nan")
        for record in records[-len(config.train_sizes):]:
            record["fitted_exponent"] = slope
        curves[f"{cups} cups, {order} (k={slope:.2f})"] = (times, [0.0] * len(times))
    figure = curves_figure(config.train_sizes, curves, "demonstrations",
                           "computation time (s)",
                           "Fig. 4.9: deduction time against the number of demonstrations")
    figure.axes[0].set_yscale("log")
    figure.axes[0].set_xscale("log")
    notes = ("Wall time of deduction.deduce on one thread (numba kernels compiled beforehand), "
             "tasks run one at a time. fitted_exponent: slope of log(time) against "
             "log(demonstrations); the dissertation reports roughly quadratic growth (figure "
             "only, no numbers).")
    return Outcome(Table.from_records(records), {"fig-4.9": figure}, notes)


def _experiment(name: str, summary: str, full: PouringConfig, quick: PouringConfig,
                reduce, tags: set[str], make_tasks=make_split_tasks, **extra: Any
                ) -> Experiment:
    return Experiment(name, summary, full, quick,
                      lambda config, n=name: make_tasks(n, config), reduce,
                      frozenset({"pouring", "deduction", *tags}), **extra)


_QUICK_SETTINGS = ((2, "same"),)
register(_experiment(
    "table-4.4", "DTW error of generated pouring trajectories, six settings (Figs. 4.6, 4.7)",
    PouringConfig(more_repetitions=15, floor_pairs=10),
    PouringConfig(count=5, train_sizes=(3,), repetitions=1, settings=_QUICK_SETTINGS,
                  max_tests=2, floor_pairs=1),
    reduce_table_4_4, {"table"}, make_tasks=make_table_4_4_tasks,
    tolerances={"error_m": _ERROR_TOLERANCE, "deduce_s": UNCHECKED},
))
register(_experiment(
    "fig-4.8", "pouring error against the number of training demonstrations (2 to 8)",
    PouringConfig(train_sizes=(2, 3, 4, 5, 6, 7, 8)),  # 5 repetitions, as Table 4.4
    PouringConfig(count=5, train_sizes=(2, 3), repetitions=1, settings=_QUICK_SETTINGS,
                  max_tests=1),
    reduce_errors_by_size, {"figure"},
    tolerances={"deduce_s": UNCHECKED},
))
register(_experiment(
    "fig-4.9", "deduction time against the number of demonstrations, six pouring settings",
    PouringConfig(train_sizes=(2, 3, 4, 5, 6, 7, 8), repetitions=1, max_tests=0),
    PouringConfig(count=4, train_sizes=(2, 3), repetitions=1, settings=_QUICK_SETTINGS,
                  max_tests=0),
    reduce_times_by_size, {"figure", "timing"}, serial=True,
    tolerances={"deduce_s": UNCHECKED, "deduce_sd_s": UNCHECKED,
                "fitted_exponent": UNCHECKED},
))
