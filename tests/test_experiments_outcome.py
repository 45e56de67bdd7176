import math

import pytest

from experiments.outcome import Table, format_cell


def test_rows_must_match_columns():
    with pytest.raises(ValueError, match="row 1 has 1 cells for 2 columns"):
        Table(("a", "b"), ((1, 2), (3,)))


def test_from_records_and_column():
    table = Table.from_records([{"a": 1, "b": "x"}, {"a": 2.5, "b": None}])
    assert table.columns == ("a", "b")
    assert table.column("a") == [1, 2.5]
    assert table.numeric_cells() == [1.0, 2.5]
    with pytest.raises(KeyError, match="columns"):
        table.column("c")


def test_from_records_keeps_the_columns_of_later_records():
    # the robustness sweeps' field rows carry robot columns the first rows do not have
    table = Table.from_records([{"sweep": "k", "error": 0.1},
                                {"sweep": "gradient", "error": 0.2, "robot_successes": 3}])
    assert table.columns == ("sweep", "error", "robot_successes")
    assert table.column("robot_successes") == [None, 3]


def test_format_cell():
    assert format_cell(None) == "n/a"
    assert format_cell(0.0512345678) == "0.0512346"
    assert format_cell(math.nan) == "nan"
    assert format_cell("same") == "same"
