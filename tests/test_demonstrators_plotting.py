"""Plots of demonstrations (Figs. 4.6, 4.11, 4.18)."""

import matplotlib.pyplot as plt
import numpy as np
import pytest

from deduction import Demonstration, Segment
from sim.demonstrators import actions, coffee, jam, pouring
from sim.demonstrators.plotting import COLOURS, plot_demonstration, task_of


@pytest.mark.parametrize("task", ["pouring", "coffee", "jam"])
def test_writes_a_figure_with_the_labelled_actions(task, tmp_path):
    rng = np.random.default_rng(0)
    demo = {"pouring": lambda: pouring(("B", "C"), "same", 1, rng),
            "coffee": lambda: coffee(2, 1, rng), "jam": lambda: jam(1, rng)}[task]()[0]
    path = tmp_path / f"{task}.png"
    figure = plot_demonstration(demo, path, segments=[Segment(10, 20, demo.object_names[0])])
    assert path.stat().st_size > 10_000
    series, plane = figure.axes
    legend = [text.get_text() for text in series.get_legend().get_texts()]
    assert legend == list(dict.fromkeys(f"{a}:{t}" for a, t in actions(demo)))
    assert series.get_ylabel() == ("tilt angle (deg)" if task == "pouring" else "height (cm)")
    assert len(plane.patches) >= len(demo.object_names)
    plt.close(figure)


def test_dissertation_colours():
    assert (COLOURS["B"], COLOURS["C"], COLOURS["D"], COLOURS["E"]) == (
        "gold", "limegreen", "royalblue", "mediumorchid")


def test_task_is_told_by_the_objects():
    poses = np.tile([0, 0, 0, 1.0, 0, 0, 0], (3, 1))
    assert task_of(Demonstration(poses, {"jar": (0, 0, 0, 0), "toast": (0, 0, 0, 0)})) == "jam"
    with pytest.raises(ValueError, match="no task"):
        task_of(Demonstration(poses, {"Z": (0, 0, 0, 0)}))
