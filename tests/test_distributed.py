"""Tests of deduction.distributed: validations as Ray tasks on a small local Ray instance."""

from __future__ import annotations

import numpy as np
import pytest
from demo_factory import pouring_demonstrations

from deduction import deduce
from deduction.parallel import default_workers, in_worker_process

ray = pytest.importorskip("ray", reason="ray is not installed (optional extra 'distributed')")


@pytest.fixture(scope="module")
def executor():
    from deduction.distributed import RayExecutor

    with RayExecutor(num_cpus=2) as started:
        yield started


def test_ray_tasks_give_the_local_result(executor):
    demos = pouring_demonstrations(np.random.default_rng(9), 4, ("B", "C"))
    # locally first: this process compiles the kernels into numba's cache, which the Ray
    # workers then load instead of compiling each on its own
    local = deduce(demos, workers=1)
    remote = deduce(demos, executor=executor)
    assert remote.scores == local.scores
    assert remote.validating_index == local.validating_index
    assert remote.motion_indices == local.motion_indices


def test_a_deduction_inside_a_ray_task_runs_single_threaded(executor):
    assert not in_worker_process()
    assert executor.submit(in_worker_process).result() is True
    assert executor.submit(default_workers, 8, 100.0).result() == 1
