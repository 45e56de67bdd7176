"""A figure of a deduction in the manner of the dissertation's Fig. 4.6.

One panel per demonstration as validating one: its optimal motion index as coloured bars over
time, one lane per object, and the tool's tilt from upright (degrees, grey, right axis). The
panel of ``V*`` says "optimal". matplotlib is imported only when a figure is drawn (Agg).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from typing import Any

import numpy as np

from deduction.demonstration import BACKGROUND, Demonstration
from deduction.intention import Deduction

#: The colours of the project's figures (B yellow, C green, D blue, E purple as in Fig. 4.6;
#: jam: jar green, toast blue; the background olive). Other names take the tab10 colours in
#: object order.
OBJECT_COLOURS: dict[str, str] = {
    "B": "gold", "C": "tab:green", "D": "tab:blue", "E": "tab:purple",
    BACKGROUND: "tab:olive", "jar": "tab:green", "toast": "tab:blue",
}
_OTHER_COLOURS = ("tab:orange", "tab:red", "tab:brown", "tab:pink", "tab:cyan", "tab:gray")
_BAR_HEIGHT = 0.7  # lanes are 1 apart


def colours_for(names: Sequence[str]) -> dict[str, str]:
    """A colour per object name: the house colours, then a fixed cycle in name order."""
    out, spare = {}, iter(_OTHER_COLOURS * (len(names) // len(_OTHER_COLOURS) + 1))
    for name in names:
        out[name] = OBJECT_COLOURS[name] if name in OBJECT_COLOURS else next(spare)
    return out


def tilt_degrees(poses: np.ndarray) -> np.ndarray:
    """Angle between the tool's +z axis and world +z, degrees, shape (L,) from (L, 7)."""
    q = np.asarray(poses, dtype=np.float64)[:, 3:7]
    q = q / np.linalg.norm(q, axis=1, keepdims=True)
    zz = 1.0 - 2.0 * (q[:, 1] ** 2 + q[:, 2] ** 2)
    return np.degrees(np.arccos(np.clip(zz, -1.0, 1.0)))


def intentions_figure(
    result: Deduction,
    demonstrations: Sequence[Demonstration],
    path: str | os.PathLike[str] | None = None,
    title: str | None = None,
) -> Any:
    """Draw the motion index of every demonstration as validating one.

    Parameters
    ----------
    result : Deduction
        The deduction of ``demonstrations``.
    demonstrations : sequence of Demonstration, length R
        The demonstrations the deduction was made from, in the same order.
    path : path, optional
        Where to save the figure (PNG by the suffix); the figure is closed after saving.
    title : str, optional

    Returns
    -------
    matplotlib.figure.Figure
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    if len(demonstrations) != len(result.motion_indices):
        raise ValueError(
            f"{len(demonstrations)} demonstrations for a deduction of "
            f"{len(result.motion_indices)}"
        )
    names = result.object_names
    colours = colours_for(names)
    rows = len(demonstrations)
    figure, axes = plt.subplots(rows, 1, figsize=(8, 0.35 * len(names) * rows + 1.0 * rows + 0.6),
                                squeeze=False)
    for index, (axis, demo, segments) in enumerate(
        zip(axes[:, 0], demonstrations, result.motion_indices, strict=True)
    ):
        period = 1.0 / demo.rate
        for segment in segments:
            lane = names.index(segment.obj)
            axis.broken_barh([(segment.start * period, segment.length * period)],
                             (lane - _BAR_HEIGHT / 2, _BAR_HEIGHT), color=colours[segment.obj])
        axis.set_yticks(range(len(names)), names, fontsize=7)
        axis.set_ylim(-0.6, len(names) - 0.4)
        axis.set_xlim(0.0, demo.length * period)
        axis.tick_params(labelsize=7)
        tilt = axis.twinx()
        tilt.plot(np.arange(demo.length) * period, tilt_degrees(demo.poses), color="0.35", lw=0.8)
        tilt.set_ylim(-5.0, 185.0)
        tilt.set_ylabel("tilt (deg)", fontsize=7)
        tilt.tick_params(labelsize=6)
        mark = " (optimal)" if index == result.validating_index else ""
        axis.set_title(f"demonstration {index}{mark}: E*/L = {result.scores[index]:.4g}",
                       fontsize=8, loc="left")
    axes[-1, 0].set_xlabel("time (s)")
    figure.suptitle(title or "derived delicate motions per object; grey: tilt of the tool",
                    fontsize=9)
    figure.tight_layout()
    if path is not None:
        figure.savefig(path, dpi=110)
        plt.close(figure)
    return figure
