import numpy as np
import pytest

from experiments import baselines, catalog
from experiments.analysis import expected_derived_order
from experiments.demos import pouring_seed, setting_demos


def test_performed_order_reads_the_pours_of_a_virtual_person():
    from sim.demonstrators import pouring as demonstrate

    people = demonstrate(targets=("B", "C", "D"), order="arbitrary", count=3,
                         rng=np.random.default_rng(5))
    for person in people:
        assert baselines.performed_order(np.asarray(person.poses), person.objects,
                                         person.rate) == expected_derived_order(person.labels)
    still = np.tile([0.3, 0.0, 0.2, 1.0, 0.0, 0.0, 0.0], (30, 1))
    assert baselines.performed_order(still, people[0].objects, 30.0) == ()


def test_largest_same_order_keeps_one_order():
    people = setting_demos("pour-2-arbitrary", 6, pouring_seed(0, 2, "arbitrary"))
    subset = baselines.largest_same_order(list(people))
    orders = [expected_derived_order(p.labels) for p in people]
    assert len(subset) == max(orders.count(o) for o in set(orders))
    assert len({expected_derived_order(p.labels) for p in subset}) == 1


@pytest.mark.slow
def test_a_split_runs_every_method_and_reduces_to_a_row_each():
    params = {"seed": 0, "kind": "pouring", "cups": 2, "order": "arbitrary", "count": 5,
              "training": 3, "repetition": 0, "profile": None, "max_tests": 1,
              "executions": 0, "tpgmm_states": [4], "hmm_states": [4]}
    result = baselines.baseline_split(params, np.random.default_rng(0))
    assert set(result["methods"]) >= set(baselines.METHODS)
    for name in baselines.METHODS:
        evaluation = result["methods"][name]
        assert len(evaluation["errors"]) == 1 and evaluation["runs"] == []
        assert 0.0 < evaluation["errors"][0] < 1.0
    assert result["methods"]["tp-gmm"]["events_correct"] == [None]
    outcome = baselines.reduce(catalog.get("baselines").quick, {"a": result})
    assert outcome.table.column("method")[: len(baselines.METHODS)] == list(baselines.METHODS)
    assert set(outcome.figures) == {"bars-pouring"}


def test_the_tidy_comparison_asks_the_tidy_people_on_the_same_splits():
    from experiments import catalog

    lab, tidy = catalog.get("baselines"), catalog.get("baselines-tidy")
    lab_tasks, tidy_tasks = lab.make_tasks(lab.full), tidy.make_tasks(tidy.full)
    assert [t.key for t in lab_tasks] == [t.key for t in tidy_tasks]
    assert {t.params["profile"] for t in lab_tasks} == {None}  # the experiments' default: lab
    assert {t.params["profile"] for t in tidy_tasks} == {"tidy"}
