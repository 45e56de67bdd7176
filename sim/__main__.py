"""Command line of the simulated lab.

    python -m sim replay FILE.npz --demo K [--move-targets] [--video out.mp4] [--seed S]

executes demonstration K of a dataset file on the RV-2A in the task's scene (the task comes
from the file's metadata) and prints one JSON object with ``success`` and the task's scores.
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
    replay.add_argument("--seed", type=int, default=0,
                        help="seed of the granules' start jitter and of --move-targets")
    replay.add_argument("--no-robot", action="store_true",
                        help="move the tool kinematically (mocap) instead of on the RV-2A")
    replay.add_argument("--progress", action="store_true", help="show a progress bar")
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (2 on bad input)."""
    arguments = _parser().parse_args(argv)
    if arguments.video:
        import os

        os.environ.setdefault("MUJOCO_GL", "egl")
    from sim.task.replay import replay

    try:
        result = replay(arguments.file, arguments.demo, move=arguments.move_targets,
                        video=arguments.video, seed=arguments.seed,
                        robot=not arguments.no_robot, progress=arguments.progress)
    except (ValueError, OSError) as error:
        print(f"error: {error}", file=sys.stderr)
        return 2
    print(json.dumps(result))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
