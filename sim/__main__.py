"""Command line of the simulated lab.

    python -m sim replay FILE.npz --demo K [--move-targets] [--video out.mp4] [--seed S]
    python -m sim replay FILE.csv --demo 0 --task pouring --targets B,C

executes demonstration K of a dataset file on the RV-2A in the task's scene (the task comes
from the file's metadata, or ``--task`` and ``--targets`` for a CSV file, which has none) and
prints one JSON object with ``success`` and the task's scores. Bad arguments end with one
``error:`` line and exit status 2 (``sim.cli_errors``).
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence

from sim import cli_errors

TASKS = ("pouring", "coffee", "jam")  # sim.robot.grasps.TASKS, without importing MuJoCo here


def _names(text: str) -> list[str]:
    names = [name.strip() for name in text.split(",")]
    if not all(names):
        raise argparse.ArgumentTypeError(f"{text!r} is not a comma-separated list of names")
    return names


def _parser() -> argparse.ArgumentParser:
    parser = cli_errors.ArgumentParser(prog="python -m sim",
                                       description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    replay = commands.add_parser("replay", help="execute one demonstration and score it")
    replay.add_argument("file", type=cli_errors.input_file,
                        help="dataset file (.npz of sim.demonstrators, or .csv)")
    replay.add_argument("--demo", type=cli_errors.index, required=True,
                        help="demonstration index, from 0")
    replay.add_argument("--task", choices=TASKS, default=None,
                        help="the task, for a file without metadata (a .csv)")
    replay.add_argument("--targets", type=_names, default=None,
                        help="intended vessels (pouring) or jars scooped (coffee), e.g. B,C")
    replay.add_argument("--move-targets", action="store_true",
                        help="move the intended target objects elsewhere first (should fail)")
    replay.add_argument("--video", type=cli_errors.output_file(".mp4"), default=None,
                        help="write an mp4 of the run here (needs the 'video' extra)")
    replay.add_argument("--seed", type=cli_errors.seed, default=0,
                        help="seed of the granules' start jitter and of --move-targets")
    replay.add_argument("--no-robot", action="store_true",
                        help="move the tool kinematically (mocap) instead of on the RV-2A")
    replay.add_argument("--progress", action="store_true", help="show a progress bar")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (2 on bad input)."""
    return cli_errors.run(_main, argv)


def _main(argv: Sequence[str]) -> int:
    arguments = _parser().parse_args(argv)
    if arguments.video:
        import os

        os.environ.setdefault("MUJOCO_GL", "egl")
    from deduction import load_demonstrations, load_metadata
    from sim.task.replay import replay

    for read in (load_metadata, load_demonstrations):  # a broken file: one line naming it
        cli_errors.read_input(read, arguments.file)
    result = replay(arguments.file, arguments.demo, move=arguments.move_targets,
                    video=arguments.video, seed=arguments.seed, robot=not arguments.no_robot,
                    progress=arguments.progress, task=arguments.task, targets=arguments.targets)
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
