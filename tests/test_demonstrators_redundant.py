"""Redundant-operation mixes of Table 4.5."""

import numpy as np
import pytest

from sim.demonstrators.labels import actions
from sim.demonstrators.redundant import REDUNDANT_MIXES, redundant, redundant_plan


def test_mixes_are_the_rows_of_table_4_5():
    assert REDUNDANT_MIXES == {"1+0": (1, 0), "1+1": (1, 1), "2+1": (2, 1), "2+2": (2, 2)}


@pytest.mark.parametrize("mix", sorted(REDUNDANT_MIXES))
def test_plan_has_the_counts_of_the_mix(mix):
    plan = redundant_plan(mix, 8, np.random.default_rng(0))
    three, four = REDUNDANT_MIXES[mix]
    assert len(plan) == 8
    assert sum(len(p) == 3 for p in plan) == three and sum(len(p) == 4 for p in plan) == four
    assert all(p[:2] == ("B", "C") for p in plan)


def test_demonstrations_pour_the_planned_vessels():
    demos = redundant("2+1", 5, np.random.default_rng(3), profile="tidy")
    counts = sorted(len(actions(d)) for d in demos)
    assert counts == [2, 2, 3, 3, 4]
    for demo in demos:
        assert [t for _, t in actions(demo)][:2] == ["B", "C"]  # same order by default


def test_bad_mixes_are_refused():
    with pytest.raises(ValueError, match="Table 4.5 are 1\\+0"):
        redundant("3+0", 8, np.random.default_rng(0))
    with pytest.raises(ValueError, match="at least 6"):
        redundant("2+2", 5, np.random.default_rng(0))
    with pytest.raises(ValueError, match="explicit"):
        redundant("1+0", 8)
