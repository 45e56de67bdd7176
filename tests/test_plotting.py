"""Tests of deduction.plotting: the Fig. 4.6-style figure of a deduction."""

import numpy as np
import pytest
from demo_factory import pouring_demonstrations

from deduction import deduce
from deduction.plotting import OBJECT_COLOURS, colours_for, intentions_figure, tilt_degrees


@pytest.fixture(scope="module")
def deduced():
    demos = pouring_demonstrations(np.random.default_rng(5), 3, names=("B", "C"))
    return demos, deduce(demos)


def test_one_panel_per_demonstration_with_a_bar_per_segment(deduced, tmp_path):
    demos, result = deduced
    figure = intentions_figure(result, demos, tmp_path / "f.png")
    panels = [a for a in figure.axes if a.get_title(loc="left")]
    assert len(panels) == len(demos)
    assert "(optimal)" in panels[result.validating_index].get_title(loc="left")
    assert sum("(optimal)" in a.get_title(loc="left") for a in panels) == 1
    for panel, segments in zip(panels, result.motion_indices, strict=True):
        bars = [box for collection in panel.collections for box in collection.get_paths()]
        assert len(bars) == len(segments)
        lanes = [t.get_text() for t in panel.get_yticklabels()]
        assert lanes == list(result.object_names)
    assert (tmp_path / "f.png").stat().st_size > 0


def test_colours_and_tilt():
    colours = colours_for(("B", "pan", "background", "lid"))
    assert colours["B"] == OBJECT_COLOURS["B"] and colours["pan"] != colours["lid"]
    upright = np.array([[0, 0, 0, 1, 0, 0, 0], [0, 0, 0, np.sqrt(0.5), np.sqrt(0.5), 0, 0]])
    np.testing.assert_allclose(tilt_degrees(upright), [0.0, 90.0], atol=1e-9)


def test_demonstrations_must_match_the_deduction(deduced):
    demos, result = deduced
    with pytest.raises(ValueError, match="2 demonstrations for a deduction of 3"):
        intentions_figure(result, demos[:2])
