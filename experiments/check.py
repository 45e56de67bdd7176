"""``python -m experiments check``: a fresh run against the committed results.

The fresh run uses the size recorded in the committed ``config.json`` and writes to a
temporary folder; then ``table.csv`` is compared cell by cell: text exactly, numbers within
the experiment's per-column ``Tolerance`` (wall-clock columns are shown but not compared).
"""

from __future__ import annotations

import math
import tempfile
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path

from experiments import catalog
from experiments.executors import Executor
from experiments.outcome import Table
from experiments.registry import Experiment
from experiments.results import read_config, read_table_csv
from experiments.runner import DEFAULT_RESULTS, results_folder, run_experiment


@dataclass(frozen=True)
class Mismatch:
    """One cell that differs beyond its tolerance."""

    row: int
    column: str
    committed: object
    fresh: object

    def __str__(self) -> str:
        return f"row {self.row}, column {self.column!r}: committed {self.committed!r}, " \
               f"fresh {self.fresh!r}"


@dataclass(frozen=True)
class CheckReport:
    """The verdict for one experiment."""

    name: str
    status: str  # "pass", "fail" or "skipped"
    detail: str
    mismatches: tuple[Mismatch, ...] = ()


def _close(committed: object, fresh: object, rtol: float, atol: float) -> bool:
    if isinstance(committed, float) and isinstance(fresh, float):
        if math.isnan(committed) or math.isnan(fresh):
            return math.isnan(committed) and math.isnan(fresh)
        return abs(fresh - committed) <= atol + rtol * abs(committed)
    return committed == fresh


def compare_tables(experiment: Experiment, committed: Table, fresh: Table) -> list[Mismatch]:
    """Cells of ``fresh`` that differ from ``committed`` beyond the experiment's tolerances."""
    if committed.columns != fresh.columns:
        return [Mismatch(-1, "<columns>", committed.columns, fresh.columns)]
    if len(committed.rows) != len(fresh.rows):
        return [Mismatch(-1, "<rows>", len(committed.rows), len(fresh.rows))]
    mismatches = []
    for index, (old, new) in enumerate(zip(committed.rows, fresh.rows, strict=True)):
        for column, a, b in zip(committed.columns, old, new, strict=True):
            tolerance = experiment.tolerance(column)
            if tolerance.compare and not _close(a, b, tolerance.rtol, tolerance.atol):
                mismatches.append(Mismatch(index, column, a, b))
    return mismatches


def check(
    names: Iterable[str] | None = None,
    *,
    root: Path = DEFAULT_RESULTS,
    executor: Executor | None = None,
    progress: bool = True,
) -> list[CheckReport]:
    """Rerun each experiment that has committed results and compare its table."""
    reports = []
    for name in names or catalog.names():
        experiment = catalog.get(name)
        committed_folder = results_folder(root, name, quick=False)
        record = read_config(committed_folder)
        if record is None:
            reports.append(CheckReport(name, "skipped", f"no committed results in "
                                                        f"{committed_folder}"))
            continue
        quick = record.get("size") == "quick"
        if not (committed_folder / "table.csv").is_file():
            reports.append(CheckReport(name, "skipped", "committed results have no table.csv"))
            continue
        with tempfile.TemporaryDirectory(prefix=f"check-{name}-") as scratch:
            fresh_run = run_experiment(name, quick=quick, executor=executor, root=Path(scratch),
                                       resume=False, progress=progress)
            fresh = read_table_csv(fresh_run.folder / "table.csv")
        committed = read_table_csv(committed_folder / "table.csv")
        mismatches = compare_tables(experiment, committed, fresh)
        status = "fail" if mismatches else "pass"
        detail = f"{len(committed.rows)} rows compared at {record.get('size')} size"
        reports.append(CheckReport(name, status, detail, tuple(mismatches)))
    return reports
