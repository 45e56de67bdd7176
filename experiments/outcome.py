"""What a reducer produces: a table, figures and notes, before anything is written."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

Cell = str | int | float | None


@dataclass(frozen=True)
class Table:
    """A results table: column names and rows of cells (str, int, float or None = n/a)."""

    columns: tuple[str, ...]
    rows: tuple[tuple[Cell, ...], ...]

    def __post_init__(self) -> None:
        for index, row in enumerate(self.rows):
            if len(row) != len(self.columns):
                raise ValueError(
                    f"table row {index} has {len(row)} cells for {len(self.columns)} columns "
                    f"{list(self.columns)}"
                )

    @classmethod
    def from_records(cls, records: Sequence[Mapping[str, Cell]]) -> Table:
        """A table from dicts: every key of any record is a column (in the order keys are
        first met), a record without it has None (n/a) there."""
        if not records:
            raise ValueError("a table needs at least one record")
        columns = tuple(dict.fromkeys(key for record in records for key in record))
        return cls(columns, tuple(tuple(r.get(c) for c in columns) for r in records))

    def column(self, name: str) -> list[Cell]:
        """The cells of one column."""
        if name not in self.columns:
            raise KeyError(f"no column {name!r}; columns: {list(self.columns)}")
        index = self.columns.index(name)
        return [row[index] for row in self.rows]

    def numeric_cells(self) -> list[float]:
        """Every float or int cell (for the finite-outputs regression check)."""
        return [
            float(c) for row in self.rows for c in row
            if isinstance(c, int | float) and not isinstance(c, bool)
        ]


@dataclass(frozen=True)
class Outcome:
    """The reduced result of one experiment.

    Parameters
    ----------
    table : Table or None
        Written as ``table.csv`` and ``table.md``.
    figures : mapping of file stem to matplotlib Figure
        Written as ``<stem>.png``.
    notes : str
        Markdown placed under the table in ``table.md`` (sources, what is missing, why).
    summary : dict
        Small JSON-able facts printed by the CLI and stored in ``config.json``.
    """

    table: Table | None = None
    figures: Mapping[str, Any] = field(default_factory=dict)
    notes: str = ""
    summary: Mapping[str, Any] = field(default_factory=dict)


def format_cell(cell: Cell) -> str:
    """A cell as written in CSV and Markdown: floats with 6 significant digits, None as n/a."""
    if cell is None:
        return "n/a"
    if isinstance(cell, float):
        return "nan" if math.isnan(cell) else f"{cell:.6g}"
    return str(cell)
