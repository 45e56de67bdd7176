import pytest

from experiments import baselines_splits, catalog, coffee, pouring, redundant
from experiments.analysis import expected_derived_order
from experiments.demos import pouring_seed, setting_demos
from experiments.protocol import random_split


def test_the_split_keys_are_those_of_the_chapter_4_experiments():
    assert (baselines_splits.pouring_key(3, "arbitrary", 8, 2)
            == pouring.split_key(3, "arbitrary", 8, 2))
    assert baselines_splits.coffee_key(2, 8, 4) == coffee.split_key(2, 8, 4)
    assert baselines_splits.mix_key((2, 1), 7) == redundant.mix_key((2, 1), 7)


def test_the_pouring_split_is_table_4_4s():
    config = catalog.get("table-4.4").quick
    task = next(t for t in catalog.get("table-4.4").make_tasks(config))
    expected, _ = random_split(config.count, config.train_sizes[0], task.rng())
    params = {"kind": "pouring", "cups": 2, "order": "same", "count": config.count,
              "training": config.train_sizes[0], "repetition": 0, "profile": None}
    split = baselines_splits.split_of(params, config.seed)
    every = setting_demos("pour-2-same", config.count, pouring_seed(config.seed, 2, "same"))
    assert [d.poses.tobytes() for d in split["train"]] == [every[i].poses.tobytes()
                                                          for i in expected]
    assert len(split["test"]) == config.count - len(expected)


def test_the_redundant_split_draws_table_4_5s_demonstrations_and_tests_in_two_vessels():
    experiment = catalog.get("table-4.5")
    config = experiment.quick
    task = experiment.make_tasks(config)[0]
    from experiments.demos import redundant as draw

    expected = draw(config.mixes[0][0], config.mixes[0][1], config.total, config.order,
                    task.rng())
    params = {"kind": "redundant", "three": config.mixes[0][0], "four": config.mixes[0][1],
              "training": config.total, "count": 3, "repetition": 0, "profile": None}
    split = baselines_splits.split_of(params, config.seed)
    assert [d.poses.tobytes() for d in split["train"]] == [d.poses.tobytes() for d in expected]
    assert split["intended"] == ("B", "C")
    assert all(expected_derived_order(d.labels) == ("B", "C") for d in split["test"])


def test_the_profile_is_one_switch_passed_to_the_demonstrators():
    import inspect

    assert catalog.get("baselines").full.profile is None  # experiments.demos' people today

    def fake(cups, order, count, seed, profile="tidy"):
        return (cups, order, count, seed, profile)

    assert baselines_splits._with_profile(fake, "lab")(2, "same", 3, 0) == (2, "same", 3, 0,
                                                                            "lab")
    assert baselines_splits._with_profile(fake, None) is fake
    from experiments import demos

    if "profile" not in inspect.signature(demos.pouring).parameters:
        with pytest.raises(ValueError, match="profile='lab'.*pouring"):
            baselines_splits.setting_demos("pour-2-same", 3, 0, "lab")
