import numpy as np
import pytest

from experiments import baselines, catalog, coffee, pouring, redundant
from experiments.analysis import expected_derived_order
from experiments.demos import pouring_seed, setting_demos
from experiments.protocol import random_split


def test_the_split_keys_are_those_of_the_chapter_4_experiments():
    assert baselines.pouring_key(3, "arbitrary", 8, 2) == pouring.split_key(3, "arbitrary", 8, 2)
    assert baselines.coffee_key(2, 8, 4) == coffee.split_key(2, 8, 4)
    assert baselines.mix_key((2, 1), 7) == redundant.mix_key((2, 1), 7)


def test_the_pouring_split_is_table_4_4s():
    config = catalog.get("table-4.4").quick
    task = next(t for t in catalog.get("table-4.4").make_tasks(config))
    expected, _ = random_split(config.count, config.train_sizes[0], task.rng())
    params = {"kind": "pouring", "cups": 2, "order": "same", "count": config.count,
              "training": config.train_sizes[0], "repetition": 0, "profile": None}
    split = baselines._split(params, config.seed)
    every = setting_demos("pour-2-same", config.count, pouring_seed(config.seed, 2, "same"))
    assert [d.poses.tobytes() for d in split["train"]] == [every[i].poses.tobytes()
                                                          for i in expected]
    assert len(split["test"]) == config.count - len(expected)


def test_performed_order_reads_the_pours_of_a_virtual_person():
    from sim.demonstrators import pouring as demonstrate

    people = demonstrate(targets=("B", "C", "D"), order="arbitrary", count=3,
                         rng=np.random.default_rng(5))
    for person in people:
        assert baselines.performed_order(np.asarray(person.poses), person.objects,
                                         person.rate) == expected_derived_order(person.labels)
    still = np.tile([0.3, 0.0, 0.2, 1.0, 0.0, 0.0, 0.0], (30, 1))
    assert baselines.performed_order(still, people[0].objects, 30.0) == ()


def test_largest_same_order_and_the_profile_field():
    people = setting_demos("pour-2-arbitrary", 6, pouring_seed(0, 2, "arbitrary"))
    subset = baselines.largest_same_order(list(people))
    orders = [expected_derived_order(p.labels) for p in people]
    assert len(subset) == max(orders.count(o) for o in set(orders))
    assert len({expected_derived_order(p.labels) for p in subset}) == 1
    assert catalog.get("baselines").full.profile is None  # experiments.demos' people
    with pytest.raises(ValueError, match="profile='lab'"):
        if "profile" in __import__("inspect").signature(
                __import__("experiments.demos").demos.pouring).parameters:
            raise ValueError("profile='lab' exists now: switch the config")
        baselines._setting_demos("pour-2-same", 3, 0, "lab")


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


def test_the_redundant_split_draws_table_4_5s_demonstrations_and_tests_in_two_vessels():
    experiment = catalog.get("table-4.5")
    config = experiment.quick
    task = experiment.make_tasks(config)[0]
    from experiments.demos import redundant as draw

    expected = draw(config.mixes[0][0], config.mixes[0][1], config.total, config.order,
                    task.rng())
    params = {"kind": "redundant", "three": config.mixes[0][0], "four": config.mixes[0][1],
              "training": config.total, "count": 3, "repetition": 0, "profile": None}
    split = baselines._split(params, config.seed)
    assert [d.poses.tobytes() for d in split["train"]] == [d.poses.tobytes() for d in expected]
    assert split["intended"] == ("B", "C")
    assert all(expected_derived_order(d.labels) == ("B", "C") for d in split["test"])
