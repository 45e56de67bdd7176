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


def test_tasks_cover_every_point_of_the_five_sweeps():
    config = RobustnessConfig(repetitions=2)
    tasks = make_tasks(config)
    points = (len(config.scales) + len(config.redundant_shares) + len(config.train_sizes)
              + len(config.field_gradients) + len(config.field_rms))
    assert len(tasks) == 2 * points and len({t.key for t in tasks}) == len(tasks)
    by_key = {t.key: t.params for t in tasks}
    assert by_key[point_key("k", 1.5, 1)]["k"] == 1.5
    assert by_key[point_key("redundant", 0.75, 0)]["share"] == 0.75
    assert by_key[point_key("training", 2.0, 0)]["train"] == 2
    assert by_key[point_key("k", 1.5, 1)]["robot_runs"] == 0  # only the field points run
    steep = by_key[point_key("gradient", 0.3, 0)]
    assert steep["field_rms"] == 0.029 and abs(steep["field_wavelength"] - 0.6074) < 1e-3
    assert steep["robot_runs"] == config.robot_runs > 0
    assert by_key[point_key("gradient", 0.0, 0)]["field_rms"] == 0.0  # no field
    wide = by_key[point_key("field_rms", 0.01, 1)]
    assert wide["field_rms"] == 0.01 and wide["field_wavelength"] == 0.6
    assert "robustness" in catalog.names()


def test_a_field_point_records_its_people_through_an_unmapped_field():
    from experiments.robustness import _people

    people = _people(1.0, 0.029, 0.6)
    assert people.name.startswith("stress") and not people.field.mapped
    plain = _demonstrations(1, 1.0, 0.0, np.random.default_rng(3), _people(1.0))[0]
    seen = _demonstrations(1, 1.0, 0.0, np.random.default_rng(3), people)[0]
    assert np.abs(seen.poses[:, :3] - plain.poses[:, :3]).max() > 0.01
    assert abs(seen.objects["B"][0] - plain.objects["B"][0]) > 1e-3


def test_redundant_share_and_scale_reach_the_demonstrations():
    demos = _demonstrations(4, 1.0, 0.5, np.random.default_rng(1))
    targets = [sorted({t for _, t in actions(d)}) for d in demos]
    assert sum("D" in t for t in targets) == 2
    identical = _demonstrations(2, 0.0, 0.0, np.random.default_rng(2))
    assert all([t for _, t in actions(d)] == ["B", "C"] for d in identical)


def test_reduce_counts_found_strict_and_errors():
    config = RobustnessConfig(repetitions=2, scales=(0.0, 1.0), redundant_shares=(0.0,),
                              train_sizes=(2,), field_gradients=(), field_rms=())
    results = {}
    for task in make_tasks(config):
        rep = int(task.key.rsplit("-", 1)[1])
        results[task.key] = {"found": True, "strict": rep == 0, "order": ["B", "C"],
                             "errors": [0.01 * (rep + 1)], "seconds": 1.0,
                             "robot": [rep == 0] * task.params["robot_runs"]}
    outcome = reduce(config, results)
    assert outcome.table.column("intention_found") == [2] * 4
    assert outcome.table.column("intention_found_strict") == [1] * 4
    assert outcome.table.column("error_m")[0] == 0.015
    assert set(outcome.figures) == {"robustness-k", "robustness-redundant",
                                    "robustness-training"}
    assert outcome.summary["k 0"] == "found 2/2 (strict 1), error 0.015 m"


def test_reduce_counts_the_field_points_robot_runs():
    config = RobustnessConfig(repetitions=2, scales=(), redundant_shares=(), train_sizes=(),
                              field_gradients=(0.0, 0.3), field_rms=(0.01,), robot_runs=2)
    results = {task.key: {"found": True, "strict": True, "order": ["B", "C"],
                          "errors": [0.02], "seconds": 1.0,
                          "robot": [True, task.key.endswith("rep-0")]}
               for task in make_tasks(config)}
    outcome = reduce(config, results)
    assert outcome.table.column("robot_runs") == [4, 4, 4]
    assert outcome.table.column("robot_successes") == [3, 3, 3]
    assert set(outcome.figures) == {"robustness-gradient", "robustness-field_rms"}
    assert outcome.summary["gradient 0.3"].endswith("robot 3/4")
