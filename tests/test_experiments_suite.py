"""Regression: every registered experiment at its quick size (dm_control suite style)."""

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest

from experiments import catalog
from experiments.executors import LocalExecutor
from experiments.results import read_config, read_table_csv
from experiments.runner import run_experiment
from experiments.tasks import run_task

_TIMING_FIELDS = {"seconds", "deduce_seconds", "deduce_s", "wall_time_s"}


def _same(a, b, where="value") -> None:
    """Deep equality of task results, wall-clock fields excepted."""
    if dataclasses.is_dataclass(a):
        a, b = dataclasses.asdict(a), dataclasses.asdict(b)
    if isinstance(a, dict):
        assert a.keys() == b.keys(), where
        for key in a:
            if key not in _TIMING_FIELDS:
                _same(a[key], b[key], f"{where}.{key}")
    elif isinstance(a, list | tuple):
        assert len(a) == len(b), where
        for index, (x, y) in enumerate(zip(a, b, strict=True)):
            _same(x, y, f"{where}[{index}]")
    elif isinstance(a, np.ndarray):
        np.testing.assert_array_equal(a, b, err_msg=where)
    elif isinstance(a, float) and math.isnan(a):
        assert isinstance(b, float) and math.isnan(b), where
    else:
        assert a == b, where


@pytest.mark.parametrize("name", catalog.names())
def test_quick_run_is_finite_and_deterministic(name: str, tmp_path: Path):
    experiment = catalog.get(name)
    record = run_experiment(name, quick=True, executor=LocalExecutor(workers=1),
                            root=tmp_path, progress=False)
    config = read_config(record.folder)
    assert config is not None and config["size"] == "quick"
    assert config["seed"] == experiment.quick.seed
    if (record.folder / "table.csv").exists():
        table = read_table_csv(record.folder / "table.csv")
        assert table.rows, f"{name}: empty table"
        cells = table.numeric_cells()
        assert cells and all(math.isfinite(c) for c in cells), f"{name}: non-finite cells"
    # same seed, same task, same result: rerun the first task from scratch
    first = experiment.make_tasks(experiment.quick)[0]
    [cached] = (record.folder / "_partial").rglob(f"{first.digest}.pkl")
    import pickle

    with open(cached, "rb") as handle:
        stored = pickle.load(handle)
    _same(run_task(first).value, stored.value)
