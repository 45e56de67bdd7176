from experiments.redundant import RedundantConfig, make_tasks, mix_key, reduce, redundant_test


def test_a_redundant_test_reports_what_it_found():
    task = make_tasks(RedundantConfig(total=3, tests=1, mixes=((1, 0),)))[0]
    result = redundant_test(dict(task.params), task.rng())
    assert result["success"] == (tuple(result["order"]) == ("B", "C"))
    assert result["strict"] in (True, False) and (result["success"] or not result["strict"])
    assert result["validating_vessels"] in (2, 3) and result["seconds"] > 0
    assert redundant_test(dict(task.params), task.rng())["order"] == result["order"]


def test_reduce_counts_successes_and_lists_wrong_orders():
    config = RedundantConfig(tests=3, mixes=((1, 0), (2, 2)))
    ok = {"order": ["B", "C"], "success": True, "strict": True, "validating_vessels": 2,
          "seconds": 1.0}
    loose = {**ok, "strict": False}  # B, C, with an event on a vessel V* never pours into
    wrong = {"order": ["B", "C", "D"], "success": False, "strict": False,
             "validating_vessels": 3, "seconds": 2.0}
    results = {mix_key((1, 0), 0): ok, mix_key((1, 0), 1): loose, mix_key((1, 0), 2): wrong,
               mix_key((2, 2), 0): wrong, mix_key((2, 2), 1): wrong, mix_key((2, 2), 2): ok}
    table = reduce(config, results).table
    assert table.column("successes") == [2, 1]
    assert table.column("successes_strict") == [1, 1]
    assert table.column("dissertation_successes") == [9, 8]
    assert table.column("wrong_orders") == ["BCD", "BCD"]
    assert table.column("validating_was_redundant") == [1, 2]
    assert table.column("two_vessel_demos") == [7, 4]
