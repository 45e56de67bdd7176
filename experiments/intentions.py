"""Whether a quick run found the intention the committed full run found.

A quick run (``python -m experiments run NAME --quick``) trains on fewer demonstrations, so it
may derive another intention than the full run whose results are committed in
``results/<name>/table.csv``. Every table that reports the intention found has a column of
:data:`INTENTION_COLUMNS` (``derived_order``: the objects of V*'s events in order, e.g.
``jar toast``; ``intention_found``: True/False where it is one outcome). Rows are matched by
the setting columns both tables share (:data:`KEY_COLUMNS`), or one to one when each table has
one row; a count of repetitions (``intention_found`` of 5) is no single intention and is not
compared.
"""

from __future__ import annotations

from pathlib import Path

from experiments.outcome import Cell, Table, format_cell
from experiments.results import read_table_csv

INTENTION_COLUMNS = ("derived_order", "intention_found")
KEY_COLUMNS = ("setting", "task", "cups", "order", "sweep", "k", "redundant_share")
_ONE_OUTCOME = ("True", "False")  # intention_found as one outcome, not a count


def _text(cell: Cell) -> str:
    return format_cell(cell).strip()


def _keys(table: Table, row: tuple[Cell, ...], columns: tuple[str, ...]) -> tuple[str, ...]:
    return tuple(_text(row[table.columns.index(c)]) for c in columns)


def intention_differences(quick: Table, committed: Path) -> list[str]:
    """One line per row and intention column where ``quick`` differs from the committed full
    table at ``committed`` (``results/<name>/table.csv``); empty when they agree or there is
    no committed table to compare with."""
    if not committed.is_file():
        return []
    try:
        full = read_table_csv(committed)
    except (OSError, ValueError):
        return []
    compared = [c for c in INTENTION_COLUMNS if c in quick.columns and c in full.columns]
    if not compared:
        return []
    keys = tuple(c for c in KEY_COLUMNS if c in quick.columns and c in full.columns)
    if keys:
        by_key = {_keys(full, row, keys): row for row in full.rows}
        pairs = [(row, by_key.get(_keys(quick, row, keys))) for row in quick.rows]
    elif len(quick.rows) == len(full.rows) == 1:
        pairs = [(quick.rows[0], full.rows[0])]
    else:
        return []
    lines = []
    for row, other in pairs:
        if other is None:
            continue
        where = ", ".join(f"{k}={v}" for k, v in zip(keys, _keys(quick, row, keys),
                                                      strict=True))
        for column in compared:
            mine = _text(row[quick.columns.index(column)])
            theirs = _text(other[full.columns.index(column)])
            if column == "intention_found" and not {mine, theirs} <= set(_ONE_OUTCOME):
                continue
            if mine != theirs:
                lines.append(f"{column} {mine!r} differs from the full run's {theirs!r} "
                             f"({committed}{'; ' + where if where else ''}): the quick size "
                             "found another intention")
    return lines
