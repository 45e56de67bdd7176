"""Table 4.6: the average path length and demonstration time of the pouring settings.

Needs only the virtual demonstrators: the path length is the length of the held vessel's
tracked path over the whole demonstration, the time its duration (first to last sample).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from experiments import demos
from experiments.analysis import path_length
from experiments.demos import pouring_seed
from experiments.outcome import Outcome, Table
from experiments.paper import POURING_SETTINGS, TABLE_4_6, setting_name
from experiments.registry import Experiment, Tolerance, register
from experiments.tasks import Task

NAME = "table-4.6"


@dataclass(frozen=True)
class PathConfig:
    """Table 4.6's protocol: ``count`` demonstrations per pouring setting (18 in 4.2)."""

    seed: int = 0
    count: int = 18
    settings: tuple[tuple[int, str], ...] = POURING_SETTINGS


def make_tasks(config: PathConfig) -> list[Task]:
    """One task per setting."""
    return [
        Task(NAME, setting_name(cups, order), "experiments.table_4_6:measure_setting",
             {"cups": cups, "order": order, "count": config.count,
              "demo_seed": pouring_seed(config.seed, cups, order)}, config.seed)
        for cups, order in config.settings
    ]


def measure_setting(params: dict[str, Any], rng: np.random.Generator) -> dict[str, list[float]]:
    """Path lengths (m) and durations (s) of one setting's demonstrations."""
    setting = demos.pouring(params["cups"], params["order"], params["count"],
                            params["demo_seed"])
    return {"path_m": [path_length(d.poses) for d in setting],
            "time_s": [d.duration for d in setting]}


def reduce(config: PathConfig, results: Mapping[str, Any]) -> Outcome:
    """The table with the dissertation's values beside ours, and a bar chart."""
    records = []
    for cups, order in config.settings:
        measured = results[setting_name(cups, order)]
        paper_path, paper_time = TABLE_4_6[(cups, order)]
        path, time = float(np.mean(measured["path_m"])), float(np.mean(measured["time_s"]))
        records.append({
            "cups": cups, "order": order, "demonstrations": len(measured["path_m"]),
            "path_length_m": path, "path_length_sd_m": float(np.std(measured["path_m"])),
            "dissertation_path_length_m": paper_path,
            "time_s": time, "time_sd_s": float(np.std(measured["time_s"])),
            "dissertation_time_s": paper_time,
            "path_vs_dissertation": path / paper_path - 1.0,
            "time_vs_dissertation": time / paper_time - 1.0,
        })
    table = Table.from_records(records)
    arbitrary_shorter = {
        cups: (results[setting_name(cups, "arbitrary")]["path_m"],
               results[setting_name(cups, "same")]["path_m"])
        for cups in {c for c, _ in config.settings}
        if (cups, "arbitrary") in config.settings and (cups, "same") in config.settings
    }
    summary = {f"{r['cups']} cups {r['order']}": f"{r['path_length_m']:.3f} m "
               f"(dissertation {r['dissertation_path_length_m']}), {r['time_s']:.3f} s "
               f"(dissertation {r['dissertation_time_s']})" for r in records}
    notes = (
        "Path length: the sum of the distances between consecutive tracked samples of the held "
        "vessel A over the whole demonstration (tracker noise included); time: first to last "
        "sample. `*_vs_dissertation` is ours / dissertation - 1. Dissertation values: Table 4.6. "
        "The lab (v4) people's tracker reads at Table 4.1's accuracy with no metal field "
        "(its static error, smooth in space, stretches a path by about 0.1 %); "
        "tests/benchmarks/calibrate_lab.py --paths 150 gives the means over 150 "
        "demonstrations per setting (docs/calibration.md). Over only 18 demonstrations "
        "a setting's mean path moves by several per cent."
    )
    for cups, (arbitrary, same) in sorted(arbitrary_shorter.items()):
        notes += (f"\n\n{cups} cups: arbitrary order {np.mean(arbitrary):.3f} m against same "
                  f"order {np.mean(same):.3f} m.")
    return Outcome(table, {"table-4.6": _figure(records)}, notes, summary)


def _figure(records: list[dict[str, Any]]):
    import matplotlib.pyplot as plt

    labels = [f"{r['cups']} cups\n{r['order']}" for r in records]
    x = np.arange(len(records))
    figure, axes = plt.subplots(1, 2, figsize=(10, 3.6))
    panels = ((axes[0], "path_length_m", "path_length_sd_m", "dissertation_path_length_m",
               "path length (m)"),
              (axes[1], "time_s", "time_sd_s", "dissertation_time_s", "demonstration time (s)"))
    for ax, key, spread, paper, ylabel in panels:
        ax.bar(x - 0.2, [r[key] for r in records], 0.4, yerr=[r[spread] for r in records],
               label="ours (mean, sd)")
        ax.bar(x + 0.2, [r[paper] for r in records], 0.4, label="dissertation")
        ax.set_xticks(x, labels, fontsize=8)
        ax.set_ylabel(ylabel)
        ax.legend(fontsize=8)
    figure.suptitle("Table 4.6: pouring path length and demonstration time")
    figure.tight_layout()
    return figure


register(Experiment(
    name=NAME,
    summary="average path length and demonstration time of the six pouring settings",
    full=PathConfig(),
    quick=PathConfig(count=2),
    make_tasks=make_tasks,
    reduce=reduce,
    tags=frozenset({"pouring", "demonstrators", "table"}),
    tolerances={"path_length_sd_m": Tolerance(rtol=1e-6), "time_sd_s": Tolerance(rtol=1e-6)},
))
