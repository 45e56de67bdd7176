"""Figures in the style of the dissertation's chapter 4.

- ``intentions_figure``: Figs. 4.6, 4.11, 4.12, 4.18 — a feature (tilt or height) of every
  training demonstration over time, the derived delicate motions as coloured blocks, the
  ground-truth actions as a thin bar beneath.
- ``generated_vs_human_figure``: Figs. 4.7, 4.13, 4.14, 4.19 — the human trajectory (black)
  and the generated one (red moves, coloured delicate motions) in the XY plane with the
  objects, and height and tilt over time.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence

import numpy as np

from deduction import Demonstration
from experiments.analysis import label_runs, tilt_angle

SegmentTuple = tuple[int, int, str]

#: Object colours of the dissertation's figures (B yellow, C green, D blue, E purple; coffee:
#: background green, B yellow; jam: jar green, toast blue). The background is an olive green
#: so that it stays apart from the jam jar when the deduction uses both.
OBJECT_COLOURS: dict[str, str] = {
    "B": "gold", "C": "tab:green", "D": "tab:blue", "E": "tab:purple",
    "background": "tab:olive", "jar": "tab:green", "toast": "tab:blue",
}
_MOVE_COLOUR = "tab:red"
_OBJECT_HALF_SIZE = 0.035  # m, vessel radius (sim/world/props.py), the drawn square's half side


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def colour(obj: str) -> str:
    """The colour of an object in every figure (grey for unknown names)."""
    return OBJECT_COLOURS.get(obj, "tab:gray")


def feature(poses: np.ndarray, quantity: str) -> np.ndarray:
    """``"tilt"`` (degrees from upright) or ``"height"`` (m) of every sample."""
    if quantity == "tilt":
        return tilt_angle(poses)
    if quantity == "height":
        return np.asarray(poses)[:, 2]
    raise ValueError(f"quantity must be 'tilt' or 'height'; got {quantity!r}")


_UNITS = {"tilt": "tilt (deg)", "height": "height (m)"}


def intentions_figure(
    demos: Sequence[Demonstration],
    motion_indices: Sequence[Sequence[SegmentTuple]],
    validating: int,
    quantity: str,
    title: str,
):
    """One panel per demonstration: ``quantity`` over time, derived events as blocks.

    Parameters
    ----------
    demos : sequence of Demonstration, length R
        The training demonstrations (labelled).
    motion_indices : sequence of R sequences of (start, end, object)
        The derived events of each demonstration as validating demonstration.
    validating : int
        Index of ``V*`` (its panel title says "optimal").
    """
    plt = _pyplot()
    rows = len(demos)
    figure, axes = plt.subplots(rows, 1, figsize=(8, 1.3 * rows + 0.8), sharex=False,
                                squeeze=False)
    for index, (ax, demo, events) in enumerate(zip(axes[:, 0], demos, motion_indices,
                                                   strict=True)):
        t = np.arange(demo.length) / demo.rate
        values = feature(demo.poses, quantity)
        low, high = float(values.min()), float(values.max())
        span = max(high - low, 1e-6)
        for start, end, obj in events:
            ax.axvspan(t[start], t[end], color=colour(obj), alpha=0.45, lw=0)
        for start, end, label in label_runs(demo.labels):
            obj = label.partition(":")[2]
            ax.plot([t[start], t[end]], [low - 0.12 * span] * 2, color=colour(obj), lw=3,
                    solid_capstyle="butt")
        ax.plot(t, values, color="black", lw=1)
        ax.set_ylim(low - 0.2 * span, high + 0.1 * span)
        ax.set_ylabel(_UNITS[quantity], fontsize=7)
        ax.tick_params(labelsize=7)
        mark = " (optimal)" if index == validating else ""
        ax.set_title(f"demonstration {index}{mark}", fontsize=8, loc="left")
    axes[-1, 0].set_xlabel("time (s)")
    names = sorted({obj for events in motion_indices for *_, obj in events})
    handles = [plt.Rectangle((0, 0), 1, 1, color=colour(n), alpha=0.45) for n in names]
    if handles:
        axes[0, 0].legend(handles, names, loc="upper right", fontsize=6, ncol=len(names))
    figure.suptitle(title + "\nblocks: derived delicate motions; bar: ground truth", fontsize=9)
    figure.tight_layout()
    return figure


def generated_vs_human_figure(
    human: Demonstration,
    generated: np.ndarray,
    segments: Sequence[SegmentTuple],
    title: str,
    objects: Mapping[str, Sequence[float]] | None = None,
):
    """XY path with the objects, height and tilt over time: human black, generated coloured.

    Parameters
    ----------
    human : Demonstration
        The test demonstration in the new environment.
    generated : ndarray, shape (L, 7)
        The generated trajectory for the same environment.
    segments : sequence of (start, end, object)
        Delicate motions of the generated trajectory (samples of it).
    objects : mapping or None
        Objects to draw (default: the human demonstration's).
    """
    plt = _pyplot()
    objects = dict(human.objects if objects is None else objects)
    figure, axes = plt.subplots(1, 3, figsize=(13, 3.8))
    t_human = np.arange(human.length) / human.rate
    t_generated = np.arange(len(generated)) / human.rate
    pieces = _pieces(len(generated), segments)
    xy = axes[0]
    xy.plot(human.poses[:, 0], human.poses[:, 1], color="black", lw=1, label="human")
    for start, end, obj in pieces:
        xy.plot(generated[start:end + 1, 0], generated[start:end + 1, 1],
                color=_MOVE_COLOUR if obj is None else colour(obj), lw=1.6)
    for name, (x, y, *_rest) in objects.items():
        if name == "background":
            continue
        xy.add_patch(plt.Rectangle((x - _OBJECT_HALF_SIZE, y - _OBJECT_HALF_SIZE),
                                   2 * _OBJECT_HALF_SIZE, 2 * _OBJECT_HALF_SIZE,
                                   fill=False, color=colour(name), lw=1.5))
        xy.annotate(name, (x, y), fontsize=8, ha="center", va="center")
    xy.set_xlabel("x (m)")
    xy.set_ylabel("y (m)")
    xy.set_aspect("equal", adjustable="datalim")
    xy.set_title("(a) X-Y plane", fontsize=9)
    for ax, quantity, label in ((axes[1], "height", "(b) height"), (axes[2], "tilt", "(c) tilt")):
        ax.plot(t_human, feature(human.poses, quantity), color="black", lw=1, label="human")
        values = feature(generated, quantity)
        for start, end, obj in pieces:
            ax.plot(t_generated[start:end + 1], values[start:end + 1],
                    color=_MOVE_COLOUR if obj is None else colour(obj), lw=1.6)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(_UNITS[quantity])
        ax.set_title(label, fontsize=9)
    axes[1].plot([], [], color=_MOVE_COLOUR, label="generated: move")
    for obj in sorted({obj for *_, obj in segments}):
        axes[1].plot([], [], color=colour(obj), label=f"generated: {obj}")
    axes[1].legend(fontsize=7)
    figure.suptitle(title, fontsize=10)
    figure.tight_layout()
    return figure


def _pieces(length: int, segments: Sequence[SegmentTuple]) -> list[tuple[int, int, str | None]]:
    """The trajectory cut into delicate pieces (object) and moves (None), sharing end samples."""
    pieces: list[tuple[int, int, str | None]] = []
    cursor = 0
    for start, end, obj in sorted(segments):
        if start > cursor:
            pieces.append((cursor, start, None))
        pieces.append((start, end, obj))
        cursor = end
    if cursor < length - 1:
        pieces.append((cursor, length - 1, None))
    return pieces


def curves_figure(
    x: Sequence[float],
    curves: Mapping[str, tuple[Sequence[float], Sequence[float]]],
    xlabel: str,
    ylabel: str,
    title: str,
):
    """Lines with error bars (mean, sd) per named curve: Figs. 4.8, 4.9, 4.15, 4.16."""
    plt = _pyplot()
    figure, ax = plt.subplots(figsize=(6.5, 4))
    for name, (means, spreads) in curves.items():
        ax.errorbar(x, means, yerr=spreads, marker="o", capsize=3, label=name)
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title, fontsize=10)
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3)
    figure.tight_layout()
    return figure
