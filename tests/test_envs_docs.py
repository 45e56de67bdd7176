"""The Gymnasium-style docstrings of the ToolHandling environments match their signatures
and spaces (sim/envs/docs.py fills the shared sections in)."""

from __future__ import annotations

import inspect
import re

import numpy as np
import pytest

from sim.envs.coffee import CoffeeEnv
from sim.envs.docs import documented
from sim.envs.jam import FruitJamEnv
from sim.envs.pouring import PouringEnv

ENVIRONMENTS = (PouringEnv, CoffeeEnv, FruitJamEnv)


def section(doc: str, title: str) -> str:
    """The text of ``## title`` up to the next ``##`` heading."""
    match = re.search(rf"^\s*## {re.escape(title)}\n(.*?)(?=^\s*## |\Z)", doc, re.S | re.M)
    assert match, f"no section '## {title}'"
    return match.group(1)


def table(text: str) -> list[list[str]]:
    """Rows of the first markdown table in ``text`` (header and rule dropped), cells stripped;
    ``\\|`` is a literal bar inside a cell."""
    rows = [line.strip() for line in text.splitlines() if line.strip().startswith("|")]
    assert len(rows) >= 2 and set(rows[1]) <= set("|- "), f"no markdown table in {text!r}"
    cells = [re.split(r"(?<!\\)\|", row.strip("|")) for row in rows[2:]]
    return [[cell.strip().replace("\\|", "|") for cell in row] for row in cells]


def code(cell: str) -> str:
    assert cell.startswith("`") and cell.endswith("`"), f"cell {cell!r} is not `code`"
    return cell[1:-1]


@pytest.mark.parametrize("cls", ENVIRONMENTS, ids=lambda c: c.__name__)
def test_arguments_table_matches_the_signature(cls) -> None:
    rows = table(section(cls.__doc__, "Arguments"))
    signature = inspect.signature(cls.__init__)
    parameters = [p for p in signature.parameters.values() if p.name != "self"]
    assert [code(r[0]) for r in rows] == [p.name for p in parameters]
    for row, parameter in zip(rows, parameters, strict=True):
        assert code(row[1]) == parameter.annotation, parameter.name
        assert code(row[2]) == repr(parameter.default), parameter.name
        assert row[3], f"{parameter.name} has no description"


@pytest.mark.parametrize("cls", ENVIRONMENTS, ids=lambda c: c.__name__)
def test_observation_table_matches_the_space(cls) -> None:
    rows = table(section(cls.__doc__, "Observation Space"))
    space = cls().observation_space
    keys = [code(r[0]) for r in rows]
    assert len(keys) == len(set(keys)) and set(keys) == set(space.spaces)  # Dict sorts its keys
    for row in rows:
        assert row[1] == str(space[code(row[0])].shape), code(row[0])


@pytest.mark.parametrize("cls", ENVIRONMENTS, ids=lambda c: c.__name__)
def test_action_table_matches_the_joint_space(cls) -> None:
    rows = table(section(cls.__doc__, "Action Space"))
    space = cls().action_space
    assert [int(r[0]) for r in rows] == list(range(space.shape[0]))
    np.testing.assert_allclose([float(r[2]) for r in rows], np.rad2deg(space.low), atol=1e-9)
    np.testing.assert_allclose([float(r[3]) for r in rows], np.rad2deg(space.high), atol=1e-9)


@pytest.mark.parametrize("cls", ENVIRONMENTS, ids=lambda c: c.__name__)
def test_every_section_is_there_and_filled(cls) -> None:
    for title in ("Description", "Action Space", "Observation Space", "Rewards", "Success",
                  "Starting State", "Episode End", "Arguments"):
        assert section(cls.__doc__, title).strip(), title
    assert not re.search(r"\{[a-z_]+\}", cls.__doc__), "a shared section was not filled in"


def test_a_drifted_docstring_is_caught() -> None:
    @documented(objects="(1, 4)", names="x")
    class Drifted:
        """Doc.

        ## Arguments
        | Parameter | Type | Default | Description |
        |-----------|------|---------|-------------|
        | `cups` | `int` | `3` | a default that drifted |
        """

        def __init__(self, cups: int = 2) -> None:
            self.cups = cups

    with pytest.raises(AssertionError):
        test_arguments_table_matches_the_signature(Drifted)
