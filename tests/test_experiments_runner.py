import json
from dataclasses import replace
from pathlib import Path

import pytest
from experiments_toy import NAME, TOY, ensure_registered

from experiments import catalog, registry
from experiments.executors import LocalExecutor
from experiments.results import read_table_csv
from experiments.runner import results_folder, run_all, run_experiment

INLINE = LocalExecutor(workers=1)


@pytest.fixture(autouse=True)
def toy():
    return ensure_registered()


def test_run_writes_table_figures_and_provenance(tmp_path: Path):
    record = run_experiment(NAME, executor=INLINE, root=tmp_path, progress=False)
    folder = tmp_path / NAME
    assert record.folder == folder and record.tasks_run == 5 and record.tasks_cached == 0
    for name in ("table.csv", "table.md", "sums.png", "config.json"):
        assert (folder / name).is_file(), name
    config = json.loads((folder / "config.json").read_text())
    assert config["size"] == "full" and config["seed"] == 7 and config["config"]["count"] == 5
    assert set(config["tasks"]) == {f"task-{i}" for i in range(5)}
    assert "numpy" in config["versions"]
    assert len(list((folder / "_partial").rglob("*.pkl"))) == 5


def test_quick_runs_go_to_their_own_folder(tmp_path: Path):
    record = run_experiment(NAME, quick=True, executor=INLINE, root=tmp_path, progress=False)
    assert record.folder == results_folder(tmp_path, NAME, True) != tmp_path / NAME
    assert len(read_table_csv(record.folder / "table.csv").rows) == 3


def test_interrupted_run_resumes_with_the_unfinished_tasks(tmp_path: Path, monkeypatch):
    marker = tmp_path / "interrupt"
    marker.touch()
    toy = catalog.get(NAME)
    monkeypatch.setitem(registry._REGISTRY, NAME,
                        replace(toy, full=replace(toy.full, fail_marker=str(marker))))
    with pytest.raises(RuntimeError, match="interrupted on purpose"):
        run_experiment(NAME, executor=INLINE, root=tmp_path / "a", progress=False)
    assert len(list((tmp_path / "a" / NAME / "_partial").rglob("*.pkl"))) == 3  # tasks 0..2
    assert not (tmp_path / "a" / NAME / "config.json").exists()
    marker.unlink()
    resumed = run_experiment(NAME, executor=INLINE, root=tmp_path / "a", progress=False)
    assert (resumed.tasks_cached, resumed.tasks_run) == (3, 2)
    run_experiment(NAME, executor=INLINE, root=tmp_path / "b", progress=False)
    assert (tmp_path / "a" / NAME / "table.csv").read_text() == \
        (tmp_path / "b" / NAME / "table.csv").read_text()


def test_run_all_skips_complete_experiments_and_reruns_changed_ones(tmp_path: Path,
                                                                    monkeypatch):
    first = run_all([NAME], executor=INLINE, root=tmp_path, progress=False)
    assert not first[0].skipped
    again = run_all([NAME], executor=INLINE, root=tmp_path, progress=False)
    assert again[0].skipped
    forced = run_all([NAME], executor=INLINE, root=tmp_path, force=True, progress=False)
    assert not forced[0].skipped and forced[0].tasks_cached == 5
    toy = catalog.get(NAME)
    monkeypatch.setitem(registry._REGISTRY, NAME, replace(toy, full=replace(toy.full, draws=2)))
    changed = run_all([NAME], executor=INLINE, root=tmp_path, progress=False)
    assert not changed[0].skipped and changed[0].tasks_run == 5


def test_duplicate_task_keys_are_refused(tmp_path: Path, monkeypatch):
    toy = catalog.get(NAME)
    monkeypatch.setitem(registry._REGISTRY, NAME,
                        replace(toy, make_tasks=lambda c: list(TOY.make_tasks(c)) * 2))
    with pytest.raises(ValueError, match="two tasks keyed 'task-0'"):
        run_experiment(NAME, executor=INLINE, root=tmp_path, progress=False)


def test_resume_removes_the_temporary_files_a_killed_write_left(tmp_path: Path):
    run_experiment(NAME, executor=INLINE, root=tmp_path, progress=False)
    folder = tmp_path / NAME
    partial = next((folder / "_partial").iterdir())
    stale = [folder / ".table.csv.abc123.tmp", partial / ".0f0f.pkl.xyz.tmp"]
    for path in stale:
        path.touch()  # 0 bytes, as a kill between mkstemp and the write leaves them
    keep = folder / "notes.tmp"  # not atomic_write's pattern: not ours to remove
    keep.touch()
    record = run_experiment(NAME, executor=INLINE, root=tmp_path, progress=False)
    assert record.tasks_cached == 5
    assert not any(path.exists() for path in stale)
    assert keep.exists()


def test_a_cached_task_pickled_by_a_module_that_is_gone_is_recomputed(tmp_path: Path):
    from experiments.results import CacheWarning

    run_experiment(NAME, executor=INLINE, root=tmp_path, progress=False)
    cached = sorted((tmp_path / NAME / "_partial").rglob("*.pkl"))
    # A pickle of the class Thing of the module no_such_module_anymore.
    cached[0].write_bytes(b"\x80\x04cno_such_module_anymore\nThing\n)\x81.")
    with pytest.warns(CacheWarning, match=r"task 'task-\d'.*ModuleNotFoundError.*recomputing"):
        record = run_experiment(NAME, executor=INLINE, root=tmp_path, progress=False)
    assert (record.tasks_run, record.tasks_cached) == (1, 4)


def test_the_people_note_names_the_profile_the_config_asks_for(tmp_path: Path):
    from dataclasses import dataclass

    import experiments_toy

    @dataclass(frozen=True)
    class TidyToy(experiments_toy.ToyConfig):
        profile: str = "tidy"

    def tidy_tasks(config):
        return [replace(task, experiment="toy-tidy") for task in experiments_toy.make_tasks(config)]

    tidy = replace(TOY, name="toy-tidy", full=TidyToy(count=2), quick=TidyToy(count=1),
                   make_tasks=tidy_tasks)
    if "toy-tidy" not in registry.registered():
        registry.register(tidy)
    run_experiment("toy-tidy", quick=True, executor=INLINE, root=tmp_path, progress=False)
    run_experiment(NAME, quick=True, executor=INLINE, root=tmp_path, progress=False)
    tidy_notes = (tmp_path / "_quick" / "toy-tidy" / "table.md").read_text()
    lab_notes = (tmp_path / "_quick" / NAME / "table.md").read_text()
    assert "People of the `tidy` profile: not calibrated" in tidy_notes
    assert "People of the `lab` profile" in lab_notes  # no profile in the config: the default


class _LastFirst(LocalExecutor):
    """Yields the results in reverse order, as a pool whose last task finished first."""

    def map(self, tasks, *, serial=False):
        return reversed(list(super().map(tasks, serial=True)))


def test_reduce_sees_the_tasks_in_task_order_whatever_order_they_finish(tmp_path: Path,
                                                                        monkeypatch):
    toy = catalog.get(NAME)
    seen = []

    def reduce(config, results):
        seen.append(list(results))
        return toy.reduce(config, results)

    monkeypatch.setitem(registry._REGISTRY, NAME, replace(toy, reduce=reduce))
    run_experiment(NAME, executor=_LastFirst(workers=1), root=tmp_path, progress=False)
    keys = [task.key for task in toy.make_tasks(toy.full)]
    assert len(keys) > 1 and seen == [keys]
