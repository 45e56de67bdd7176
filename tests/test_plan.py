"""deduction.plan: the allowed order with the shortest tool path."""

import numpy as np
import pytest
from benchmarks.synthetic_pouring import pouring_demonstrations
from demo_factory import new_table

from deduction import deduce, generate, ordered_trajectory, plan_order
from deduction.reorder import path_length


@pytest.fixture(scope="module")
def four_cups():
    demos = pouring_demonstrations(4, np.random.default_rng(3), targets=4, duration=5.0)
    return demos, deduce(demos)


def test_plan_order_is_never_longer_than_v_stars_order(four_cups):
    demos, result = four_cups
    rng = np.random.default_rng(7)
    for _ in range(5):
        objects = new_table(rng, "BCDE")
        start, end = demos[0].poses[0], demos[0].poses[-1]
        plan = plan_order(result, objects, start, end)
        assert plan.path_length <= plan.validating_path_length + 1e-12
        assert plan.validating_path_length == pytest.approx(
            path_length(generate(result, objects, start, end)))
        assert result.precedence.violation(plan.order) is None
        assert plan.exact and plan.candidates == len(list(result.precedence.allowed_orders()))
        lengths = [ordered_trajectory(result, objects, start, end, o).path_length
                   for o in result.precedence.allowed_orders()]
        assert plan.path_length == pytest.approx(min(lengths))


def test_plan_orders_heuristic_beyond_the_exact_limit(four_cups, monkeypatch):
    import deduction.plan as plan_module

    demos, result = four_cups
    objects = new_table(np.random.default_rng(8), "BCDE")
    start, end = demos[0].poses[0], demos[0].poses[-1]
    if len(list(result.precedence.allowed_orders())) < 2:
        pytest.skip("a single allowed order")
    monkeypatch.setattr(plan_module, "EXACT_ORDERS", 1)
    plan = plan_order(result, objects, start, end)
    assert not plan.exact
    assert plan.path_length <= plan.validating_path_length + 1e-12
    assert result.precedence.violation(plan.order) is None
