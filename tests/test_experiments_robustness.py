"""The robustness experiment: its points, its demonstrations, its reduction."""

import numpy as np

from experiments import catalog
from experiments.robustness import (
    RobustnessConfig,
    _demonstrations,
    make_tasks,
    point_key,
    reduce,
)
from sim.demonstrators.labels import actions


def test_tasks_cover_every_point_of_the_three_sweeps():
    config = RobustnessConfig(repetitions=2)
    tasks = make_tasks(config)
    points = len(config.scales) + len(config.redundant_shares) + len(config.train_sizes)
    assert len(tasks) == 2 * points and len({t.key for t in tasks}) == len(tasks)
    by_key = {t.key: t.params for t in tasks}
    assert by_key[point_key("k", 1.5, 1)]["k"] == 1.5
    assert by_key[point_key("redundant", 0.75, 0)]["share"] == 0.75
    assert by_key[point_key("training", 2.0, 0)]["train"] == 2
    assert "robustness" in catalog.names()


def test_redundant_share_and_scale_reach_the_demonstrations():
    demos = _demonstrations(4, 1.0, 0.5, np.random.default_rng(1))
    targets = [sorted({t for _, t in actions(d)}) for d in demos]
    assert sum("D" in t for t in targets) == 2
    identical = _demonstrations(2, 0.0, 0.0, np.random.default_rng(2))
    assert all([t for _, t in actions(d)] == ["B", "C"] for d in identical)


def test_reduce_counts_found_strict_and_errors():
    config = RobustnessConfig(repetitions=2, scales=(0.0, 1.0), redundant_shares=(0.0,),
                              train_sizes=(2,))
    results = {}
    for task in make_tasks(config):
        rep = int(task.key.rsplit("-", 1)[1])
        results[task.key] = {"found": True, "strict": rep == 0, "order": ["B", "C"],
                             "errors": [0.01 * (rep + 1)], "seconds": 1.0}
    outcome = reduce(config, results)
    assert outcome.table.column("intention_found") == [2, 2, 2, 2]
    assert outcome.table.column("intention_found_strict") == [1, 1, 1, 1]
    assert outcome.table.column("error_m")[0] == 0.015
    assert set(outcome.figures) == {"robustness-k", "robustness-redundant",
                                    "robustness-training"}
    assert outcome.summary["k 0"] == "found 2/2 (strict 1), error 0.015 m"
