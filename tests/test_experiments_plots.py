import numpy as np
import pytest

from deduction import Demonstration
from experiments.plots import (
    _pieces,
    colour,
    curves_figure,
    feature,
    generated_vs_human_figure,
    intentions_figure,
)


def _demo(length: int = 20) -> Demonstration:
    poses = np.zeros((length, 7))
    poses[:, 0] = np.linspace(0.2, 0.4, length)
    poses[:, 2] = 0.1
    poses[:, 3] = 1.0
    labels = np.array([""] * 5 + ["pour:B"] * 6 + [""] * (length - 11))
    return Demonstration(poses, {"B": (0.3, 0.0, 0.0, 0.0)}, 30.0, labels)


def test_pieces_cut_the_trajectory_into_moves_and_delicate_motions():
    assert _pieces(20, [(5, 9, "B"), (12, 15, "C")]) == [
        (0, 5, None), (5, 9, "B"), (9, 12, None), (12, 15, "C"), (15, 19, None)]
    assert _pieces(10, [(0, 9, "B")]) == [(0, 9, "B")]


def test_intentions_figure_has_a_panel_per_demonstration_and_a_block_per_event():
    demos = [_demo(), _demo(24)]
    figure = intentions_figure(demos, [[(5, 10, "B")], [(4, 8, "B"), (12, 14, "background")]],
                               1, "height", "test")
    axes = figure.axes
    assert len(axes) == 2 and "(optimal)" in axes[1].get_title(loc="left")
    assert len(axes[0].patches) == 1 and len(axes[1].patches) == 2


def test_generated_vs_human_figure_draws_the_objects():
    demo = _demo()
    figure = generated_vs_human_figure(demo, demo.poses, [(5, 10, "B")], "test")
    xy = figure.axes[0]
    assert len(xy.patches) == 1  # vessel B
    assert len(xy.lines) == 1 + 3  # human, then move / B / move


def test_features_and_colours():
    demo = _demo()
    np.testing.assert_allclose(feature(demo.poses, "height"), 0.1)
    np.testing.assert_allclose(feature(demo.poses, "tilt"), 0.0, atol=1e-6)
    with pytest.raises(ValueError, match="'tilt' or 'height'"):
        feature(demo.poses, "speed")
    assert colour("B") == "gold" and colour("unknown") == "tab:gray"
    figure = curves_figure([2, 3], {"a": ([1.0, 2.0], [0.1, 0.1])}, "x", "y", "t")
    assert figure.axes[0].get_xlabel() == "x"
