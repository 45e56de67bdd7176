import math

import demo_factory
import numpy as np
import pytest

from deduction import Demonstration
from experiments.protocol import SplitResult, evaluate_split, random_split, setting_stats


def _demos(seed: int = 1, count: int = 5, shuffle: bool = False) -> list[Demonstration]:
    rng = np.random.default_rng(seed)
    return demo_factory.pouring_demonstrations(rng, count, names=("B", "C"),
                                               pour_samples=(6, 7), move_samples=(4, 5),
                                               shuffle_order=shuffle)


def test_random_split_is_a_seeded_partition():
    train, rest = random_split(10, 4, np.random.default_rng(0))
    assert len(train) == 4 and sorted(train + rest) == list(range(10))
    assert (train, rest) == random_split(10, 4, np.random.default_rng(0))
    with pytest.raises(ValueError, match="training demonstrations"):
        random_split(5, 5, np.random.default_rng(0))


def test_evaluate_split_finds_the_pours_and_measures_the_tests():
    from deduction import deduce, dtw_position_error, generate

    demos = _demos()
    split = evaluate_split(demos, (0, 1, 2), (3, 4), match_order=True)
    assert split.order == ("B", "C") and split.correct
    assert split.test == (3, 4) and len(split.errors) == 2
    assert all(math.isfinite(e) and e >= 0 for e in split.errors)
    assert len(split.intentions) == 3 and split.validating in (0, 1, 2)
    # the error is the one of an independent deduction, generation and DTW
    result = deduce([demos[i] for i in (0, 1, 2)])
    generated = generate(result, dict(demos[3].objects), demos[3].poses[0], demos[3].poses[-1],
                         joins="faithful")  # the chapter-4 reproductions' form
    assert split.errors[0] == pytest.approx(dtw_position_error(generated, demos[3].poses))
    np.testing.assert_allclose(split.example, generated)
    assert split.mean_error == pytest.approx(np.mean(split.errors))


def test_order_filter_keeps_only_tests_in_the_generated_order():
    demos = _demos(seed=4, count=8, shuffle=True)
    orders = [tuple(dict.fromkeys(lab.split(":")[1] for lab in d.labels if lab)) for d in demos]
    split = evaluate_split(demos, (0, 1, 2), tuple(range(3, 8)), match_order=True)
    assert split.test == tuple(i for i in range(3, 8) if orders[i] == split.order)
    unfiltered = evaluate_split(demos, (0, 1, 2), tuple(range(3, 8)), match_order=False,
                                max_tests=2)
    assert unfiltered.test == (3, 4)


def _split(errors: tuple[float, ...], correct: bool, strict: bool, seconds: float) -> SplitResult:
    return SplitResult(train=(0, 1), test=tuple(range(len(errors))), validating=0, segments=(),
                       events=(), order=(), correct=correct, errors=errors,
                       deduce_seconds=seconds, score=0.0, example=None, strict=strict)


def test_setting_stats_average_the_repetitions_that_have_tests():
    splits = [_split((0.01, 0.03), True, True, 1.0), _split((), False, False, 2.0),
              _split((0.05,), True, False, 3.0)]
    stats = setting_stats(splits)
    assert stats["repetitions"] == 3 and stats["repetitions_with_tests"] == 2
    assert stats["comparisons"] == 3
    assert stats["error_m"] == pytest.approx((0.02 + 0.05) / 2)  # mean of the splits' means
    assert stats["error_sd_m"] == pytest.approx(0.015)
    assert (stats["intention_found"], stats["intention_found_strict"]) == (2, 1)
    assert stats["deduce_s"] == pytest.approx(2.0)
    empty = setting_stats([_split((), False, False, 1.0)])
    assert empty["error_m"] is None and empty["error_sd_m"] is None
    assert empty["repetitions_with_tests"] == 0


def test_timed_deductions_run_on_one_thread_whatever_the_machine(monkeypatch):
    import deduction
    import experiments.protocol as protocol

    asked = []

    def recording_deduce(demos, **options):
        asked.append(options.get("workers"))
        return "result"

    monkeypatch.setattr(deduction, "deduce", recording_deduce)
    monkeypatch.setattr(protocol, "_warmed_up", False)
    result, seconds = protocol.timed_deduce(_demos())
    assert result == "result" and seconds >= 0.0
    assert asked == [1, 1]  # the warm-up and the timed run
