import numpy as np
import pytest

from experiments import demos
from experiments.analysis import path_length
from experiments.table_4_6 import PathConfig, make_tasks, measure_setting, reduce


def test_table_matches_the_demonstrations_and_the_dissertation():
    config = PathConfig(count=2, settings=((2, "same"), (2, "arbitrary")))
    tasks = make_tasks(config)
    results = {t.key: measure_setting(dict(t.params), t.rng()) for t in tasks}
    outcome = reduce(config, results)
    rows = [dict(zip(outcome.table.columns, r, strict=True)) for r in outcome.table.rows]
    same = demos.pouring(2, "same", 2, tasks[0].params["demo_seed"])
    assert rows[0]["path_length_m"] == pytest.approx(np.mean([path_length(d.poses)
                                                               for d in same]))
    assert rows[0]["time_s"] == pytest.approx(np.mean([d.duration for d in same]))
    assert rows[0]["dissertation_path_length_m"] == 1.017
    assert rows[1]["dissertation_time_s"] == 3.452
    assert rows[0]["path_vs_dissertation"] == pytest.approx(rows[0]["path_length_m"] / 1.017 - 1)
    assert "table-4.6" in outcome.figures and "2 cups: arbitrary order" in outcome.notes
