import numpy as np
import pytest

from experiments.baselines_report import bootstrap_mean, condition_of, records, wilson


def test_wilson_interval_of_ten_out_of_ten_and_of_none():
    low, high = wilson(10, 10)
    assert low == pytest.approx(0.7225, abs=1e-3) and high == pytest.approx(1.0)
    assert wilson(0, 0) == (None, None)


def test_bootstrap_interval_brackets_the_mean_and_is_reproducible():
    values = np.random.default_rng(0).normal(0.03, 0.01, size=40)
    mean, low, high = bootstrap_mean(values)
    assert low < mean < high and high - low < 0.01
    assert bootstrap_mean(values) == (mean, low, high)
    assert bootstrap_mean([]) == (None, None, None)
    assert bootstrap_mean([0.2]) == (0.2, 0.2, 0.2)


def _evaluation(errors, same, runs):
    return {"errors": errors, "same_order": same, "events_correct": [True] * len(errors),
            "seconds": {"fit": 1.0, "generate": 0.1}, "runs": runs}


def test_records_pool_the_splits_of_a_setting_and_keep_own_order_errors_apart():
    run = {"success": False, "reason": "B got 0/10", "lifted_success": True}
    results = {
        "s/rep-0": {"setting": "pour-2-arbitrary", "methods": {
            "m": _evaluation([0.1, 0.3], [True, False], [run])}},
        "s/rep-1": {"setting": "pour-2-arbitrary", "methods": {
            "m": _evaluation([0.2], [True], []), "tp-gmm (largest same-order subset)": None}},
        "s/rep-2": {"setting": "pour-2-arbitrary", "methods": {
            "m": {**_evaluation([], [], []), "failed": "m: too few samples"}}},
    }
    (row,) = records(results)
    assert row["comparisons_all"] == 3 and row["error_all_m"] == pytest.approx(0.2)
    assert row["comparisons_own_order"] == 2 and row["error_own_order_m"] == pytest.approx(0.15)
    assert (row["successes"], row["executions"]) == (0, 1)
    assert (row["lifted_successes"], row["lifted_executions"]) == (1, 1)
    assert row["first_failure"] == "m: too few samples"
    assert (row["splits"], row["failed_splits"]) == (3, 1)
    assert condition_of("redundant-2+1").startswith("redundant 2+1")
    assert condition_of("pour-3-same") == "same order"
