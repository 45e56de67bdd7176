import os
from pathlib import Path

import numpy as np
import pytest

from experiments.executors import LocalExecutor, make_executor
from experiments.tasks import Task, run_task


def _tasks(count: int = 4) -> list[Task]:
    return [Task("toy-draws", f"task-{i}", "experiments_toy:draw",
                 {"index": i, "draws": 3, "fail_marker": ""}, 11) for i in range(count)]


def _by_key(results) -> dict[str, np.ndarray]:
    return {r.key: r.value["values"] for r in results}


def test_inline_and_process_pool_give_identical_results():
    expected = _by_key(run_task(t) for t in _tasks())
    inline = _by_key(LocalExecutor(workers=1).map(_tasks()))
    pooled = _by_key(LocalExecutor(workers=2).map(_tasks()))
    serial = _by_key(LocalExecutor(workers=2).map(_tasks(), serial=True))
    for results in (inline, pooled, serial):
        assert results.keys() == expected.keys()
        for key in expected:
            np.testing.assert_array_equal(results[key], expected[key])


def test_pool_errors_reach_the_caller(tmp_path: Path):
    marker = tmp_path / "fail"
    marker.touch()
    tasks = [Task("toy-draws", "task-3", "experiments_toy:draw",
                  {"index": 3, "draws": 1, "fail_marker": str(marker)}, 0)] + _tasks(2)
    with pytest.raises(RuntimeError, match="interrupted on purpose"):
        list(LocalExecutor(workers=2).map(tasks))


def test_bad_executor_settings():
    with pytest.raises(ValueError, match="at least 1"):
        LocalExecutor(workers=0)
    with pytest.raises(ValueError, match="'local' or 'ray'"):
        make_executor("slurm")


def test_ray_gives_the_same_results_as_the_local_pool():
    ray = pytest.importorskip("ray", reason="ray is not installed (optional extra 'distributed')")
    from experiments.executors import RayExecutor

    tests_dir = os.path.dirname(os.path.abspath(__file__))
    old = os.environ.get("PYTHONPATH", "")
    os.environ["PYTHONPATH"] = os.pathsep.join(p for p in (tests_dir, old) if p)
    executor = RayExecutor(num_cpus=2)
    try:
        assert ray.is_initialized()
        remote = _by_key(executor.map(_tasks()))
        remote_serial = _by_key(executor.map(_tasks(2), serial=True))
    finally:
        executor.close()
        os.environ["PYTHONPATH"] = old
    local = _by_key(LocalExecutor(workers=1).map(_tasks()))
    assert remote.keys() == local.keys()
    for key in local:
        np.testing.assert_array_equal(remote[key], local[key])
    for key in remote_serial:
        np.testing.assert_array_equal(remote_serial[key], local[key])
