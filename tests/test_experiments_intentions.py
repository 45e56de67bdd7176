"""A quick run says when it found another intention than the committed full run
(experiments/intentions.py, experiments/runner.py)."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

from experiments_toy import NAME, TOY, ensure_registered, make_tasks, reduce

from experiments import registry
from experiments.cli import main
from experiments.executors import LocalExecutor
from experiments.intentions import intention_differences
from experiments.outcome import Outcome, Table
from experiments.results import table_csv
from experiments.runner import run_experiment

INLINE = LocalExecutor(workers=1)
ORDERED = f"{NAME}-ordered"


def committed(folder: Path, table: Table) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / "table.csv"
    path.write_text(table_csv(table))
    return path


def test_one_row_tables_compare_the_derived_order(tmp_path: Path) -> None:
    full = committed(tmp_path, Table(("training", "derived_order", "intention_found"),
                                     ((10, "jar toast", True),)))
    quick = Table(("training", "derived_order", "intention_found"), ((4, "toast", False),))
    lines = intention_differences(quick, full)
    assert len(lines) == 2
    assert "derived_order 'toast' differs from the full run's 'jar toast'" in lines[0]
    assert "intention_found 'False'" in lines[1] and str(full) in lines[1]
    same = Table(("training", "derived_order", "intention_found"), ((4, "jar toast", True),))
    assert intention_differences(same, full) == []


def test_rows_match_by_their_setting_and_counts_are_not_compared(tmp_path: Path) -> None:
    full = committed(tmp_path, Table(("setting", "derived_order", "intention_found"),
                                     (("pour-2-same", "B C", 5.0), ("pour-3-same", "B C D", 5.0))))
    quick = Table(("setting", "derived_order", "intention_found"),
                  (("pour-3-same", "B D C", 2), ("pour-4-same", "B C D E", 1)))
    (line,) = intention_differences(quick, full)
    assert "'B D C'" in line and "'B C D'" in line and "setting=pour-3-same" in line


def test_nothing_to_compare_without_a_committed_table_or_column(tmp_path: Path) -> None:
    quick = Table(("derived_order",), (("toast",),))
    assert intention_differences(quick, tmp_path / "none" / "table.csv") == []
    other = committed(tmp_path, Table(("error_m",), ((0.1,),)))
    assert intention_differences(quick, other) == []


def reduce_ordered(config: Any, results: Mapping[str, Any]) -> Outcome:
    """The toy's outcome with the intention a quick size (3 tasks) gets wrong."""
    outcome = reduce(config, results)
    order = "jar toast" if config.count == 5 else "toast"
    return replace(outcome, table=Table(("derived_order",), ((order,),)))


def ordered_tasks(config: Any) -> list:
    return [replace(task, experiment=ORDERED) for task in make_tasks(config)]


def test_a_quick_run_notes_the_differing_intention(tmp_path: Path, capsys) -> None:
    ensure_registered()
    if ORDERED not in registry.registered():
        registry.register(replace(TOY, name=ORDERED, make_tasks=ordered_tasks,
                                  reduce=reduce_ordered))
    quick = run_experiment(ORDERED, quick=True, executor=INLINE, root=tmp_path, progress=False)
    assert quick.differences == ()  # no full run committed yet
    run_experiment(ORDERED, executor=INLINE, root=tmp_path, progress=False)
    record = run_experiment(ORDERED, quick=True, executor=INLINE, root=tmp_path,
                            progress=False)
    (line,) = record.differences
    assert "'toast' differs from the full run's 'jar toast'" in line
    assert "quick size found another intention" in (record.folder / "table.md").read_text()
    assert main(["run", ORDERED, "--quick", "--out", str(tmp_path), "--no-progress"]) == 0
    out = capsys.readouterr().out
    assert "note: derived_order 'toast' differs from the full run's 'jar toast'" in out
