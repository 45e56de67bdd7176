import numpy as np
import pytest
from demo_factory import pouring_demonstrations

from baselines.segmentation import (
    features,
    hmm_segmentation,
    label_object,
    label_segmentation,
    runs_of,
)
from deduction import Demonstration


def test_runs_of_merges_short_runs_and_equal_neighbours():
    states = np.array([0, 0, 0, 1, 0, 0, 0, 2, 2, 2, 2, 3])
    assert runs_of(states, 3) == [(0, 6, "state-0"), (7, 11, "state-2")]
    assert runs_of(np.array([5, 1, 1, 1]), 2) == [(0, 3, "state-1")]


def test_label_segmentation_keys_repeats_and_moves():
    labels = ["", "pour:B", "pour:B", "", "pour:B", "", ""]
    demo = Demonstration(np.tile([0.0, 0, 0, 1, 0, 0, 0], (7, 1)), {"B": (0, 0, 0, 0)},
                         labels=labels)
    assert label_segmentation(demo) == [(0, 0, "move>pour:B#1"), (1, 2, "pour:B#1"),
                                        (3, 3, "move>pour:B#2"), (4, 4, "pour:B#2"),
                                        (5, 6, "move>end")]
    assert label_object("pour:B#2", demo) == "B"
    assert label_object("scoop:C#1", demo) == "background"
    with pytest.raises(ValueError, match="labelled"):
        label_segmentation(Demonstration(demo.poses, demo.objects))


def test_hmm_segments_partition_every_demonstration_and_follow_the_pours():
    demos = pouring_demonstrations(np.random.default_rng(0), 6, pour_samples=(8, 10),
                                   move_samples=(5, 7))
    assert features(demos[0], ("B", "C", "background")).shape == (demos[0].length, 12)
    runs, scores = hmm_segmentation(demos, ("B", "C", "background"), (3, 5), 3, seed=0)
    assert set(scores) == {3, 5}
    for demo, demo_runs in zip(demos, runs, strict=True):
        covered = np.concatenate([np.arange(a, b + 1) for a, b, _ in demo_runs])
        np.testing.assert_array_equal(covered, np.arange(demo.length))
        assert len(demo_runs) >= 3  # at least: before, between and after the two pours


def test_a_number_of_states_whose_em_degenerates_is_skipped(monkeypatch):
    import baselines.segmentation as segmentation

    class Degenerating(segmentation.GaussianHMM):
        def fit(self, X, lengths=None):  # noqa: N803 - hmmlearn's names
            super().fit(X, lengths)
            if self.n_components == 5:  # as hmmlearn leaves a state without samples
                self.means_ = np.full_like(self.means_, np.nan)
            return self

    monkeypatch.setattr(segmentation, "GaussianHMM", Degenerating)
    demos = pouring_demonstrations(np.random.default_rng(0), 6, pour_samples=(8, 10),
                                   move_samples=(5, 7))
    runs, scores = hmm_segmentation(demos, ("B", "C", "background"), (3, 5), 3, seed=0)
    assert set(scores) == {3} and len(runs) == 6
    with pytest.raises(ValueError, match="every EM degenerated"):
        hmm_segmentation(demos, ("B", "C", "background"), (5,), 3, seed=0)
