import numpy as np
import pytest

from experiments import catalog
from experiments.paper import TABLE_4_4_ERROR_M
from experiments.pouring import (
    PouringConfig,
    make_split_tasks,
    pouring_split,
    reduce_errors_by_size,
    reduce_times_by_size,
    split_key,
)
from experiments.protocol import SplitResult


def _split(errors, correct=True, seconds=1.0, train=(0, 1), strict=None) -> SplitResult:
    return SplitResult(train=train, test=tuple(range(2, 2 + len(errors))), validating=0,
                       segments=((3, 9, "B"),), events=((3, 9, "B"),), order=("B", "C"),
                       correct=correct, errors=tuple(errors), deduce_seconds=seconds,
                       score=0.1, example=None, intentions=(((3, 9, "B"),), ()),
                       train_samples=7, strict=correct if strict is None else strict)


def test_tasks_cover_every_setting_size_and_repetition():
    config = PouringConfig(train_sizes=(2, 8), repetitions=3)
    tasks = make_split_tasks("fig-4.8", config)
    assert len(tasks) == 6 * 2 * 3 == len({t.key for t in tasks})
    assert {t.params["demo_seed"] for t in tasks if t.params["cups"] == 2
            and t.params["order"] == "same"} == {tasks[0].params["demo_seed"]}


def test_split_task_is_deterministic_and_tests_only_matching_orders():
    task = make_split_tasks("table-4.4", catalog.get("table-4.4").quick)[0]
    first = pouring_split(dict(task.params), task.rng())
    again = pouring_split(dict(task.params), task.rng())
    assert first.train == again.train and first.errors == again.errors
    assert len(first.train) == task.params["train_size"]
    assert set(first.test).isdisjoint(first.train)


def test_error_table_is_the_mean_of_repetition_means():
    config = PouringConfig(train_sizes=(2, 3), repetitions=2, settings=((2, "same"),))
    results = {split_key(2, "same", 2, 0): _split([0.1, 0.3]),
               split_key(2, "same", 2, 1): _split([0.4], correct=False),
               split_key(2, "same", 3, 0): _split([]),  # no matching test demonstration
               split_key(2, "same", 3, 1): _split([0.05])}
    table = reduce_errors_by_size(config, results).table
    size_2, size_3 = table.rows
    record = dict(zip(table.columns, size_2, strict=True))
    assert record["error_m"] == pytest.approx(np.mean([0.2, 0.4]))
    assert record["intention_found"] == 1 and record["comparisons"] == 3
    assert record["intention_found_strict"] == 1
    record = dict(zip(table.columns, size_3, strict=True))
    assert record["error_m"] == pytest.approx(0.05) and record["repetitions_with_tests"] == 1


def test_times_fit_the_exponent_of_the_growth():
    config = PouringConfig(train_sizes=(2, 4, 8), repetitions=1, settings=((2, "same"),))
    results = {split_key(2, "same", r, 0): _split([], seconds=0.5 * r ** 2)
               for r in (2, 4, 8)}
    table = reduce_times_by_size(config, results).table
    assert table.column("fitted_exponent")[0] == pytest.approx(2.0)
    assert table.column("deduce_s") == [2.0, 8.0, 32.0]
    assert table.column("samples") == [7, 7, 7]


def test_table_4_4_quotes_the_dissertation():
    assert TABLE_4_4_ERROR_M[(4, "arbitrary")] == 0.045 and len(TABLE_4_4_ERROR_M) == 6


def test_settings_short_of_comparisons_are_reported_over_more_repetitions():
    from experiments.pouring import table_4_4_records

    settings = ((2, "same"), (4, "arbitrary"))
    config = PouringConfig(repetitions=2, more_repetitions=3, settings=settings)
    results = {}
    for rep in range(5):  # 2 same: 12 comparisons in the protocol's two repetitions
        results[split_key(2, "same", 8, rep)] = _split([0.03] * 6)
    errors = {0: [], 1: [0.03] * 3, 2: [], 3: [0.06] * 7, 4: [0.9] * 9}  # 10 by rep 3
    for rep, values in errors.items():
        results[split_key(4, "arbitrary", 8, rep)] = _split(values)
    same, arbitrary = table_4_4_records(config, results)
    assert same["comparisons"] == 12 and same["extended_repetitions"] is None
    assert same["within_20_percent"] is False  # 0.03 against 0.052
    assert same["calibration_within_20_percent"] is False
    assert arbitrary["comparisons"] == 3 and arbitrary["extended_repetitions"] == 4
    assert arbitrary["extended_comparisons"] == 10  # the fifth split (errors 0.9) not used
    assert arbitrary["extended_error_m"] == pytest.approx(np.mean([0.03, 0.06]))
    assert arbitrary["within_20_percent"] is False  # 0.03 against 0.045
    assert arbitrary["calibration_within_20_percent"] is True  # 0.045 over 10 comparisons


def test_table_4_4_has_a_floor_task_per_setting_and_reports_it():
    from experiments.pouring import floor_key, make_table_4_4_tasks, table_4_4_records

    config = PouringConfig(repetitions=1, settings=((2, "same"), (3, "arbitrary")),
                           floor_pairs=4)
    tasks = make_table_4_4_tasks("table-4.4", config)
    floors = [t for t in tasks if t.key.endswith("/floor")]
    assert [t.params["pairs"] for t in floors] == [4, 4] and len(tasks) == 4
    results = {split_key(2, "same", 8, 0): _split([0.05]), split_key(3, "arbitrary", 8, 0):
               _split([0.04]), floor_key(2, "same"): {"lab": 0.03, "tidy": 0.01},
               floor_key(3, "arbitrary"): {"lab": 0.035, "tidy": 0.012}}
    first, second = table_4_4_records(config, results)
    assert first["floor_lab_m"] == 0.03 and second["floor_tidy_m"] == 0.012


def test_further_repetitions_draw_fresh_people():
    config = PouringConfig(repetitions=2, more_repetitions=2, settings=((4, "arbitrary"),))
    seeds = [t.params["demo_seed"] for t in make_split_tasks("table-4.4", config)]
    assert seeds[0] == seeds[1] and len(set(seeds)) == 3


def test_strict_counts_stand_beside_the_loose_ones(monkeypatch):
    from experiments.pouring import reduce_table_4_4

    monkeypatch.setattr("experiments.pouring._figures", lambda *a: {})
    config = PouringConfig(repetitions=3, settings=((2, "same"),))
    splits = [_split([0.05]), _split([0.05], strict=False), _split([0.05], correct=False)]
    results = {split_key(2, "same", 8, r): split for r, split in enumerate(splits)}
    outcome = reduce_table_4_4(config, results)
    assert outcome.table.column("intention_found") == [2]
    assert outcome.table.column("intention_found_strict") == [1]
    assert "strict 1" in outcome.summary["2 cups same"]
    assert "intention_found_strict" in outcome.notes
