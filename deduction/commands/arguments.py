"""The arguments of ``python -m deduction``: the parser, pose and number options, file checks.

Bad input is an :class:`InputError` naming the culprit (file or option); a bad argument seen by
the parser itself ends the program with one line ``error: ...`` and status 2.
"""

from __future__ import annotations

import argparse
import math
import os
import textwrap
from collections.abc import Sequence
from pathlib import Path
from typing import NoReturn

import numpy as np

from deduction import console
from deduction.intention import DEFAULT_MIN_DURATION
from deduction.joins import DEFAULT_JOINS, JOINS
from deduction.magnitudes import ROOM_SPAN

EXIT_BAD_INPUT = 2
DEMONSTRATION_SUFFIXES = (".npz", ".csv")
PLOT_SUFFIXES = (".png", ".pdf", ".svg")
POSE_FORMAT = "x,y,z,qw,qx,qy,qz"
QUATERNION_TOLERANCE = 1e-2  # |1 - |q|| accepted (and renormalised) in a pose argument

EXAMPLES = """\
examples:
  # deduce from one file of many demonstrations, write the result and a Fig. 4.6-style plot
  python -m deduction deduce pour.npz --json result.json --plot intentions.png
  # one CSV per demonstration, recorded at 120 Hz with the tracker's z axis down
  python -m deduction deduce rec/*.csv --resample 30 \\
      --frame 0.4,0,0.8,0,1,0,0 --tool-offset 0,0,-0.12,1,0,0,0 --json result.json
  # a trajectory for a new table (objects file: name,x,y,z,yaw), in the loaders' CSV layout
  python -m deduction generate result.json --objects new.objects.csv \\
      --start 0.3,-0.25,0.05,1,0,0,0 --end 0.3,-0.25,0.05,1,0,0,0 --out trajectory.csv
"""
DEDUCE_DESCRIPTION = (
    "Deduce the intention from two or more demonstrations: .npz files (many demonstrations "
    "each) or .csv files (one each, with <stem>.objects.csv beside), layouts in deduction/io.py. "
    "Poses are x,y,z in metres and a unit quaternion qw,qx,qy,qz; the rate is the file's. The "
    "tool offset is applied first (right-multiplied on the sensor pose), then the frame "
    "(left-multiplied on tool and object poses), then the resampling."
)
GENERATE_DESCRIPTION = (
    "Generate the tool trajectory doing the deduced intention in a new environment and write "
    "it in the loaders' layout (.csv plus <stem>.objects.csv, or a one-demonstration .npz that "
    "can carry metadata for python -m sim replay)."
)


class InputError(ValueError):
    """Bad input found by the command line itself; the message names the culprit."""


class _Parser(argparse.ArgumentParser):
    """An argument parser that reports a bad argument as one line ``error: ...``, status 2."""

    def __init__(self, *args, **kwargs) -> None:
        super().__init__(*args, **kwargs)
        console.add_verbosity_flags(self)

    def error(self, message: str) -> NoReturn:
        self.exit(EXIT_BAD_INPUT, f"error: {message} (see {self.prog} --help)\n")


def parse_pose(text: str, what: str) -> np.ndarray:
    """Seven comma-separated numbers ``x,y,z,qw,qx,qy,qz`` as a pose, shape (7,).

    Metres and a quaternion within 1e-2 of unit norm (renormalised).
    """
    parts = [p.strip() for p in text.split(",")]
    try:
        values = np.array([float(p) for p in parts])
    except ValueError:
        values = np.array([])
    if values.shape != (7,) or not np.isfinite(values).all():
        raise InputError(f"{what}: expected 7 comma-separated numbers {POSE_FORMAT}; got {text!r}")
    far = float(np.abs(values[:3]).max())
    if far > ROOM_SPAN:
        raise InputError(f"{what}: a coordinate of {far:.6g} m, beyond {ROOM_SPAN:g} m: "
                         "millimetres? positions are metres (divide by 1000)")
    norm = float(np.linalg.norm(values[3:]))
    if abs(norm - 1.0) > QUATERNION_TOLERANCE:
        raise InputError(f"{what}: the quaternion {values[3:].tolist()} has norm {norm:.6g}, "
                         "not a unit quaternion")
    values[3:] /= norm
    return values


def _pose_argument(what: str):
    def convert(text: str) -> np.ndarray:
        try:
            return parse_pose(text, what)
        except InputError as error:
            raise argparse.ArgumentTypeError(str(error).removeprefix(f"{what}: ")) from error

    convert.__name__ = what  # argparse names the argument in its message
    return convert


def _positive(what: str):
    def convert(text: str) -> float:
        try:
            value = float(text)
        except ValueError:
            value = math.nan
        if not math.isfinite(value) or value <= 0:
            raise argparse.ArgumentTypeError(f"must be a positive number; got {text!r}")
        return value

    convert.__name__ = what
    return convert


def _wrapped(text: str) -> str:
    return textwrap.fill(text, width=79)


def build_parser() -> argparse.ArgumentParser:
    """The parser of ``python -m deduction``."""
    common = argparse.ArgumentParser(add_help=False)
    common.add_argument("--debug", action="store_true",
                        help="show the traceback on an error (also TOOL_HANDLING_DEBUG=1)")
    parser = _Parser(prog="python -m deduction", description=_wrapped(
        "Intention deduction by demonstration (docs/method.md): find the delicate motions and "
        "the objects they act on in recorded tool trajectories, and generate a trajectory for "
        "a new arrangement of the objects."), epilog=EXAMPLES,
        formatter_class=argparse.RawDescriptionHelpFormatter)
    commands = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    deduce = commands.add_parser(
        "deduce", parents=[common], formatter_class=argparse.RawDescriptionHelpFormatter,
        help="deduce the intention from demonstrations", epilog=EXAMPLES,
        description=_wrapped(DEDUCE_DESCRIPTION))
    deduce.add_argument("files", nargs="+", type=Path, metavar="FILE",
                        help="demonstration files (.npz or .csv)")
    deduce.add_argument("--resample", type=_positive("--resample"), metavar="HZ",
                        help="resample every recording to HZ (positions linearly, "
                        "quaternions by slerp), e.g. a 100-120 Hz recording to 30 Hz")
    deduce.add_argument("--min-duration", type=_positive("--min-duration"), metavar="S",
                        default=DEFAULT_MIN_DURATION,
                        help="shortest delicate motion, seconds (default %(default)s)")
    deduce.add_argument("--no-background", action="store_true",
                        help="do not add the background object (pose 0,0,0,0) for fixed props")
    deduce.add_argument("--frame", type=_pose_argument("--frame"), metavar=POSE_FORMAT,
                        help="pose of the tracker frame in the robot frame, applied to tool and "
                        "object poses; its rotation must keep +z vertical (up or down)")
    deduce.add_argument("--tool-offset", type=_pose_argument("--tool-offset"),
                        metavar=POSE_FORMAT,
                        help="pose of the tool in the sensor frame, right-multiplied on every "
                        "recorded pose")
    deduce.add_argument("--json", type=Path, metavar="OUT",
                        help="write the whole result as JSON (schema: deduction/serialization.py)")
    deduce.add_argument("--plot", type=Path, metavar="OUT.png",
                        help="draw every demonstration's motion index per object over time")

    generate = commands.add_parser(
        "generate", parents=[common], formatter_class=argparse.RawDescriptionHelpFormatter,
        help="a trajectory for a new environment from a deduction", epilog=EXAMPLES,
        description=_wrapped(GENERATE_DESCRIPTION))
    generate.add_argument("result", type=Path, metavar="RESULT.json",
                          help="written by deduce --json")
    generate.add_argument("--objects", type=Path, required=True, metavar="NEW.csv",
                          help="object poses of the new environment, header name,x,y,z,yaw "
                          "(metres, radians); the background may be left out")
    generate.add_argument("--start", type=_pose_argument("--start"), required=True,
                          metavar=POSE_FORMAT, help="tool pose at the first sample, at rest")
    generate.add_argument("--end", type=_pose_argument("--end"), required=True,
                          metavar=POSE_FORMAT, help="tool pose at the last sample, at rest")
    generate.add_argument("--out", type=Path, required=True, metavar="TRAJ.csv",
                          help="where to write the trajectory (.csv or .npz)")
    generate.add_argument("--metadata", metavar="JSON",
                          help="a JSON object stored in an .npz output, e.g. "
                          "'{\"task\": \"pouring\", \"targets\": [\"B\", \"C\"]}' for sim replay")
    generate.add_argument("--joins", choices=JOINS, default=DEFAULT_JOINS,
                          help="how the moved pieces are joined: 'own' timed moves between "
                          "objects and V*'s own samples between pieces on one object, "
                          "'cubic' the same with eq. 3.3's curve on one object, 'faithful' "
                          "eq. 3.3 everywhere with V*'s sample times (docs/method.md, "
                          "deviation 11; default %(default)s)")
    return parser


def check_inputs(paths: Sequence[Path], suffixes: Sequence[str], what: str) -> None:
    """Refuse input files with a name not ending in ``suffixes`` or that do not exist."""
    for path in paths:
        if path.suffix not in suffixes:
            raise InputError(f"{path}: {what} must end in {' or '.join(suffixes)}")
        if not path.is_file():
            raise InputError(f"{path}: no such file")


def check_output(path: Path | None, suffixes: Sequence[str], option: str) -> None:
    """Refuse an output name (of ``option``) that is misnamed, a folder, or not writable."""
    if path is None:
        return
    if path.suffix not in suffixes:
        raise InputError(f"{option} {path}: must end in {' or '.join(suffixes)}")
    if path.is_dir():
        raise InputError(f"{option} {path}: is a directory")
    existing = path.absolute().parent
    while not existing.exists():
        existing = existing.parent
    if not existing.is_dir() or not os.access(existing, os.W_OK | os.X_OK):
        raise InputError(f"{option} {path}: cannot write in {existing}")
