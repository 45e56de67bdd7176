"""Command line of the simulated lab.

    python -m sim replay FILE.npz --demo K [--move-targets] [--video out.mp4] [--seed S]

executes demonstration K of a dataset file on the RV-2A in the task's scene (the task comes
from the file's metadata) and prints one JSON object with ``success`` and the task's scores.

    python -m sim view FILE --demo K [--speed 1.0] [--task TASK --targets B,C]

does the same in MuJoCo's interactive viewer, at ``--speed`` times real time (needs a display).
"""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence


def _parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="python -m sim", description=__doc__.split("\n\n")[0])
    commands = parser.add_subparsers(dest="command", required=True)
    replay = commands.add_parser("replay", help="execute one demonstration and score it")
    replay.add_argument("file", help="dataset file (.npz) written by sim.demonstrators")
    replay.add_argument("--demo", type=int, required=True, help="demonstration index, from 0")
    replay.add_argument("--move-targets", action="store_true",
                        help="move the intended target objects elsewhere first (should fail)")
    replay.add_argument("--video", default=None, help="write an mp4 of the run here")
    replay.add_argument("--video-size", type=_size, default=None, metavar="WxH",
                        help="frame size of the video, at least and by default 640x480")
    replay.add_argument("--seed", type=int, default=0,
                        help="seed of the granules' start jitter and of --move-targets")
    replay.add_argument("--no-robot", action="store_true",
                        help="move the tool kinematically (mocap) instead of on the RV-2A")
    replay.add_argument("--progress", action="store_true", help="show a progress bar")
    view = commands.add_parser("view", help="watch one demonstration executed, interactively")
    view.add_argument("file", help="demonstrations (.npz) or one trajectory (.csv)")
    view.add_argument("--demo", type=int, default=0, help="demonstration index, from 0")
    view.add_argument("--task", choices=("pouring", "coffee", "jam"), default=None,
                      help="the task, for a file without metadata (a .csv)")
    view.add_argument("--targets", default=None,
                      help="intended vessels, e.g. B,C, for a file without metadata")
    view.add_argument("--speed", type=float, default=1.0,
                      help="simulated seconds per real second (0: as fast as it runs)")
    view.add_argument("--move-targets", action="store_true",
                      help="move the intended target objects elsewhere first")
    view.add_argument("--seed", type=int, default=0)
    return parser


def _size(text: str) -> tuple[int, int]:
    """``"1280x720"`` -> (1280, 720)."""
    width, x, height = text.lower().partition("x")
    if not (x and width.isdigit() and height.isdigit()):
        raise argparse.ArgumentTypeError(f"expected WIDTHxHEIGHT in pixels; got {text!r}")
    return int(width), int(height)


def _view(arguments: argparse.Namespace) -> int:
    from sim.task.replay import replay
    from sim.world.viewer import require_display

    require_display()
    if arguments.speed < 0:
        raise ValueError(f"--speed must be non-negative; got {arguments.speed}")
    result = replay(arguments.file, arguments.demo, move=arguments.move_targets,
                    seed=arguments.seed, watch=arguments.speed, task=arguments.task,
                    targets=arguments.targets.split(",") if arguments.targets else None)
    print(json.dumps(result))
    return 0


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (2 on bad input)."""
    arguments = _parser().parse_args(argv)
    if getattr(arguments, "video", None):
        import os

        os.environ.setdefault("MUJOCO_GL", "egl")
    from sim.task.replay import replay
    from sim.world.render import RenderError

    try:
        if arguments.command == "view":
            return _view(arguments)
        result = replay(arguments.file, arguments.demo, move=arguments.move_targets,
                        video=arguments.video, seed=arguments.seed,
                        robot=not arguments.no_robot, progress=arguments.progress,
                        video_size=arguments.video_size)
    except (ValueError, OSError, RenderError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
