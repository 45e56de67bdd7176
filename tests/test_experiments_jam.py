from experiments import catalog
from experiments.jam import jam_deduction, make_tasks, reduce


def test_jam_deduction_finds_jar_then_toast_and_plots_both_figures():
    config = catalog.get("fig-4.18").quick
    task = make_tasks(config)[0]
    split = jam_deduction(dict(task.params), task.rng())
    assert split.train == tuple(range(config.training))
    assert split.test == tuple(range(config.training, config.training + config.new_environments))
    outcome = reduce(config, {"jam": split})
    row = dict(zip(outcome.table.columns, outcome.table.rows[0], strict=True))
    assert row["derived_order"] == " ".join(split.order)
    assert row["intention_found"] == (split.order == ("jar", "toast"))
    assert row["intention_found_strict"] == split.strict
    assert split.strict <= split.correct
    assert set(outcome.figures) == {"fig-4.18", "fig-4.19"}
    assert len(outcome.figures["fig-4.18"].axes) == config.training
