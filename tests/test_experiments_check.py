from dataclasses import replace
from pathlib import Path

import pytest
from experiments_toy import NAME, ensure_registered

from experiments import catalog
from experiments.check import check, compare_tables
from experiments.executors import LocalExecutor
from experiments.outcome import Table
from experiments.registry import Tolerance
from experiments.results import atomic_write_text, read_table_csv, table_csv
from experiments.runner import run_experiment

INLINE = LocalExecutor(workers=1)


@pytest.fixture(autouse=True)
def toy():
    return ensure_registered()


def test_compare_tables_uses_the_column_tolerances(toy, monkeypatch):
    committed = Table(("task", "sum", "seconds"), (("a", 1.0, 3.0),))
    close = Table(("task", "sum", "seconds"), (("a", 1.0 + 1e-12, 99.0),))
    far = Table(("task", "sum", "seconds"), (("a", 1.01, 3.0),))
    renamed = Table(("task", "sum", "seconds"), (("b", 1.0, 3.0),))
    assert compare_tables(toy, committed, close) == []  # seconds are not compared
    assert [m.column for m in compare_tables(toy, committed, far)] == ["sum"]
    assert [m.column for m in compare_tables(toy, committed, renamed)] == ["task"]
    loose = replace(toy, tolerances={**toy.tolerances, "sum": Tolerance(rtol=0.02)})
    assert compare_tables(loose, committed, far) == []
    assert compare_tables(toy, committed, Table(("task",), (("a",),)))[0].column == "<columns>"


def test_check_passes_on_a_faithful_rerun_and_fails_on_altered_results(tmp_path: Path):
    reports = check([NAME], root=tmp_path, executor=INLINE, progress=False)
    assert reports[0].status == "skipped"
    run_experiment(NAME, executor=INLINE, root=tmp_path, progress=False)
    assert check([NAME], root=tmp_path, executor=INLINE, progress=False)[0].status == "pass"
    path = tmp_path / NAME / "table.csv"
    table = read_table_csv(path)
    altered = Table(table.columns, ((table.rows[0][0], table.rows[0][1] + 0.5, 0.0),)
                    + table.rows[1:])
    atomic_write_text(path, table_csv(altered))
    report = check([NAME], root=tmp_path, executor=INLINE, progress=False)[0]
    assert report.status == "fail"
    assert [(m.row, m.column) for m in report.mismatches] == [(0, "sum")]
    assert catalog.get(NAME).name == NAME
