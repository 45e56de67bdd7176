"""Command line of the virtual demonstrators: write a protocol setting to a file, plot, stats.

Examples::

    python -m sim.demonstrators pouring --cups 2 --order same --count 18 --seed 0 \
        --out pour2-same.npz
    python -m sim.demonstrators coffee --coffee-task 1 --count 22 --seed 0 --out coffee1.npz
    python -m sim.demonstrators jam --count 10 --seed 0 --out jam.npz
    python -m sim.demonstrators redundant --mix 2+1 --count 8 --seed 0 --out redundant-2+1.npz
    python -m sim.demonstrators plot pour2-same.npz --index 3 --out pour2-same-3.png
    python -m sim.demonstrators stats pour2-same.npz
    python -m sim.demonstrators calibration --count 100 --seed 0   # against Table 4.6

The same arguments give an identical file. Files are read by ``deduction.load_demonstrations``;
their metadata (``deduction.load_metadata``) says the task, the intended targets, the order
and the seed.
"""

from __future__ import annotations

import argparse
import logging
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from deduction import Demonstration, load_demonstrations, load_metadata, save_demonstrations
from sim import cli_errors
from sim.demonstrators.coffee import TASK_SCOOPS, coffee
from sim.demonstrators.jam import jam
from sim.demonstrators.labels import actions
from sim.demonstrators.motion import path_length
from sim.demonstrators.pouring import ORDERS, VESSELS, pouring
from sim.demonstrators.profiles import DEFAULT_PROFILE, PROFILES
from sim.demonstrators.redundant import INTENDED, REDUNDANT_MIXES, redundant

log = logging.getLogger(__name__)

IMAGE_SUFFIXES = (".png", ".pdf", ".svg")  # what `plot --out` writes (matplotlib by suffix)
GENERATOR = "sim.demonstrators/1"  # written into every file's metadata
# Table 4.6: mean path length (m) and demonstration time (s) of each pouring setting.
TABLE_4_6 = {(2, "same"): (1.017, 3.450), (2, "arbitrary"): (0.973, 3.452),
             (3, "same"): (1.436, 4.900), (3, "arbitrary"): (1.320, 4.569),
             (4, "same"): (1.776, 6.396), (4, "arbitrary"): (1.523, 5.856)}


def generate(arguments: argparse.Namespace) -> tuple[list[Demonstration], dict[str, Any]]:
    """The demonstrations and metadata a ``pouring``/``coffee``/``jam``/``redundant`` call asks."""
    rng = np.random.default_rng(arguments.seed)
    common = {"seed": arguments.seed, "count": arguments.count, "generator": GENERATOR,
              "rate": 30.0, "profile": arguments.profile}
    people = {"progress": True, "profile": arguments.profile}
    if arguments.command == "pouring":
        targets = VESSELS[: arguments.cups]
        demos = pouring(targets, arguments.order, arguments.count, rng, **people)
        meta = {"task": "pouring", "targets": list(targets), "order": arguments.order,
                "cups": arguments.cups}
    elif arguments.command == "coffee":
        demos = coffee(arguments.coffee_task, arguments.count, rng, **people)
        meta = {"task": "coffee", "coffee_task": arguments.coffee_task, "targets": ["B"],
                "scoops": list(TASK_SCOOPS[arguments.coffee_task]), "background": ["C", "D", "E"]}
    elif arguments.command == "jam":
        demos = jam(arguments.count, rng, **people)
        meta = {"task": "jam", "targets": ["jar", "toast"]}
    else:
        demos = redundant(arguments.mix, arguments.count, rng, arguments.order, **people)
        meta = {"task": "pouring", "targets": list(INTENDED), "order": arguments.order,
                "cups": len(INTENDED), "redundant_mix": arguments.mix,
                "demonstration_targets": [sorted({t for _, t in actions(d)}) for d in demos]}
    meta["actions"] = [[f"{a}:{t}" for a, t in actions(d)] for d in demos]
    return demos, {**common, **meta}


def _stats(path: Path) -> str:
    # The loaders refuse a demonstration of fewer than 2 samples (no path, no duration).
    demos = cli_errors.read_input(load_demonstrations, path)
    lengths = [path_length(d.poses[:, :3]) for d in demos]
    durations = [d.duration for d in demos]
    meta = cli_errors.read_input(load_metadata, path)
    count = f"{len(demos)} demonstration{'' if len(demos) == 1 else 's'}"
    return (f"{path}: {count} of {meta.get('task', '?')} "
            f"{meta.get('targets', '')} {meta.get('order', '')}\n"
            f"  path length {np.mean(lengths):.3f} m (sd {np.std(lengths):.3f}), "
            f"duration {np.mean(durations):.3f} s (sd {np.std(durations):.3f}), "
            f"{np.mean([d.length for d in demos]):.1f} samples on average")


def calibration(count: int, seed: int) -> str:
    """Mean path length and duration of every pouring setting against Table 4.6, as text."""
    lines = ["setting            path (m)  Table 4.6      time (s)  Table 4.6"]
    for (cups, order), (length, duration) in TABLE_4_6.items():
        rng = np.random.default_rng([seed, cups, ORDERS.index(order)])
        demos = pouring(VESSELS[:cups], order, count, rng, progress=True)
        mean_length = float(np.mean([path_length(d.poses[:, :3]) for d in demos]))
        mean_duration = float(np.mean([d.duration for d in demos]))
        lines.append(f"{cups} cups {order:9s}  {mean_length:6.3f}  {length:6.3f} "
                     f"({mean_length / length - 1:+6.1%})  {mean_duration:6.3f}  {duration:6.3f} "
                     f"({mean_duration / duration - 1:+6.1%})")
    return "\n".join(lines)


def _parser() -> argparse.ArgumentParser:
    parser = cli_errors.ArgumentParser(prog="python -m sim.demonstrators",
                                     description="Virtual human demonstrators (issue 3).")
    commands = parser.add_subparsers(dest="command", required=True)

    def setting(name: str, help_text: str, count: int) -> argparse.ArgumentParser:
        sub = commands.add_parser(name, help=help_text)
        sub.add_argument("--count", type=cli_errors.positive_int, default=count,
                         help=f"default {count}")
        sub.add_argument("--seed", type=cli_errors.seed, default=0, help="default 0")
        sub.add_argument("--out", type=cli_errors.output_file(".npz"), required=True,
                         help="the .npz file to write (a .csv holds one demonstration and "
                         "no metadata)")
        sub.add_argument("--profile", choices=PROFILES, default=DEFAULT_PROFILE,
                         help=f"how varied the people are: {DEFAULT_PROFILE} (default, "
                         "people as a lab records them), tidy (idealised) or stress (lab "
                         "people with a strong metal field on the tracker)")
        return sub

    pour = setting("pouring", "pour into 2, 3 or 4 vessels (section 4.2)", 18)
    pour.add_argument("--cups", type=int, choices=(2, 3, 4), required=True)
    pour.add_argument("--order", choices=ORDERS, required=True)
    setting("coffee", "coffee-making task 1 or 2 (section 4.3)", 22).add_argument(
        "--coffee-task", type=int, choices=sorted(TASK_SCOOPS), required=True,
        help="which coffee task (the --coffee-task of sim.envs too)")
    setting("jam", "fruit jam (section 4.4)", 10)
    mix = setting("redundant", "2-vessel pouring with redundant pours (Table 4.5)", 8)
    mix.add_argument("--mix", choices=sorted(REDUNDANT_MIXES), required=True)
    mix.add_argument("--order", choices=ORDERS, default="same", help="default same")
    plot = commands.add_parser("plot", help="plot one demonstration of a file")
    plot.add_argument("file", type=cli_errors.input_file)
    plot.add_argument("--index", type=cli_errors.index, default=0,
                      help="which demonstration, default 0")
    plot.add_argument("--out", type=cli_errors.output_file(*IMAGE_SUFFIXES), required=True,
                      help="image file to write (" + ", ".join(IMAGE_SUFFIXES) + ")")
    stats = commands.add_parser("stats", help="mean path length and duration of a file")
    stats.add_argument("file", type=cli_errors.input_file)
    check = commands.add_parser("calibration", help="pouring path lengths and durations "
                                "against Table 4.6")
    check.add_argument("--count", type=cli_errors.positive_int, default=100,
                       help="per setting, default 100")
    check.add_argument("--seed", type=cli_errors.seed, default=0, help="default 0")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (2 with one ``error:`` line on bad input)."""
    return cli_errors.run(_main, argv)


def _main(argv: Sequence[str]) -> int:
    arguments = _parser().parse_args(argv)
    if arguments.command == "stats":
        print(_stats(arguments.file))
        return 0
    if arguments.command == "calibration":
        print(calibration(arguments.count, arguments.seed))
        return 0
    if arguments.command == "plot":
        from sim.demonstrators.plotting import plot_demonstration

        demos = cli_errors.read_input(load_demonstrations, arguments.file)
        if not 0 <= arguments.index < len(demos):
            cli_errors.fail(f"--index {arguments.index}: {arguments.file} has no demonstration "
                            f"{arguments.index}; it has {len(demos)} (0 to {len(demos) - 1})")
        plot_demonstration(demos[arguments.index], arguments.out,
                           title=f"{arguments.file.name} #{arguments.index}")
        log.info(f"wrote {arguments.out}")
        return 0
    demos, meta = generate(arguments)
    save_demonstrations(arguments.out, demos, metadata=meta)
    log.info(f"wrote {len(demos)} demonstrations to {arguments.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
