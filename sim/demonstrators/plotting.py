"""Plots of a demonstration in the manner of Figs. 4.6, 4.11 and 4.18.

Left: the tilt angle of vessel A (pouring) or the height of the tool (coffee, jam) over time,
the ground-truth actions as coloured blocks (and, if given, a deduction's segments as a
strip of blocks above them). Right: the XY path of the tool with the objects.
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.patches import Circle, Polygon  # noqa: E402

from deduction import BACKGROUND, Demonstration, Segment  # noqa: E402
from sim.demonstrators.labels import label_runs  # noqa: E402
from sim.poses import tilt_angle  # noqa: E402
from sim.world.layout import COFFEE_JAR_PLACES  # noqa: E402
from sim.world.props import JAR, TOAST, VESSEL  # noqa: E402

# The dissertation's block colours: B yellow, C green, D blue, E purple (Fig. 4.6); in coffee
# the background (jars C, D, E) green and B yellow (Fig. 4.11); jam: jar green, toast blue.
COLOURS = {"B": "gold", "C": "limegreen", "D": "royalblue", "E": "mediumorchid",
           BACKGROUND: "limegreen", "jar": "limegreen", "toast": "royalblue"}


def task_of(demonstration: Demonstration) -> str:
    """"pouring", "coffee" or "jam", from the demonstration's object names."""
    names = set(demonstration.object_names) - {BACKGROUND}
    if names == {"B", "C", "D", "E"}:
        return "pouring"
    if names == {"B"}:
        return "coffee"
    if names == {"jar", "toast"}:
        return "jam"
    raise ValueError(f"objects {sorted(names)} are those of no task (pouring: B-E, coffee: B, "
                     f"jam: jar and toast)")


def _colour(target: str, task: str) -> str:
    if task == "coffee" and target in COFFEE_JAR_PLACES:
        return COLOURS[BACKGROUND]
    return COLOURS.get(target, "grey")


def _draw_objects(axis: plt.Axes, demonstration: Demonstration, task: str) -> None:
    for name, (x, y, _, yaw) in demonstration.objects.items():
        if name == BACKGROUND:
            continue
        if name == "toast":
            corners = np.array([[-1, -1], [1, -1], [1, 1], [-1, 1]]) * [TOAST.size_x / 2,
                                                                         TOAST.size_y / 2]
            turn = np.array([[np.cos(yaw), -np.sin(yaw)], [np.sin(yaw), np.cos(yaw)]])
            patch = Polygon(corners @ turn.T + [x, y], closed=True, alpha=0.35,
                            color=COLOURS["toast"])
        else:
            radius = JAR.radius if name == "jar" else VESSEL.outer_radius
            patch = Circle((x, y), radius, alpha=0.35, color=_colour(name, task))
        axis.add_patch(patch)
        axis.annotate(name, (x, y), ha="center", va="center", fontsize=8)
    if task == "coffee":
        for name, (x, y, _, _) in COFFEE_JAR_PLACES.items():
            axis.add_patch(Circle((x, y), JAR.radius, alpha=0.25, color=COLOURS[BACKGROUND]))
            axis.annotate(name, (x, y), ha="center", va="center", fontsize=8)


def plot_demonstration(demonstration: Demonstration, path: str | os.PathLike[str] | None = None,
                       segments: Sequence[Segment] | None = None,
                       title: str | None = None) -> plt.Figure:
    """Draw one demonstration; save it to ``path`` (PNG, ...) when given.

    Parameters
    ----------
    demonstration : Demonstration
        With labels (from a virtual demonstrator) or without.
    path : path, optional
        Where to save the figure.
    segments : sequence of Segment, optional
        A deduction's delicate motions of this demonstration, drawn as a strip above.
    title : str, optional
    """
    task = task_of(demonstration)
    times = np.arange(demonstration.length) / demonstration.rate
    figure, (series, plane) = plt.subplots(1, 2, figsize=(11, 4),
                                           gridspec_kw={"width_ratios": [1.6, 1]})
    if task == "pouring":
        values, ylabel = np.degrees(tilt_angle(demonstration.poses[:, 3:])), "tilt angle (deg)"
    else:
        values, ylabel = demonstration.poses[:, 2] * 100.0, "height (cm)"
    top = float(values.max()) * 1.1 + 1e-9
    if demonstration.labels is not None:
        for run in label_runs(demonstration.labels):
            series.axvspan(times[run.start], times[run.end], ymax=0.85, alpha=0.4,
                           color=_colour(run.target, task),
                           label=f"{run.action}:{run.target}")
    for segment in segments or ():
        series.axvspan(times[segment.start], times[segment.end], ymin=0.88, ymax=1.0,
                       color=_colour(segment.obj, task), alpha=0.9)
    series.plot(times, values, color="black", linewidth=1.2)
    series.set(xlabel="time (s)", ylabel=ylabel, xlim=(0, times[-1]), ylim=(0, top / 0.85))
    handles, names = series.get_legend_handles_labels()
    unique = dict(zip(names, handles, strict=True))
    if unique:
        series.legend(unique.values(), unique.keys(), fontsize=7, loc="upper right")
    _draw_objects(plane, demonstration, task)
    plane.plot(demonstration.poses[:, 0], demonstration.poses[:, 1], color="black",
               linewidth=1.0)
    plane.plot(*demonstration.poses[0, :2], "o", color="black", markersize=4)
    plane.set(xlabel="x (m)", ylabel="y (m)", aspect="equal")
    plane.autoscale_view()
    if title:
        figure.suptitle(title)
    figure.tight_layout()
    if path is not None:
        figure.savefig(path, dpi=110)
    return figure
