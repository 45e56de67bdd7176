"""Running an experiment: tasks through an executor, resume from the cache, reduce, write."""

from __future__ import annotations

import hashlib
import json
import logging
import time
from collections.abc import Iterable
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

from deduction.console import with_progress
from experiments import catalog
from experiments.demos import DEFAULT_PROFILE
from experiments.executors import Executor, LocalExecutor
from experiments.intentions import intention_differences
from experiments.outcome import Outcome
from experiments.paper import role_note
from experiments.registry import Experiment
from experiments.results import (
    PartialCache,
    code_fingerprint,
    config_json,
    git_commit,
    read_config,
    remove_stale_temporaries,
    versions_and_lock,
    write_outcome,
)
from experiments.tasks import Task, TaskResult
from sim import extras

log = logging.getLogger(__name__)

PROJECT_ROOT = Path(__file__).resolve().parent.parent
DEFAULT_RESULTS = PROJECT_ROOT / "results"
# the exact versions the committed results were made with (pip install -c constraints.txt)
LOCK_FILE = PROJECT_ROOT / "constraints.txt"
QUICK_SUBDIR = "_quick"  # quick runs never overwrite the committed full-size results


@dataclass(frozen=True)
class RunRecord:
    """What one run did: where it wrote, how many tasks ran and how many came from the cache."""

    name: str
    folder: Path
    outcome: Outcome | None
    tasks_run: int
    tasks_cached: int
    seconds: float
    skipped: bool = False
    # a quick run: where its intention differs from the committed full run's
    # (experiments.intentions)
    differences: tuple[str, ...] = ()


def results_folder(root: Path, name: str, quick: bool) -> Path:
    """``<root>/<name>`` for full runs, ``<root>/_quick/<name>`` for quick ones."""
    return root / QUICK_SUBDIR / name if quick else root / name


def config_digest(experiment: Experiment, quick: bool) -> str:
    """A digest of the config and the task list: a finished run with it need not rerun."""
    config = experiment.config(quick)
    tasks = [t.digest for t in experiment.make_tasks(config)]
    text = json.dumps([experiment.name, config_json(config), tasks], sort_keys=True)
    return hashlib.sha256(text.encode()).hexdigest()[:32]


def _checked_tasks(experiment: Experiment, config: Any) -> list[Task]:
    tasks = list(experiment.make_tasks(config))
    seen: set[str] = set()
    for task in tasks:
        if task.key in seen:
            raise ValueError(f"experiment {experiment.name!r} has two tasks keyed {task.key!r}")
        if task.experiment != experiment.name:
            raise ValueError(f"task {task.key!r} names experiment {task.experiment!r}, "
                             f"not {experiment.name!r}")
        seen.add(task.key)
    return tasks


def run_experiment(
    name: str,
    *,
    quick: bool = False,
    executor: Executor | None = None,
    root: Path = DEFAULT_RESULTS,
    resume: bool = True,
    progress: bool = True,
) -> RunRecord:
    """Run one registered experiment and write its results.

    Finished tasks are cached under ``_partial/``; with ``resume`` a rerun (after an
    interruption) only runs the tasks that have no cached result.
    """
    experiment = catalog.get(name)
    for extra in experiment.extras:
        extras.require(extra, f"experiment {name}")
    config = experiment.config(quick)
    folder = results_folder(root, name, quick)
    tasks = _checked_tasks(experiment, config)
    code, commit = code_fingerprint(PROJECT_ROOT), git_commit(PROJECT_ROOT)  # what runs
    remove_stale_temporaries(folder)  # of a run killed mid-write
    cache = PartialCache(folder, code)
    values: dict[str, Any] = {}
    seconds: dict[str, float] = {}
    pending: list[Task] = []
    for task in tasks:
        cached = cache.load(task) if resume else None
        if cached is None:
            pending.append(task)
        else:
            values[task.key], seconds[task.key] = cached.value, cached.seconds
    executor = executor or LocalExecutor()
    began = time.perf_counter()
    by_key = {t.key: t for t in pending}
    if progress and len(pending) < len(tasks):
        log.info(f"{name}: {len(tasks) - len(pending)} of {len(tasks)} tasks from the cache")
    for result in with_progress(executor.map(pending, serial=experiment.serial), total=len(pending),
                        desc=f"{name} tasks", enabled=progress, logger=log):
        _store(cache, by_key[result.key], result)
        values[result.key], seconds[result.key] = result.value, result.seconds
    # in task order, not in the order workers finished: a reducer that iterates the mapping
    # (baselines_report.records pools splits so) must give the same table every run
    values = {task.key: values[task.key] for task in tasks}
    outcome = experiment.reduce(config, values)
    versions, lock = versions_and_lock(LOCK_FILE)
    provenance = {
        "experiment": name,
        "summary_line": experiment.summary,
        "size": "quick" if quick else "full",
        "config": config_json(config),
        "seed": config.seed,
        "config_digest": config_digest(experiment, quick),
        "code_fingerprint": code,
        "executor": executor.name,
        "versions": versions,
        "lock": lock,
        "git_commit": commit,
        "tasks": {t.key: {"digest": t.digest, "seconds": round(seconds[t.key], 4)}
                  for t in tasks},
    }
    people = getattr(config, "profile", None) or DEFAULT_PROFILE  # the config's, if it names them
    differences: list[str] = []
    if quick and outcome.table is not None:
        differences = intention_differences(
            outcome.table, results_folder(root, name, False) / "table.csv")
    differs = ("Quick size against the committed full run: " + "; ".join(differences) + "."
               if differences else "")
    notes = "\n\n".join(part for part in (outcome.notes, role_note(name, people), differs)
                        if part)
    write_outcome(folder, f"{name}: {experiment.summary}", replace(outcome, notes=notes),
                  provenance)
    return RunRecord(name, folder, outcome, len(pending), len(tasks) - len(pending),
                     time.perf_counter() - began, differences=tuple(differences))


def _store(cache: PartialCache, task: Task, result: TaskResult) -> None:
    if result.digest != task.digest:
        raise RuntimeError(f"task {task.key!r} came back with digest {result.digest}, "
                           f"expected {task.digest}")
    cache.store(task, result)


def run_all(
    names: Iterable[str] | None = None,
    *,
    quick: bool = False,
    executor: Executor | None = None,
    root: Path = DEFAULT_RESULTS,
    force: bool = False,
    progress: bool = True,
) -> list[RunRecord]:
    """Run experiments in registration order, skipping those already complete.

    An experiment is complete when its folder holds a ``config.json`` with the same config
    digest and code fingerprint and all the files it lists; an interrupted ``all`` therefore
    resumes with the first incomplete experiment, and inside it with the first unfinished
    task.
    """
    records = []
    for name in names or catalog.names():
        experiment = catalog.get(name)
        folder = results_folder(root, name, quick)
        missing = [extra for extra in experiment.extras if not extras.available(extra)]
        if missing:
            extras.warn_missing(missing[0], f"experiment {name} is skipped")
            records.append(RunRecord(name, folder, None, 0, 0, 0.0, skipped=True))
            continue
        previous = read_config(folder)
        if (not force and previous is not None
                and previous.get("config_digest") == config_digest(experiment, quick)
                and previous.get("code_fingerprint") == code_fingerprint(PROJECT_ROOT)):
            records.append(RunRecord(name, folder, None, 0, 0, 0.0, skipped=True))
            continue
        records.append(run_experiment(name, quick=quick, executor=executor, root=root,
                                      progress=progress))
    return records
