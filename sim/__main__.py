"""Command line of the simulated lab.

    python -m sim replay FILE.npz --demo K [--move-targets] [--video out.mp4] [--seed S]
    python -m sim replay FILE.csv --demo 0 --task pouring --targets B,C
    python -m sim view FILE --demo K [--speed 1.0] [--task TASK --targets B,C]

``replay`` executes demonstration K of a dataset file on the RV-2A in the task's scene (the
task comes from the file's metadata, or ``--task`` and ``--targets`` for a CSV file, which has
none) and prints one JSON object with ``success`` and the task's scores. ``view`` does the
same in MuJoCo's interactive viewer, at ``--speed`` times real time (needs a display). Bad
arguments end with one ``error:`` line and exit status 2 (``sim.cli_errors``).
"""

from __future__ import annotations

import argparse
import json
from collections.abc import Sequence

from sim import cli_errors

TASKS = ("pouring", "coffee", "jam")  # sim.robot.grasps.TASKS, without importing MuJoCo here
MIN_VIDEO_SIZE = (640, 480)  # pixels, the smallest video a person wants to watch


def _names(text: str) -> list[str]:
    names = [name.strip() for name in text.split(",")]
    if not all(names):
        raise argparse.ArgumentTypeError(f"{text!r} is not a comma-separated list of names")
    return names


def _size(text: str) -> tuple[int, int]:
    """``"1280x720"`` -> (1280, 720), at least :data:`MIN_VIDEO_SIZE`."""
    width, x, height = text.lower().partition("x")
    if not (x and width.isdigit() and height.isdigit()):
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT in pixels; got {text!r}")
    if int(width) < MIN_VIDEO_SIZE[0] or int(height) < MIN_VIDEO_SIZE[1]:
        raise argparse.ArgumentTypeError(
            f"{text!r}: a video must be at least {MIN_VIDEO_SIZE[0]}x{MIN_VIDEO_SIZE[1]}")
    return int(width), int(height)


def _speed(text: str) -> float:
    value = float(text)
    if not value >= 0.0:
        raise argparse.ArgumentTypeError(f"must be a non-negative number; got {text!r}")
    return value


def _add_file_arguments(command: argparse.ArgumentParser, demo_required: bool) -> None:
    command.add_argument("file", type=cli_errors.input_file,
                         help="dataset file (.npz of sim.demonstrators, or .csv)")
    command.add_argument("--demo", type=cli_errors.index, required=demo_required, default=0,
                         help="demonstration index, from 0" + ("" if demo_required
                                                               else " (default 0)"))
    command.add_argument("--task", choices=TASKS, default=None,
                         help="the task, for a file without metadata (a .csv)")
    command.add_argument("--targets", type=_names, default=None,
                         help="intended vessels (pouring) or jars scooped (coffee), e.g. B,C")
    command.add_argument("--move-targets", action="store_true",
                         help="move the intended target objects elsewhere first (should fail)")
    command.add_argument("--seed", type=cli_errors.seed, default=0,
                         help="seed of the granules' start jitter and of --move-targets")


def _parser() -> argparse.ArgumentParser:
    parser = cli_errors.ArgumentParser(prog="python -m sim",
                                       description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    replay = commands.add_parser("replay", help="execute one demonstration and score it")
    _add_file_arguments(replay, demo_required=True)
    replay.add_argument("--video", type=cli_errors.output_file(".mp4"), default=None,
                        help="write an mp4 of the run here (needs the 'video' extra)")
    replay.add_argument("--video-size", type=_size, default=None, metavar="WxH",
                        help="frame size of the video, at least and by default 640x480")
    replay.add_argument("--no-robot", action="store_true",
                        help="move the tool kinematically (mocap) instead of on the RV-2A")
    replay.add_argument("--progress", action="store_true", help="show a progress bar")
    view = commands.add_parser("view", help="watch one demonstration executed, interactively")
    _add_file_arguments(view, demo_required=False)
    view.add_argument("--speed", type=_speed, default=1.0,
                      help="simulated seconds per real second (0: as fast as it runs)")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (2 on bad input). Its log lines go to
    standard error: standard output holds replay's one JSON object."""
    return cli_errors.run(_main, argv, log_to_stderr=True)


def _main(argv: Sequence[str]) -> int:
    arguments = _parser().parse_args(argv)
    if getattr(arguments, "video", None):
        import os

        os.environ.setdefault("MUJOCO_GL", "egl")
    from deduction import load_demonstrations, load_metadata

    for read in (load_metadata, load_demonstrations):  # a broken file: one line naming it
        cli_errors.read_input(read, arguments.file)
    from sim.task.replay import replay

    common = dict(move=arguments.move_targets, seed=arguments.seed, task=arguments.task,
                  targets=arguments.targets)
    if arguments.command == "view":
        from sim.world.viewer import DisplayUnavailable, require_display

        try:
            require_display()
        except DisplayUnavailable as error:  # bad input of this machine: exit 2
            cli_errors.fail(str(error))
        result = replay(arguments.file, arguments.demo, watch=arguments.speed, **common)
    else:
        result = replay(arguments.file, arguments.demo, video=arguments.video,
                        robot=not arguments.no_robot, progress=arguments.progress,
                        video_size=arguments.video_size, **common)
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
