import pytest

from experiments import catalog
from experiments.coffee import CoffeeConfig, coffee_split, make_tasks, reduce, split_key
from experiments.paper import ILLEGIBLE
from experiments.protocol import SplitResult


def _split(error: float, seconds: float, strict: bool = True) -> SplitResult:
    return SplitResult(train=(0, 1), test=(2,), validating=0, segments=(), events=(),
                       order=("background", "B"), correct=True, errors=(error,),
                       deduce_seconds=seconds, score=0.1, example=None, intentions=((), ()),
                       strict=strict)


def test_coffee_split_sees_the_jars_as_background():
    task = make_tasks(catalog.get("table-4.7").quick)[0]
    split = coffee_split(dict(task.params), task.rng())
    assert set(split.order) <= {"background", "B"}
    assert split.correct == (split.order == ("background", "B", "background", "B",
                                             "background", "B"))
    assert len(split.errors) == task.params["max_tests"]


def test_table_uses_eight_training_demonstrations_and_marks_the_illegible_source(monkeypatch):
    config = CoffeeConfig(tasks=(1, 2), train_sizes=(2, 8), repetitions=1, curve_repetitions=1)
    results = {split_key(t, s, 0): _split(0.01 * t + 0.001 * s, 0.1 * s, strict=t == 1)
               for t in (1, 2) for s in (2, 8)}
    monkeypatch.setattr("experiments.coffee._task_figures", lambda *a: {})
    outcome = reduce(config, results)
    assert outcome.table.column("training") == [8, 8]
    assert outcome.table.column("error_m") == pytest.approx([0.018, 0.028])
    assert outcome.table.column("dissertation_error_m") == [ILLEGIBLE, ILLEGIBLE]
    assert outcome.table.column("intention_found") == [1, 1]
    assert outcome.table.column("intention_found_strict") == [1, 0]
    assert {"fig-4.15", "fig-4.16"} <= set(outcome.figures)


def test_the_table_size_gets_the_full_repetitions():
    config = CoffeeConfig()
    assert config.repetitions_at(8) == 5 and config.repetitions_at(4) == 2
    assert len(make_tasks(config)) == 2 * (5 + 6 * 2)
