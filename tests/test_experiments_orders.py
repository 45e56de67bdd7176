"""Tests of experiments.orders: Wilson intervals, random allowed orders, physical order checks."""

import numpy as np
import pytest
from benchmarks.synthetic_pouring import pouring_demonstrations

from deduction import Segment, deduce
from experiments.orders import (
    amounts,
    arrival_order,
    expected_targets,
    order_verified,
    random_other_order,
    rate_cell,
    relative_amounts,
)
from sim.envs.evaluate import wilson_interval


def test_rate_cell_shows_the_count_with_its_wilson_interval():
    low, high = wilson_interval(7, 10)
    assert rate_cell(7, 10) == f"7/10 ({low:.2f}-{high:.2f})"
    low, _ = wilson_interval(10, 10)
    assert rate_cell(10, 10) == f"10/10 ({low:.2f}-1.00)"
    assert rate_cell(0, 0) == "n/a"


def test_random_other_order_is_allowed_and_not_v_stars():
    demos = pouring_demonstrations(4, np.random.default_rng(3), targets=4, duration=5.0)
    result = deduce(demos)
    allowed = set(result.precedence.allowed_orders())
    identity = tuple(range(len(result.events)))
    drawn = {random_other_order(result, np.random.default_rng(seed)) for seed in range(20)}
    if len(allowed) == 1:
        assert drawn == {None}
    else:
        assert drawn <= allowed - {identity} and len(drawn) > 1


def test_pouring_order_is_read_from_the_first_arrivals():
    record = {"first_arrival_s": {"B": 9.1, "C": 4.0, "D": None, "E": 13.2}}
    assert arrival_order("pouring", record, ["B", "C", "E"]) == ["C", "B", "E"]
    assert order_verified("pouring", record, ["C", "B", "E"], ["B", "C", "E"])
    assert not order_verified("pouring", record, ["B", "C", "E"], ["B", "C", "E"])
    # a target that got nothing breaks the order
    assert not order_verified("pouring", record, ["C", "B", "D", "E"], ["B", "C", "D", "E"])


def test_coffee_and_jam_orders():
    assert arrival_order("coffee", {"arrivals": ["C", "C", "D"]}, ["C", "C", "D"]) == ["C", "C",
                                                                                      "D"]
    assert order_verified("coffee", {"arrivals": ["C", "C", "D"]}, ["C", "C", "D"], None)
    assert not order_verified("coffee", {"arrivals": ["C", "D"]}, ["C", "C", "D"], None)
    assert arrival_order("jam", {"dipped": True, "touched_toast_before_dip": False}, None) == [
        "jar", "toast"]
    assert arrival_order("jam", {"dipped": True, "touched_toast_before_dip": True}, None) == [
        "jar"]


def test_expected_targets_follow_the_segments():
    segments = [Segment(0, 5, "background"), Segment(8, 12, "C"), Segment(14, 20, "C"),
                Segment(25, 30, "B")]
    assert expected_targets(segments, ["B", "C"]) == ["C", "B"]


def test_amounts_and_relative_amounts():
    run = {"received": {"B": 30, "C": 100, "D": 0}, "spilled": 2}
    person = {"received": {"B": 60, "C": 80, "D": 1}, "spilled": 0}
    assert amounts("pouring", run) == {"in_B": 30.0, "in_C": 100.0, "in_D": 0.0, "spilled": 2.0}
    assert relative_amounts("pouring", run, person, ["B", "C"]) == pytest.approx(0.5)
    assert relative_amounts("jam", {"coverage": 0.2}, {"coverage": 0.4}, None) == 0.5
    assert relative_amounts("jam", {"coverage": 0.2}, {"coverage": 0.0}, None) is None
    coffee = {"carried_into_B": {"C": 6, "D": 2, "E": 0}}
    assert relative_amounts("coffee", coffee, {"carried_into_B": {"C": 8, "D": 4, "E": 0}},
                            ["C", "C", "D"]) == pytest.approx(0.5)
