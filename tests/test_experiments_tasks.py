import numpy as np
import pytest

from experiments.tasks import Task, derived_seed, key_words, run_task


def _task(key="a", seed=1, params=None) -> Task:
    return Task("toy-draws", key, "experiments_toy:draw",
                params or {"index": 0, "draws": 3, "fail_marker": ""}, seed)


def test_same_task_same_numbers_and_other_keys_differ():
    first, again, other = _task().rng().normal(size=4), _task().rng().normal(size=4), \
        _task(key="b").rng().normal(size=4)
    np.testing.assert_array_equal(first, again)
    assert not np.allclose(first, other)


def test_seed_changes_the_stream_and_the_digest():
    assert _task(seed=1).digest != _task(seed=2).digest
    assert not np.allclose(_task(seed=1).rng().normal(size=3), _task(seed=2).rng().normal(size=3))


def test_digest_depends_on_params_not_on_object_identity():
    assert _task().digest == _task().digest
    changed = _task(params={"index": 0, "draws": 4, "fail_marker": ""})
    assert changed.digest != _task().digest


def test_derived_seeds_are_stable_and_distinct():
    assert derived_seed(0, "pouring", 2, "same") == derived_seed(0, "pouring", 2, "same")
    seeds = {derived_seed(0, "pouring", c, o) for c in (2, 3, 4) for o in ("same", "arbitrary")}
    assert len(seeds) == 6
    assert all(0 <= s < 2**63 for s in seeds)
    assert len(key_words("x")) == 4


def test_bad_tasks_are_refused_with_their_key():
    with pytest.raises(ValueError, match="'k'.*module:name"):
        Task("toy-draws", "k", "no_colon")
    with pytest.raises(ValueError, match="'k'.*JSON"):
        Task("toy-draws", "k", "m:f", {"array": np.zeros(2)})
    with pytest.raises(ValueError, match="has no 'missing'"):
        Task("toy-draws", "k", "experiments_toy:missing").resolve()


def test_run_task_returns_value_digest_and_time():
    task = _task()
    result = run_task(task)
    assert result.key == "a" and result.digest == task.digest and result.seconds >= 0
    np.testing.assert_array_equal(result.value["values"], task.rng().normal(size=3))
