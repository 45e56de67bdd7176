"""Tests of the video captions (sim/task/captions.py)."""

from __future__ import annotations

import numpy as np
import pytest

from sim.task import captions
from sim.world.render import caption_at


def test_labels_become_events_with_their_sample_ranges() -> None:
    labels = np.array(["", "pour:B", "pour:B", "", "pour:C", "scoop:jar", "spread:toast"])
    assert captions.label_events(labels) == [
        (1, 2, "pour into B"), (4, 4, "pour into C"), (5, 5, "scoop from the jar"),
        (6, 6, "spread jam on the toast")]
    assert captions.label_events(["pour:B"], "coffee") == [(0, 0, "empty the spoon into B")]
    with pytest.raises(ValueError, match="unknown action"):
        captions.label_text("throw", "B")


def test_segments_name_the_task_action_and_skip_the_background_of_pouring() -> None:
    segments = [(13, 21, "background"), (22, 47, "B"), (67, 99, "C")]
    assert captions.segment_events("pouring", segments) == [(22, 47, "pour into B"),
                                                             (67, 99, "pour into C")]
    assert captions.segment_events("coffee", [(3, 9, "background")]) == [
        (3, 9, "scoop from a jar")]
    with pytest.raises(ValueError, match="unknown task"):
        captions.segment_events("juggling", segments)


def test_execution_captions_follow_the_slowed_clock() -> None:
    events = [(30, 60, "pour into B"), (90, 120, "pour into C")]
    shown = captions.execution_captions(events, 30.0, time_scale=2.0, offset=0.25)
    assert caption_at(shown, 0.1) == "hold still"
    assert caption_at(shown, 1.0) == "move"  # sample 11 at 2x slower
    assert caption_at(shown, 0.25 + 45 / 30 * 2.0) == "pour into B"
    assert caption_at(shown, 0.25 + 75 / 30 * 2.0) == "move"
    assert caption_at(shown, 0.25 + 100 / 30 * 2.0) == "pour into C"
    assert caption_at(shown, 100.0) == "move"
    with pytest.raises(ValueError, match="positive"):
        captions.execution_captions(events, 0.0)
